"""The SciPy side of benches/two_body_scipy.sh: parachute.two_body's Eq. (1)
integrated with scipy.integrate.solve_ivp, case for case.

    python scipy_two_body.py CASES.csv OUT.csv REPS METHOD [RHS]

CASES.csv is what `two_body_scipy cases` writes (SI parameters, the
tolerances and the largest step the Rust solver uses). For each case the
integration runs REPS times; OUT.csv gets the median wall time [ns] of the
integration alone (the two solve_ivp calls and the extrema/decrement
bookkeeping; not Python start-up, not reading the cases), nfev and the
outputs.

The same problem as the Rust solver (src/solvers/parachute/two_body/model.rs):
state (xi, xi', v2, J), two segments split at t_f where C_DS has a kink,
rtol, atol and max_step as the case file gives them (the Rust solver's), the
extrema of E as the roots of xi'
(solve_ivp's `events`, located with brentq on the dense output), the force
history on the same grid (`t_eval`, also on the dense output).

RHS: `tolist` (default) unpacks y into Python floats (`y.tolist()`), does the
arithmetic on plain floats and returns a list, one function per segment (no
branch on t): what a competent user would write for a 4-equation system.
`numpy` indexes the ndarray (NumPy scalars) and returns a new array, for
comparison; neither is vectorised, there being one state per call.
"""
import csv
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

HEIGHT_FLOOR = 1e-6
KEPT = 5  # extrema after t_f used for the decrement (one period)


def make_rhs(p, form):
    rho, v_s, m1, m2, k, cds, t_f, n = (p[x] for x in ("rho", "v_s", "m1", "m2", "k", "cds", "t_f", "n"))
    im1, im2 = 1.0 / m1, 1.0 / m2
    imm = im1 + im2
    hrc = 0.5 * rho * cds
    if form == "tolist":
        def inflating(t, y):
            xi, xd, v2, _ = y.tolist()
            v1 = v2 - xd
            drag = hrc * (t / t_f) ** n * v1 * abs(v1)
            fl = k * xi
            return [xd, drag * im1 - fl * imm, -fl * im2, drag]

        def inflated(t, y):
            xi, xd, v2, _ = y.tolist()
            v1 = v2 - xd
            drag = hrc * v1 * abs(v1)
            fl = k * xi
            return [xd, drag * im1 - fl * imm, -fl * im2, drag]
    elif form == "numpy":
        def inflating(t, y):
            v1 = y[2] - y[1]
            drag = hrc * (t / t_f) ** n * v1 * abs(v1)
            fl = k * y[0]
            return np.array([y[1], drag * im1 - fl * imm, -fl * im2, drag])

        def inflated(t, y):
            v1 = y[2] - y[1]
            drag = hrc * v1 * abs(v1)
            fl = k * y[0]
            return np.array([y[1], drag * im1 - fl * imm, -fl * im2, drag])
    else:
        raise SystemExit(f"unknown RHS form {form}")
    return inflating, inflated


def extremum_event(t, y):
    return y[1]


def solve(p, method, form):
    """One case: the outputs the Rust solver reports (no gravity, taut line)."""
    t_f, t_end, k = p["t_f"], p["t_end"], p["k"]
    norm = 1.0 / (0.5 * p["rho"] * p["v_s"] ** 2 * p["cds"])
    samples = int(p["samples"])
    grid = t_end * np.arange(samples) / (samples - 1)
    inflating, inflated = make_rhs(p, form)
    opts = dict(method=method, rtol=p["rtol"], atol=p["atol"], max_step=p["h_max"])
    y = [0.0, 0.0, p["v_s"], 0.0]
    nfev = 0
    history = []
    extrema = []  # (t, E)
    for (t0, t1, fun, ts) in (
        (0.0, t_f, inflating, grid[grid <= t_f]),
        (t_f, t_end, inflated, grid[(grid > t_f) & (grid <= t_end)]),
    ):
        # The segment's end joins the grid (its state starts the next one).
        extra = not (ts.size and ts[-1] == t1)
        t_eval = np.append(ts, t1) if extra else ts
        r = solve_ivp(fun, (t0, t1), y, t_eval=t_eval, events=extremum_event, **opts)
        if r.status != 0:
            raise RuntimeError(r.message)
        nfev += r.nfev
        history.extend(k * r.y[0, : ts.size] * norm)
        for te, ye in zip(r.t_events[0], r.y_events[0]):
            extrema.append((te, k * ye[0] * norm))
        y = r.y[:, -1]
    e_end = k * y[0] * norm
    # A last grid point rounded past t_end takes the end value (as in Rust).
    history.extend([e_end] * (samples - len(history)))
    e_max, t_max = 0.0, 0.0
    for te, e in extrema:
        if e > e_max:
            e_max, t_max = e, te
    if e_end > e_max:
        e_max, t_max = e_end, t_end
    after = [e for te, e in extrema if te > t_f]
    decrement = None
    if len(after) >= KEPT:
        h = [abs(after[i + 1] - after[i]) for i in range(4)]
        if min(h[2], h[3]) > HEIGHT_FLOOR:
            decrement = math.log((h[0] + h[1]) / (h[2] + h[3]))
    return dict(
        nfev=nfev, e_max=e_max, t_max=t_max, log_decrement=decrement,
        extrema_after_tf=len(after), v2_end=y[2], e_end=e_end, impulse=y[3],
        samples=len(history), history_sum=float(sum(history)), history=history,
    )


def main():
    cases_file, out_file, reps, method = sys.argv[1:5]
    form = sys.argv[5] if len(sys.argv) > 5 else "tolist"
    reps = int(reps)
    with open(cases_file) as f:
        cases = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]
    cols = ["i", "ns", "nfev", "e_max", "t_max", "log_decrement", "extrema_after_tf",
            "v2_end", "e_end", "impulse", "samples", "history_sum", "history"]
    with open(out_file, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for p in cases:
            s = solve(p, method, form)
            times = []
            for _ in range(reps):
                t0 = time.perf_counter_ns()
                solve(p, method, form)
                times.append(time.perf_counter_ns() - t0)
            times.sort()
            d = s["log_decrement"]
            w.writerow([int(p["i"]), times[len(times) // 2] if times else 0, s["nfev"], repr(float(s["e_max"])),
                        repr(float(s["t_max"])), "" if d is None else repr(float(d)), s["extrema_after_tf"],
                        repr(float(s["v2_end"])), repr(float(s["e_end"])), repr(float(s["impulse"])), s["samples"],
                        repr(s["history_sum"]), ";".join(repr(float(e)) for e in s["history"])])


if __name__ == "__main__":
    main()
