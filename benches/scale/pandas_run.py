"""The pandas + numpy version of `casebook run` on the scale matrix: read the
matrix, evaluate a closed form per row (vectorised; the n = 1 ramp response
M = 1 + |2 sin(a/2)|/a, a = 2π t_f/T, and the Note's approximation
1 + n/a), and write a results table of the same shape with to_csv."""
import sys

import numpy as np
import pandas as pd

m = pd.read_csv(sys.argv[1])
n = m["n [-]"].to_numpy()
a = 2 * np.pi * m["tf_T [-]"].to_numpy()
out = pd.DataFrame(
    {
        "case": m["case"],
        "solver": m["solver"],
        "status": "ok",
        "message": "",
        "n [-]": n,
        "tf_T [-]": m["tf_T [-]"],
        "M [-]": 1 + np.abs(2 * np.sin(a / 2)) / a,
        "t_max_tf [-]": 1 + np.pi / a,
        "dt_T [-]": np.mod(a, 2 * np.pi) / (2 * np.pi),
        "M_approx [-]": 1 + n / a,
        "approx_err [-]": n / a - np.abs(2 * np.sin(a / 2)) / a,
    }
)
out.to_csv(sys.argv[2], index=False)
