#!/usr/bin/env bash
# Workbook input against CSV input of the same matrix: `check` (parse only)
# and `run -o DIR` of a 100,000-row parachute.linear matrix, once as CSV and
# once as an .xlsx sheet (numbers as numbers), alternating, REPS times each.
# Prints the median user CPU, wall time and peak RSS of each job and the
# xlsx/CSV ratios (user CPU is the reliable measure on a shared machine).
#
#   benches/workbook.sh [REPS=5]       (env: WORKBOOK_DIR, NICE=10)
#
# The two files are written by the workbook tests' fixture generator
# (`CASEBOOK_FIXTURE_SOURCES=DIR cargo test --test it workbook::fixture_sources`).
# Needs /usr/bin/time (GNU).
set -euo pipefail
REPS=${1:-5}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DIR=${WORKBOOK_DIR:-$ROOT/target/workbook-bench}
NICE=${NICE:-10}
mkdir -p "$DIR"
cd "$ROOT"
cargo build --release --quiet
BIN=$ROOT/target/release/casebook
if [ ! -f "$DIR/big.xlsx" ] || [ ! -f "$DIR/big.csv" ]; then
  CASEBOOK_FIXTURE_SOURCES=$DIR nice -n "$NICE" cargo test --quiet --test it workbook::fixture_sources >/dev/null
fi
cd "$DIR"

# measure NAME CMD... : appends "user_s wall_s max_rss_kib" to NAME.times
measure() {
  local name=$1; shift
  /usr/bin/time -f '%U %e %M' -o "$name.one" nice -n "$NICE" "$@" >/dev/null 2>"$name.err" \
    || { cat "$name.err"; exit 1; }
  tail -n 1 "$name.one" >>"$name.times"
}
rm -f ./*.times
for _ in $(seq "$REPS"); do
  for f in csv xlsx; do
    measure "check_$f" "$BIN" check "big.$f"
    rm -rf "out_$f"
    measure "run_$f" "$BIN" run "big.$f" -o "out_$f" -q
  done
done
median() { sort -n | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
col() { cut -d' ' -f"$2" "$1.times" | median; }
echo "100,000 rows, reps=$REPS nproc=$(nproc) load=$(cut -d' ' -f1-3 /proc/loadavg)"
echo "big.csv $(stat -c %s big.csv) bytes, big.xlsx $(stat -c %s big.xlsx) bytes"
printf '%-11s %8s %8s %9s\n' job user_s wall_s rss_MiB
for j in check_csv check_xlsx run_csv run_xlsx; do
  printf '%-11s %8s %8s %9s\n' "$j" "$(col $j 1)" "$(col $j 2)" \
    "$(awk -v k="$(col $j 3)" 'BEGIN {printf "%.1f", k/1024}')"
done
for job in check run; do
  awk -v uc="$(col ${job}_csv 1)" -v ux="$(col ${job}_xlsx 1)" \
      -v rc="$(col ${job}_csv 3)" -v rx="$(col ${job}_xlsx 3)" -v j="$job" \
      'BEGIN {printf "%s: xlsx/csv user CPU %.2fx, max RSS %.2fx\n", j, ux/uc, rx/rc}'
done
