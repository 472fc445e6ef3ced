#!/bin/sh
# Runs two builds of resect over every file of data/ and of the test corpora with a set of
# option combinations and reports every difference in their output: standard output, standard
# error, the exit code and the --csv and --plot files. For changes that must not change what a
# user sees (a refactoring): build the old version in a worktree, then
#
#   git worktree add /tmp/old HEAD~5 && (cd /tmp/old && cmake --preset release &&
#     cmake --build --preset release --target resect)
#   sh tests/cli/compare_resect.sh /tmp/old/build/release/resect build/release/resect
#
# Prints one line per difference and a count; exits 1 when there is any. Where the two outputs
# differ only in their numbers (the same text with the digits blanked out), the line says so
# and gives the largest relative difference of the numbers: the last digits of a result that
# moved by rounding.
set -u
old=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
new=$(cd "$(dirname "$2")" && pwd)/$(basename "$2")
root=$(cd "$(dirname "$0")/../.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
count=0
runs=0
# "numbers only, largest relative difference X" when FILE1 and FILE2 differ only in numbers.
numbers_only() {
  python3 - "$1" "$2" <<'PY'
import re, sys
a, b = (open(f, encoding="utf-8", errors="replace").read() for f in sys.argv[1:3])
num = re.compile(r"-?\d+(?:[.,]\d+)?(?:[eE][-+]?\d+)?")
if num.sub("#", a) != num.sub("#", b):
    sys.exit(1)
worst = 0.0
for x, y in zip(num.findall(a), num.findall(b)):
    x, y = float(x.replace(",", ".")), float(y.replace(",", "."))
    if x != y:
        worst = max(worst, abs(x - y) / max(abs(x), abs(y), 1e-300))
print("numbers only, largest relative difference %.1e" % worst)
PY
}
# The option sets: each is run on every file.
cat > "$work/options" <<'EOF'

--json
--snooping
--robust huber
--robust danish --json
--lang pt --decimal-comma
--angles dms
--angles gon --tau
--check
EOF
files=$(ls "$root"/data/* "$root"/tests/cli/bad/* "$root"/tests/cli/*.txt \
  "$root"/tests/malformed/*.txt "$root"/tests/fuzz/regressions/* 2>/dev/null)
run() {  # run BINARY TAG OPTIONS FILE
  ( cd "$work" && $1 $3 --csv "$work/$2.csv" --plot "$work/$2.svg" "$4" \
      > "$work/$2.out" 2> "$work/$2.err"; echo "exit $?" >> "$work/$2.err" )
  sed -i "s|$1|RESECT|g" "$work/$2.err"
}
while IFS= read -r opts; do
  for f in $files; do
    run "$old" old "$opts" "$f"
    run "$new" new "$opts" "$f"
    runs=$((runs + 1))
    for part in out err csv svg; do
      if [ -e "$work/old.$part" ] || [ -e "$work/new.$part" ]; then
        if ! cmp -s "$work/old.$part" "$work/new.$part"; then
          why=$(numbers_only "$work/old.$part" "$work/new.$part" 2>/dev/null || echo "text")
          echo "differs ($part, $why): resect $opts $f"
          count=$((count + 1))
        fi
      fi
      rm -f "$work/old.$part" "$work/new.$part"
    done
  done
done < "$work/options"
# Several files at once, in two threads: the summary table and the JSON Lines.
for opts in "-j 2" "-j 2 --json"; do
  run "$old" old "$opts" "$root/data/flight.txt $root/data/flight_broken.txt $root/data/exercise.txt"
  run "$new" new "$opts" "$root/data/flight.txt $root/data/flight_broken.txt $root/data/exercise.txt"
  runs=$((runs + 1))
  for part in out err csv svg; do
    cmp -s "$work/old.$part" "$work/new.$part" || { echo "differs ($part): resect $opts flight*"; count=$((count + 1)); }
  done
done
# The Monte-Carlo simulation of a few configurations.
for f in exercise.txt exercise_ground.txt exercise_prior.txt selfcal_pixels.txt; do
  for b in old new; do
    eval bin=\$$b
    ( cd "$work" && $bin simulate --runs 300 "$root/data/$f" > "$work/$b.out" 2> "$work/$b.err";
      echo "exit $?" >> "$work/$b.err" )
  done
  runs=$((runs + 1))
  for part in out err; do
    cmp -s "$work/old.$part" "$work/new.$part" || { echo "differs ($part): resect simulate $f"; count=$((count + 1)); }
  done
done
echo "compare_resect: $runs runs, $count differences"
[ "$count" -eq 0 ]
