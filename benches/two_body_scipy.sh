#!/usr/bin/env bash
# parachute.two_body against SciPy's solve_ivp, case for case, on one core:
# the 400-case altitude x payload-mass set of benches/two_body_scipy.rs (the
# Fig. 3 system, full inflation plus 8 periods, 40 history points per period,
# rtol 1e-9), the same equations, tolerances and largest step on both sides
# (benches/two_body/scipy_two_body.py). ROUNDS rounds alternate Rust and each
# SciPy method (a Rust run before each SciPy run); per case each side's time is
# the median over its runs, each run itself the median of REPS repetitions of
# the case. Prints per-case medians, the median speed-up over the cases and the
# total-time ratio, nfev, and how far the answers are apart (compare.py)
# against each other and against SciPy DOP853 at rtol 1e-13 (not timed).
#
#   benches/two_body_scipy.sh [ROUNDS=3] [REPS=3]
#       env: METHODS="DOP853 RK45", CPU=1 (taskset), PYTHON=python3, OUT=dir,
#            RUST_BIN (another build of the two_body_scipy bench, to compare)
#
# Needs numpy and scipy for PYTHON.
set -euo pipefail
ROUNDS=${1:-3}
REPS=${2:-3}
METHODS=${METHODS:-DOP853 RK45}
CPU=${CPU:-1}
PYTHON=${PYTHON:-python3}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
HERE=$ROOT/benches/two_body
DIR=${OUT:-$(mktemp -d)}
mkdir -p "$DIR"
cd "$ROOT"
# Build once and run the binary itself (no cargo between the rounds).
BIN=${RUST_BIN:-}
[ -n "$BIN" ] || BIN=$(cargo bench -p casebook-benches --bench two_body_scipy --no-run --message-format=json --quiet |
  "$PYTHON" -c 'import json, sys
for line in sys.stdin:
    m = json.loads(line)
    if m.get("reason") == "compiler-artifact" and m["target"]["name"] == "two_body_scipy" and m.get("executable"):
        print(m["executable"])')
rust() { taskset -c "$CPU" "$BIN" "$@"; }
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
rust cases "$DIR/cases.csv"
# The reference answers: SciPy DOP853 at rtol 1e-13 (atol scaled alike), not timed.
"$PYTHON" - "$DIR/cases.csv" "$DIR/ref_cases.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
with open(sys.argv[2], "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=rows[0].keys())
    w.writeheader()
    for r in rows:
        r["atol"] = repr(float(r["atol"]) / float(r["rtol"]) * 1e-13)
        r["rtol"] = "1e-13"
        w.writerow(r)
PY
if [ ! -f "$DIR/reference.csv" ]; then
  "$PYTHON" "$HERE/scipy_two_body.py" "$DIR/ref_cases.csv" "$DIR/reference.tmp" 0 DOP853
  mv "$DIR/reference.tmp" "$DIR/reference.csv"
fi
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)"
rust_files=""
declare -A py_files
for r in $(seq "$ROUNDS"); do
  for m in $METHODS; do
    # A Rust round before each SciPy round: the Rust side takes a fraction of
    # a second, so more of its rounds spread it over the machine's slow and
    # fast spells as SciPy's minutes are.
    rust run "$DIR/rust_${r}_$m.csv" "$REPS"
    rust_files="$rust_files $DIR/rust_${r}_$m.csv"
    taskset -c "$CPU" "$PYTHON" "$HERE/scipy_two_body.py" "$DIR/cases.csv" "$DIR/scipy_${m}_$r.csv" "$REPS" "$m"
    py_files[$m]="${py_files[$m]:-} $DIR/scipy_${m}_$r.csv"
  done
done
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg); files in $DIR"
args=()
for m in $METHODS; do args+=("$m:${py_files[$m]}"); done
"$PYTHON" "$HERE/compare.py" "$DIR/cases.csv" "$DIR/reference.csv" "$rust_files" "${args[@]}"
