#!/usr/bin/env bash
# The scale jobs end to end, casebook beside pandas + numpy in the same run so
# the ratios are fair on a shared machine: `check` of a ROWS-case
# parachute.linear matrix (against a Python process that runs
# `pandas.read_csv` on it, pandas_read.py), `run` of it, and `diff` of two
# such reports with 1 % of the cases changed. Prints each job's median wall time and peak RSS over REPS
# repetitions (casebook and pandas alternate) and the ratios.
#
#   benches/scale.sh [ROWS=1000000] [REPS=3]       (env: SCALE_DIR, NICE=10)
#
# With SHARDS=N (e.g. 8) it also runs the matrix as N `run --shard K/N` jobs
# and `merge`s them, printing the largest shard's and the merge's peak RSS and
# checking the merged results.csv is byte-identical to the unsharded one.
#
# Needs /usr/bin/time (GNU); the pandas jobs run when `python3 -c 'import
# pandas'` works (`pip install pandas numpy`).
set -euo pipefail
ROWS=${1:-1000000}
REPS=${2:-3}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
DIR=${SCALE_DIR:-$ROOT/target/scale-$ROWS}
NICE=${NICE:-10}
SHARDS=${SHARDS:-0}
HERE=$ROOT/benches/scale
mkdir -p "$DIR"
cd "$ROOT"
cargo build --release --quiet
BIN=$ROOT/target/release/casebook
cd "$DIR"
[ -f old/m.csv ] || { mkdir -p old new; python3 "$HERE/gen.py" "$ROWS" old/m.csv new/m.csv; }
PANDAS=0
python3 -c 'import pandas, numpy' 2>/dev/null && PANDAS=1

# measure NAME CMD... : appends "seconds max_rss_kib" to NAME.times
measure() {
  local name=$1; shift
  /usr/bin/time -f '%e %M' -o "$name.one" nice -n "$NICE" "$@" >/dev/null 2>"$name.err" || {
    local rc=$?
    # diff exits 1 when it finds differences: that is its answer, not a failure.
    [ "$name" = casebook_diff ] && [ $rc -eq 1 ] || { cat "$name.err"; exit $rc; }
  }
  tail -n 1 "$name.one" >>"$name.times"
}
rm -f ./*.times
"$BIN" run new/m.csv -o B -q
for r in $(seq "$REPS"); do
  measure casebook_check "$BIN" check -q old/m.csv
  [ $PANDAS = 1 ] && measure pandas_check python3 "$HERE/pandas_read.py" old/m.csv
  measure casebook_run "$BIN" run old/m.csv -o A -q
  [ $PANDAS = 1 ] && measure pandas_run python3 "$HERE/pandas_run.py" old/m.csv pandas_results.csv
  measure casebook_diff "$BIN" diff A B
  [ $PANDAS = 1 ] && measure pandas_diff python3 "$HERE/pandas_diff.py" A/m/results.csv B/m/results.csv
done
median() { sort -n | awk '{v[NR]=$1} END {print (NR%2 ? v[(NR+1)/2] : (v[NR/2]+v[NR/2+1])/2)}'; }
summary() { # NAME → "median_s median_rss_mib"
  local t r
  t=$(cut -d' ' -f1 "$1.times" | median)
  r=$(cut -d' ' -f2 "$1.times" | median)
  echo "$t $(awk -v k="$r" 'BEGIN {printf "%.0f", k/1024}')"
}
size() { du -sm "$1" | cut -f1; }
echo "rows=$ROWS reps=$REPS nproc=$(nproc) load=$(cut -d' ' -f1-3 /proc/loadavg)"
echo "report A: $(size A) MiB, of which results.csv $(( $(stat -c %s A/m/results.csv) / 1048576 )) MiB"
printf '%-14s %10s %10s\n' job median_s rss_MiB
for j in casebook_check pandas_check casebook_run pandas_run casebook_diff pandas_diff; do
  [ -f $j.times ] && printf '%-14s %10s %10s\n' $j $(summary $j)
done
echo "casebook diff: $("$BIN" diff A B | tail -n 1 || true)"
if [ "$SHARDS" -gt 0 ]; then
  rm -rf shards merged ./*.shard.one
  for k in $(seq "$SHARDS"); do
    /usr/bin/time -f '%e %M' -o "$k.shard.one" nice -n "$NICE" \
      "$BIN" run old/m.csv --shard "$k/$SHARDS" -o "shards/$k" -q
  done
  /usr/bin/time -f '%e %M' -o merge.one nice -n "$NICE" "$BIN" merge shards/* -o merged -q
  shard_rss=$(cat ./*.shard.one | cut -d' ' -f2 | sort -n | tail -n 1)
  echo "$SHARDS shards: largest shard run $((shard_rss / 1024)) MiB; merge $(cut -d' ' -f1 merge.one) s, $(($(cut -d' ' -f2 merge.one) / 1024)) MiB"
  cmp -s merged/m/results.csv A/m/results.csv && echo "merged results.csv: byte-identical to the unsharded run" \
    || { echo "merged results.csv DIFFERS from the unsharded run"; exit 1; }
fi
if [ $PANDAS = 1 ]; then
  echo "pandas diff (added removed status cells): $(python3 "$HERE/pandas_diff.py" A/m/results.csv B/m/results.csv)"
  for job in check run diff; do
    c=$(summary casebook_$job | cut -d' ' -f1); p=$(summary pandas_$job | cut -d' ' -f1)
    echo "$job: pandas/casebook = $(awk -v p="$p" -v c="$c" 'BEGIN {printf "%.2f", p/c}')x"
  done
else
  echo "pandas not installed (pip install pandas numpy): no ratios"
fi
