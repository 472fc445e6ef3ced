#!/bin/sh
# resect on what the CLI tests of CMakeLists.txt cannot express: full and closed outputs,
# endless and binary input under a memory limit and a time limit, standard input that is a
# directory, file names that are not UTF-8, output files that are the input.
#   sh hardening.sh RESECT DATA_DIR SANITIZED
# SANITIZED=1 (an ASan build): no address-space limit (the sanitizer reserves terabytes of
# shadow memory) and smaller inputs.
set -u
resect=$1
data=$2
sanitized=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failures=0

fail() {
  echo "FAIL: $*" >&2
  failures=$((failures + 1))
}

# expect NAME EXIT STDERR_REGEX: the last command's exit code ($rc) and stderr ($tmp/err).
expect() {
  if [ "$rc" != "$2" ]; then
    fail "$1: exit $rc, expected $2; stderr: $(head -c 400 "$tmp/err")"
  elif [ -n "$3" ] && ! grep -Eq -- "$3" "$tmp/err"; then
    fail "$1: stderr does not match '$3': $(head -c 400 "$tmp/err")"
  else
    echo "ok: $1"
  fi
}

# limited CMD...: CMD under a 600 MB address-space limit (not in an ASan build) and 60 s.
limited() {
  if [ "$sanitized" = 1 ]; then
    timeout 60 "$@"
  else
    (ulimit -v 600000 && exec timeout 60 "$@")
  fi
}

ex="$data/exercise.txt"

# Lost output is exit 3 with a message, never success.
if [ -w /dev/full ]; then
  for args in "$ex" "--json $ex" "--check $ex" "simulate --runs 20 $ex" "--help"; do
    # shellcheck disable=SC2086
    "$resect" $args > /dev/full 2> "$tmp/err"
    rc=$?
    expect "resect $args > /dev/full" 3 "standard output: cannot write"
  done
fi
"$resect" "$ex" >&- 2> "$tmp/err"
rc=$?
expect "resect with standard output closed" 3 "standard output: cannot write"

# A reader that goes away: exit 3 with a message, not death by SIGPIPE (a report of 8 images,
# 144 KB, fills the pipe after head has gone).
f=$data/flight.txt
{
  "$resect" "$f" "$f" "$f" "$f" "$f" "$f" "$f" "$f" 2> "$tmp/err"
  echo $? > "$tmp/rc"
} | head -c 10 > /dev/null
rc=$(cat "$tmp/rc")
expect "resect ... | head -c 10" 3 "standard output: cannot write"

# Binary and endless input: refused within the first line, in bounded memory and time.
limited "$resect" /dev/zero > /dev/null 2> "$tmp/err"
rc=$?
expect "resect /dev/zero" 2 "/dev/zero:1: a NUL byte"
limited "$resect" /dev/urandom > /dev/null 2> "$tmp/err"
rc=$?
expect "resect /dev/urandom" 2 "/dev/urandom:[0-9]+: "
yes | limited "$resect" - > /dev/null 2> "$tmp/err"
rc=$?
expect "yes | resect -" 2 "<stdin>:1: a point row has 6 fields"

# Binary data inside a photo block ends the reading too (an endless stream of them).
{
  printf 'f 153.010\nphoto a\n'
  yes "$(printf '\001')"
} | limited "$resect" - > /dev/null 2> "$tmp/err"
rc=$?
expect "binary data in a photo block, endless" 2 "<stdin>:3: a control character"

# The CR of a CRLF line end does not count towards the 4096 bytes of a line.
{
  printf '#%4095s\r\n' ''
  sed 's/$/\r/' "$ex"
} > "$tmp/crlf.txt"
"$resect" "$tmp/crlf.txt" > /dev/null 2> "$tmp/err"
rc=$?
expect "a CRLF file with a line of 4096 bytes" 0 ""

# A valid file followed by endless blank lines (2·10⁸, 10⁶ under ASan) is read in bounded memory.
blank=200000000
[ "$sanitized" = 1 ] && blank=1000000
{
  cat "$ex"
  head -c "$blank" /dev/zero | tr '\0' '\n'
} | limited "$resect" - > "$tmp/out" 2> "$tmp/err"
rc=$?
expect "the exercise and $blank blank lines" 0 ""
grep -q "X0 = *2429.3484 m" "$tmp/out" || fail "the exercise and blank lines: X0 not 2429.3484"

# 10⁵ photo blocks without points (10⁴ under ASan): linear in the blocks, bounded memory.
blocks=100000
[ "$sanitized" = 1 ] && blocks=10000
{
  echo "f 153.010"
  awk -v n="$blocks" 'BEGIN { for (i = 0; i < n; i++) print "photo P" i }'
} > "$tmp/blocks.txt"
limited "$resect" "$tmp/blocks.txt" > /dev/null 2> "$tmp/err"
rc=$?
expect "$blocks empty photo blocks" 2 "blocks.txt:$((blocks + 1)): end of the image's block without"

# Standard input that is a directory: it cannot be read (exit 3), no internal error.
"$resect" - < "$tmp" > /dev/null 2> "$tmp/err"
rc=$?
expect "resect - < DIRECTORY" 3 "<stdin>: cannot read the input"

