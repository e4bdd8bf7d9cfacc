"""The pandas + numpy version of `casebook diff OLD NEW` on one matrix: read
both results.csv, match the cases by id (set_index), compare every numeric
column with numpy.isclose (rtol 1e-9, atol 1e-12, casebook's defaults), list
added and removed cases and status changes. Prints the number of differences."""
import sys

import numpy as np
import pandas as pd

old = pd.read_csv(sys.argv[1]).set_index("case")
new = pd.read_csv(sys.argv[2]).set_index("case")
added = new.index.difference(old.index)
removed = old.index.difference(new.index)
common = new.index.intersection(old.index)
o, n = old.loc[common], new.loc[common]
status = (o["status"] != n["status"]).sum()
changes = 0
for col in n.columns:
    if col in o.columns and pd.api.types.is_numeric_dtype(n[col]):
        a, b = o[col].to_numpy(), n[col].to_numpy()
        same = np.isclose(a, b, rtol=1e-9, atol=1e-12, equal_nan=True)
        changes += int((~same).sum())
print(len(added), len(removed), int(status), changes)
