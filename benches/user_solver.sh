#!/usr/bin/env bash
# A user solver against a process per case: CASES cases of a trivial Python
# model (y = 2 x), run by casebook with persistent workers (protocol 1), and
# the same requests answered by one `python3 model.py --once` process per
# case (how Dakota's fork interface and OpenMDAO's ExternalCodeComp run an
# analysis driver), both on the same machine, alternating, REPS times.
# Prints the median wall time per case of each and the ratio.
#
#   benches/user_solver.sh [CASES=5000] [REPS=3] [JOBS=2]
#
# The process-per-case side runs JOBS processes at a time (xargs -P), as
# casebook runs JOBS workers, so both use the same cores.
set -euo pipefail
CASES=${1:-5000}
REPS=${2:-3}
JOBS=${3:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
HERE=$ROOT/benches/user_solver
DIR=$(mktemp -d)
trap 'rm -rf "$DIR"' EXIT
cd "$ROOT"
cargo build --release --quiet
BIN=$ROOT/target/release/casebook
python3 - "$CASES" "$DIR" <<'PY'
import json, sys
n, d = int(sys.argv[1]), sys.argv[2]
with open(f"{d}/m.csv", "w") as f:
    f.write("case,solver,x\n")
    for i in range(n):
        f.write(f"c{i},user.trivial,{i * 0.001}\n")
with open(f"{d}/requests.txt", "w") as f:
    for i in range(n):
        f.write(json.dumps({"id": f"c{i}", "inputs": {"x": i * 0.001}}) + "\n")
PY
now() { date +%s.%N; }
casebook_t=(); fork_t=()
for r in $(seq "$REPS"); do
  t0=$(now)
  "$BIN" run "$DIR/m.csv" --solvers "$HERE" -o "$DIR/out" --jobs "$JOBS" -q
  t1=$(now)
  casebook_t+=("$(echo "$t1 - $t0" | bc -l)")
  t0=$(now)
  (cd "$HERE" && xargs -d '\n' -P "$JOBS" -I{} sh -c 'printf "%s\n" "$1" | python3 model.py --once > /dev/null' _ {} < "$DIR/requests.txt")
  t1=$(now)
  fork_t+=("$(echo "$t1 - $t0" | bc -l)")
done
median() { printf '%s\n' "$@" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'; }
c=$(median "${casebook_t[@]}"); f=$(median "${fork_t[@]}")
printf 'cases: %s, jobs: %s, medians of %s runs\n' "$CASES" "$JOBS" "$REPS"
printf 'casebook, persistent workers: %8.3f s  (%7.1f us/case)\n' "$c" "$(echo "$c / $CASES * 1000000" | bc -l)"
printf 'a process per case:           %8.3f s  (%7.1f us/case)\n' "$f" "$(echo "$f / $CASES * 1000000" | bc -l)"
printf 'ratio: %.1fx\n' "$(echo "$f / $c" | bc -l)"
