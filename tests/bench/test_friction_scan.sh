#!/usr/bin/env bash
# bench/friction-scan on a 40-bean quick deck: every combination runs with its values in its deck,
# the table holds one row per run with the varied entries, a value silo refuses reads "failed",
# a non-empty folder is refused without --force, and --force replaces the old run folders.
#   test_friction_scan.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$1
export SILO_BUILD_DIR=$2
scan=$src/bench/friction-scan
work=$(mktemp -d /tmp/silo-friction-scan-test-XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

"$scan" --out "$work/a" --jobs 2 --mu 0.1,0.45 --vary 'Procedure/Fill count=40' --seeds 1,2 > "$work/a.txt"
csv=$work/a/scan.csv
[[ $(grep -vc '^#' "$csv") -eq 5 ]] || fail "expected a header and 4 rows in scan.csv:"$'\n'"$(cat "$csv")"
head -3 "$csv" | grep -q '^run,Particle-particle/Friction,Procedure/Fill count,seed,charge_kg,flow_rate_kg_s,' ||
  fail "scan.csv header: $(sed -n 3p "$csv")"
# Each run's deck carries its values (and one thread, no snapshots).
for n in 1 2 3 4; do
  row=$(grep "^run$n," "$csv")
  mu=$(cut -d, -f2 <<< "$row")
  grep -q "^  set Friction = $mu\$" "$work/a/run$n.prm" || fail "run$n.prm lacks Friction = $mu"
  grep -q '^  set Fill count = 40$' "$work/a/run$n.prm" || fail "run$n.prm lacks Fill count = 40"
  grep -q '^  set Snapshot interval = 0$' "$work/a/run$n.prm" || fail "run$n.prm writes snapshots"
  [[ $(cut -d, -f10 <<< "$row") == emptied ]] || fail "run$n did not empty: $row"
  awk -F, -v r="$row" 'BEGIN { split(r, f, ","); exit !(f[6] > 0) }' || fail "run$n: no flow rate: $row"
done
# The two seeds of a condition differ; the particle-wall friction, not varied, is the deck's.
[[ $(grep '^run1,' "$csv" | cut -d, -f6) != $(grep '^run2,' "$csv" | cut -d, -f6) ]] || fail "seeds 1 and 2 gave the same flow rate"
grep -q '^  set Friction         = 0.267$' "$work/a/run1.prm" || fail "the particle-wall friction was changed"

# A non-empty folder is refused without --force.
if "$scan" --out "$work/a" --mu 0.2 > /dev/null 2>&1; then fail "a non-empty --out was accepted"; fi
# A value silo refuses reads "failed", with --force replacing the folder of the run of that name.
"$scan" --out "$work/a" --force --jobs 1 --vary 'Particle-wall/Friction=abc' --vary 'Procedure/Fill count=40' > /dev/null
grep -q '^run1,abc,40,1,,,,,,failed$' "$work/a/scan.csv" || fail "a refused value: $(grep '^run1,' "$work/a/scan.csv")"
# Bad arguments stop before anything runs.
if "$scan" --out "$work/b" --vary 'Bogus/Entry=1' > /dev/null 2>&1; then fail "an entry the deck lacks was accepted"; fi
if "$scan" --out "$work/b" --mu 0.1,,0.2 > /dev/null 2>&1; then fail "an empty value was accepted"; fi
[[ ! -e $work/b ]] || fail "a refused scan wrote $work/b"
echo "friction-scan: all checks passed"
