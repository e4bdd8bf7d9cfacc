"""Compare the Rust and SciPy runs of benches/two_body_scipy.sh case for case.

    python compare.py CASES.csv REFERENCE.csv "RUST1.csv RUST2.csv ..." \
        METHOD:"PY1.csv PY2.csv ..." [METHOD:"..."]

Each RUSTk/PYk file is one round over all cases (the rounds alternate between
the two sides). Per case, each side's time is the median over its rounds;
the speed-up is SciPy's time over Rust's, case for case. Printed: the median
of the per-case ratios and the ratio of the total times, the median nfev of
each side, and how far the answers are apart (each side against the other,
and against REFERENCE.csv: SciPy DOP853 at rtol 1e-13, not timed).
"""
import csv
import statistics as st
import sys

OUTPUTS = ["e_max", "t_max", "log_decrement", "v2_end", "e_end", "impulse"]


def read(path):
    with open(path) as f:
        return {int(r["i"]): r for r in csv.DictReader(f)}


def times(paths):
    rounds = [read(p) for p in paths]
    return rounds[0], {i: st.median(float(r[i]["ns"]) for r in rounds) for i in rounds[0]}


def history(r):
    return [float(x.split(":")[-1]) for x in r["history"].split(";")]


def differences(a, b, cases):
    """Largest |a − b| per output, relative to |b| (E: relative to E_max; t_max:
    relative to t_end), and the cases whose extrema counts or decrement
    presence differ."""
    worst = {o: 0.0 for o in OUTPUTS + ["history"]}
    mismatched = []
    for i, ra in a.items():
        rb, p = b[i], cases[i]
        if ra["extrema_after_tf"] != rb["extrema_after_tf"] or (ra["log_decrement"] == "") != (rb["log_decrement"] == ""):
            mismatched.append(i)
        scale = {"e_max": float(rb["e_max"]), "e_end": float(rb["e_max"]), "t_max": float(p["t_end"])}
        for o in OUTPUTS:
            if ra[o] == "" or rb[o] == "":
                continue
            x, y = float(ra[o]), float(rb[o])
            worst[o] = max(worst[o], abs(x - y) / abs(scale.get(o, y)))
        ha, hb = history(ra), history(rb)
        assert len(ha) == len(hb), i
        worst["history"] = max(worst["history"], max(abs(x - y) for x, y in zip(ha, hb)) / float(rb["e_max"]))
    return worst, mismatched


def main():
    cases = read(sys.argv[1])
    ref = read(sys.argv[2])
    rust, rust_t = times(sys.argv[3].split())
    rtol = float(cases[0]["rtol"])
    print(f"{len(cases)} cases, rtol {rtol:g}; Rust: {len(sys.argv[3].split())} rounds")
    print(f"Rust: median {st.median(rust_t.values()) / 1e3:.1f} us/case, total {sum(rust_t.values()) / 1e6:.1f} ms, "
          f"median nfev {st.median(int(r['nfev']) for r in rust.values()):.0f}, "
          f"median steps {st.median(int(r['accepted']) for r in rust.values()):.0f} accepted + "
          f"{st.median(int(r['rejected']) for r in rust.values()):.0f} rejected")
    w, mis = differences(rust, ref, cases)
    print("Rust vs reference (rtol 1e-13), max relative |diff|:  " + ", ".join(f"{o} {v:.1e}" for o, v in w.items())
          + f"; cases with other extrema count/decrement presence: {len(mis)}")
    for arg in sys.argv[4:]:
        method, paths = arg.split(":", 1)
        py, py_t = times(paths.split())
        ratios = [py_t[i] / rust_t[i] for i in cases]
        print(f"SciPy {method}: {len(paths.split())} rounds, median {st.median(py_t.values()) / 1e6:.2f} ms/case, "
              f"total {sum(py_t.values()) / 1e9:.2f} s, median nfev {st.median(int(r['nfev']) for r in py.values()):.0f}")
        print(f"  speed-up, SciPy {method} time / Rust time: median over cases {st.median(ratios):.0f}x "
              f"(min {min(ratios):.0f}x, max {max(ratios):.0f}x); total time ratio {sum(py_t.values()) / sum(rust_t.values()):.0f}x")
        w, mis = differences(py, ref, cases)
        print(f"  SciPy {method} vs reference, max relative |diff|: " + ", ".join(f"{o} {v:.1e}" for o, v in w.items())
              + f"; mismatched cases: {len(mis)}")
        w, mis = differences(rust, py, cases)
        print(f"  Rust vs SciPy {method}, max relative |diff|:      " + ", ".join(f"{o} {v:.1e}" for o, v in w.items())
              + f"; cases with other extrema count/decrement presence: {mis or 'none'}")


if __name__ == "__main__":
    main()