# A file name that is not UTF-8 (Latin-1 é): written as \xE9 in JSON, CSV and a valid SVG.
latin1=$(printf 'caf\351.txt')
cp "$ex" "$tmp/$latin1"
"$resect" --json --csv "$tmp/points.csv" --plot "$tmp/plot.svg" "$tmp/$latin1" > "$tmp/out" \
  2> "$tmp/err"
rc=$?
expect "a Latin-1 file name with --json --csv --plot" 0 ""
grep -q 'caf\\\\xE9\.txt' "$tmp/out" || fail "Latin-1 name: JSON does not hold caf\\\\xE9.txt"
if command -v xmllint > /dev/null; then
  xmllint --noout "$tmp/plot.svg" 2> "$tmp/err" || fail "Latin-1 name: the SVG is not XML"
fi

# --csv or --plot naming the input file: refused, the input untouched.
cp "$ex" "$tmp/input.txt"
"$resect" --csv "$tmp/input.txt" "$tmp/input.txt" > /dev/null 2> "$tmp/err"
rc=$?
expect "--csv naming the input" 2 "--csv .*input.txt: is the input file"
cmp -s "$ex" "$tmp/input.txt" || fail "--csv naming the input: the input was changed"

# ... also when the input comes through standard input, and --csv and --plot naming one new
# file under two spellings.
"$resect" --csv "$tmp/input.txt" - < "$tmp/input.txt" > /dev/null 2> "$tmp/err"
rc=$?
expect "--csv naming the file behind standard input" 2 "is the input file \\(standard input\\)"
cmp -s "$ex" "$tmp/input.txt" || fail "--csv naming standard input's file: the input was changed"
rm -f "$tmp/same.out"
"$resect" --csv "$tmp/same.out" --plot "$tmp/./same.out" "$ex" > /dev/null 2> "$tmp/err"
rc=$?
expect "--csv and --plot naming one new file" 2 "--csv and --plot name the same file"

# A C1 control character in a file name (U+009B, a terminal's CSI) is escaped too.
c1=$(printf 'c1\302\233x.txt')
cp "$ex" "$tmp/$c1"
"$resect" "$tmp/$c1" > "$tmp/out" 2> "$tmp/err"
rc=$?
expect "a file name with U+009B" 0 ""
grep -q 'c1\\xC2\\x9Bx\.txt' "$tmp/out" || fail "U+009B in a file name is not escaped"

# Ids that a spreadsheet would run as formulas get a leading ' in the CSV.
sed 's/^1 /=1+2 /; s/^2 /@SUM(A1) /' "$ex" > "$tmp/formula.txt"
"$resect" --csv "$tmp/formula.csv" "$tmp/formula.txt" > /dev/null 2> "$tmp/err"
rc=$?
expect "ids =1+2 and @SUM(A1)" 0 ""
grep -q "^[^,]*,[^,]*,'=1+2," "$tmp/formula.csv" || fail "the CSV does not neutralise =1+2"
grep -q "^[^,]*,[^,]*,'@SUM(A1)," "$tmp/formula.csv" ||
  fail "the CSV does not neutralise @SUM(A1)"

# More threads than the hardware: capped, with a note.
"$resect" -j 100000 "$ex" > /dev/null 2> "$tmp/err"
rc=$?
expect "-j 100000" 0 "note: -j 100000 is more than the [0-9]+ hardware threads"

# An empty output file name (a script's unset variable): a usage error, not a silent success.
for option in --csv --plot; do
  "$resect" "$option" "" "$ex" > /dev/null 2> "$tmp/err"
  rc=$?
  expect "$option ''" 2 "$option: an empty file name"
done

# Photo coordinates near the largest double (allowed by `allow wide_angle`): the plot's page
# says it cannot draw them, and the SVG holds no NaN.
sed 's/^1  *57\.880/1 1.7e308/; s/^2  *76\.097/2 -1.7e308/' "$ex" > "$tmp/huge.txt"
echo "allow wide_angle" >> "$tmp/huge.txt"
"$resect" --plot "$tmp/huge.svg" "$tmp/huge.txt" > /dev/null 2> "$tmp/err"
rc=$?
expect "photo coordinates of 1.7e308 in the plot" 1 ""
grep -q "too large to draw" "$tmp/huge.svg" || fail "the plot of 1.7e308 does not say it"
if grep -qi "nan" "$tmp/huge.svg"; then fail "the plot of 1.7e308 holds NaN"; fi
# ... and check points at ±1e160, whose difference's length overflows: not drawn, no NaN.
{ grep -v '^[1-7] ' "$ex"; echo "allow wide_angle"; echo "columns id x y X Y Z use"
  grep '^[1-7] ' "$ex" | sed 's/$/ control/'
  echo "C1 1e160 1e160 2000 4000 900 check"; echo "C2 -1e160 -1e160 2100 4100 900 check"
} > "$tmp/check_huge.txt"
"$resect" --plot "$tmp/check_huge.svg" "$tmp/check_huge.txt" > /dev/null 2> "$tmp/err"
rc=$?
expect "check points at 1e160 in the plot" 0 ""
if grep -qi "nan" "$tmp/check_huge.svg"; then fail "the plot of check points at 1e160 holds NaN"; fi

[ "$failures" = 0 ] || exit 1
