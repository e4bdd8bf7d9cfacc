"""What `casebook check` is measured against: a Python process that reads the
matrix with `pandas.read_csv` (the C engine) and checks what check checks
cheaply in pandas — the `case` ids are unique and every value column is
numeric. Prints the row count."""
import sys

import pandas as pd

m = pd.read_csv(sys.argv[1])
assert m["case"].is_unique
for c in m.columns[2:]:
    assert pd.api.types.is_numeric_dtype(m[c]), c
print(len(m))
