#!/usr/bin/env bash
# bench/validation-campaign's parking: a sitting stopped at its budget packs each unfinished run
# (checkpoint, partial outputs, log) into RECORD/parked/; a sitting on a "new machine" (an empty
# OUT, the same RECORD) unpacks them and the runs continue from their checkpoints, further on in
# simulated time; a parked run that finishes has its archive removed; --park-only packs without a
# sitting; contradicting options are refused. The sittings run the decks with an entry replaced
# (--vary, as a point of a fit does) and one seed; --conditions runs one condition's.
# Two sittings of 18 s on the 12 % full decks, two runs at a time, and two of one condition on a
# 0.5 kg charge, the second to its end (about a minute and a half).
#   test_validation_campaign.sh SOURCE_DIR BUILD_DIR
# The campaign runs only a clean build of a commit: run it on a build of a checkout without changes.
set -euo pipefail
src=$1 build=$2
work=$(mktemp -d /tmp/silo-campaign-test-XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

short=$(git -C "$src" rev-parse --short=12 HEAD)
built=$("$build/bin/silo" --version)
[[ $built == *"(commit $short)" ]] ||
  fail "this test needs the build of a checkout without changes (the campaign refuses others): $built, HEAD $short"
export SILO_CAMPAIGN_CACHE=$work/cache
mkdir -p "$SILO_CAMPAIGN_CACHE/$short/bin"
ln -s "$build/bin/silo" "$SILO_CAMPAIGN_CACHE/$short/bin/silo"
campaign=$src/bench/validation-campaign
simulated() { grep -o 't = [0-9.]* s simulated' "$1" | tail -1 | grep -o '[0-9.]*'; }
sitting_line='^# .* sitting of at most '  # the header line of each sitting in a campaign.log
sittings() { grep -c "$sitting_line" "$1"; }

# Sitting 1: stopped at its budget, its two runs parked.
"$campaign" --commit HEAD --out "$work/out1" --record "$work/record" --moisture 12 --jobs 2 --hours 0.005 \
  --seeds 1 --vary 'Particle-particle/Friction=0.3' --vary 'Procedure/Maximum discharge time=20' \
  --vary-for 'soy12_d50:Procedure/Maximum discharge time=30' \
  > "$work/sitting1.txt" 2>&1 || fail "sitting 1 exited $?: $(tail -5 "$work/sitting1.txt")"
for run in soy12_d40_seed1 soy12_d50_seed1; do
  [[ -f $work/record/parked/$run.tar.xz ]] || fail "sitting 1 did not park $run: $(tail -8 "$work/sitting1.txt")"
done
[[ $(ls "$work/record/parked" | wc -l) -eq 2 ]] || fail "parked more than the two runs: $(ls "$work/record/parked")"
# One SIGTERM reaches silo validate at the budget: a second would end the runs without a checkpoint.
if grep -q 'a second signal' "$work/sitting1.txt"; then fail "silo validate got the budget's SIGTERM twice"; fi
grep -q '2 of them parked in' "$work/sitting1.txt" || fail "sitting 1 does not say where it parked: $(tail -2 "$work/sitting1.txt")"
grep -A12 '^subsection Particle-particle' "$work/out1/cases/soy12_d40.prm" | grep -q '^  set Friction = 0.3$' ||
  fail "--vary did not set the bean-on-bean friction of the decks in OUT/cases"
# --vary-for: one condition's deck only, after the --vary entries
for run in soy12_d40:20 soy12_d50:30 soy12_d60:20; do
  grep -q "^  set Maximum discharge time = ${run#*:}\$" "$work/out1/cases/${run%:*}.prm" ||
    fail "${run%:*}.prm in OUT/cases has not Maximum discharge time = ${run#*:}: $(grep 'Maximum discharge' "$work/out1/cases/${run%:*}.prm")"
done
if "$campaign" --commit HEAD --out "$work/out1" --vary-for 'soy13_d50:Procedure/Maximum discharge time=30' > "$work/bad.txt" 2>&1 ||
   ! grep -q 'there is no condition soy13_d50' "$work/bad.txt"; then
  fail "--vary-for of a condition without a deck: $(cat "$work/bad.txt")"
fi
t1=$(simulated "$work/out1/runs/soy12_d40/seed1.log")
[[ -n $t1 ]] || fail "sitting 1's soy12_d40 run printed no progress"

# Sitting 2, another machine: OUT is empty; the parked runs are unpacked and continue.
"$campaign" --commit HEAD --out "$work/out2" --record "$work/record" --moisture 12 --jobs 2 --hours 0.005 \
  --seeds 1 --vary 'Particle-particle/Friction=0.3' --vary 'Procedure/Maximum discharge time=20' \
  --vary-for 'soy12_d50:Procedure/Maximum discharge time=30' \
  > "$work/sitting2.txt" 2>&1 || fail "sitting 2 exited $?: $(tail -5 "$work/sitting2.txt")"
grep -q 'soy12_d40/seed1 unpacked from' "$work/sitting2.txt" || fail "sitting 2 did not unpack: $(head -5 "$work/sitting2.txt")"
grep -q '2 continued from their checkpoints' "$work/sitting2.txt" ||
  fail "sitting 2's runs did not continue from their checkpoints: $(grep 'silo validate:' "$work/sitting2.txt" | head -3)"
t2=$(simulated "$work/out2/runs/soy12_d40/seed1.log")
awk -v a="$t1" -v b="$t2" 'BEGIN { exit !(b > a) }' || fail "soy12_d40 did not get further: t = $t1 s, then $t2 s"
# The record's log keeps both sittings: the fresh OUT's log began from it, not from nothing.
[[ $(sittings "$work/record/campaign.log") -eq 2 ]] ||
  fail "the record's campaign.log does not hold both sittings: $(grep "$sitting_line" "$work/record/campaign.log")"

# A parked run that finishes in the next sitting: its archive is removed and its files are kept in
# RECORD; --conditions runs only the named condition (only its deck in OUT/cases). The first sitting
# is stopped by a SIGTERM of the script (as Ctrl-C stops one) once the run has begun its fill, in its
# time loop: a run signalled in its setup has no checkpoint to park, and a budget alone races the
# machine's load. A 0.5 kg charge through 60 mm, about 1,600 beans, takes some 15 s of a core.
tiny=(--commit HEAD --record "$work/record_tiny" --moisture 12 --conditions soy12_d60 --jobs 2 --seeds 1
      --vary 'Procedure/Fill mass=0.5')
"$campaign" "${tiny[@]}" --out "$work/tiny1" --hours 0.05 > "$work/tiny1.txt" 2>&1 &
sitting=$!
for _ in $(seq 1200); do
  if grep -qs ' s: fill$' "$work/tiny1/runs/soy12_d60/seed1.log"; then break; fi
  sleep 0.1
done
kill -TERM "$sitting" 2> /dev/null || fail "the 0.5 kg sitting ended before it was stopped: $(tail -5 "$work/tiny1.txt")"
wait "$sitting" || fail "the stopped sitting of the 0.5 kg charge exited $?: $(tail -5 "$work/tiny1.txt")"
[[ -f $work/record_tiny/parked/soy12_d60_seed1.tar.xz ]] || fail "the 0.5 kg sitting parked nothing: $(tail -5 "$work/tiny1.txt")"
grep -q '1 of them parked in' "$work/tiny1.txt" || fail "the 0.5 kg sitting does not count what it parked: $(tail -2 "$work/tiny1.txt")"
"$campaign" "${tiny[@]}" --out "$work/tiny2" --hours 0.05 > "$work/tiny2.txt" 2>&1 ||
  fail "the 0.5 kg charge's second sitting exited $?: $(tail -5 "$work/tiny2.txt")"
grep -q 'every run (seeds 1-1) of 12 % of soy12_d60 has finished' "$work/tiny2.txt" ||
  fail "the 0.5 kg charge did not finish: $(tail -5 "$work/tiny2.txt")"
grep -q 'soy12_d60/seed1 finished: removed' "$work/tiny2.txt" || fail "no archive removed: $(tail -8 "$work/tiny2.txt")"
[[ -z $(ls "$work/record_tiny/parked" 2> /dev/null) ]] || fail "archives of finished runs left: $(ls "$work/record_tiny/parked")"
[[ -f $work/record_tiny/runs/soy12_d60/seed1/dem/summary.json ]] || fail "the finished run is not in RECORD"
# The finished set's tables and report are the record's too, as silo validate wrote them.
for f in validation.csv runs.csv mfi.csv mass_profiles.csv predictions.csv report/index.html; do
  cmp -s "$work/tiny2/$f" "$work/record_tiny/$f" || fail "RECORD has not the finished set's $f"
done
[[ $(ls "$work/tiny2/cases") == soy12_d60.prm && $(ls "$work/record_tiny/runs") == soy12_d60 ]] ||
  fail "--conditions soy12_d60 ran more: cases $(ls "$work/tiny2/cases"), runs $(ls "$work/record_tiny/runs")"

# --conditions: an unknown condition and one outside --moisture are refused.
if "$campaign" "${tiny[@]}" --out "$work/probe" --conditions soy12_d45 > "$work/bad.txt" 2>&1 ||
   ! grep -q 'there is no condition soy12_d45' "$work/bad.txt"; then
  fail "--conditions of a condition without a deck: $(cat "$work/bad.txt")"
fi
if "$campaign" "${tiny[@]}" --out "$work/probe" --conditions soy60_d40 > "$work/bad.txt" 2>&1 ||
   ! grep -q 'soy60_d40 is not of --moisture 12' "$work/bad.txt"; then
  fail "--conditions outside --moisture: $(cat "$work/bad.txt")"
fi

# --park-only packs without a sitting; --park-only with --no-park is refused.
rm -rf "$work/record/parked"
before=$(sittings "$work/out2/campaign.log")
"$campaign" --commit HEAD --out "$work/out2" --record "$work/record" --park-only > "$work/park.txt" 2>&1 ||
  fail "--park-only exited $?: $(cat "$work/park.txt")"
[[ -f $work/record/parked/soy12_d50_seed1.tar.xz ]] || fail "--park-only did not park: $(cat "$work/park.txt")"
after=$(sittings "$work/out2/campaign.log")
[[ $after -eq $before ]] || fail "--park-only started a sitting: $before sittings in OUT's log before, $after after"
if "$campaign" --commit HEAD --out "$work/out2" --park-only --no-park > /dev/null 2>&1; then
  fail "--park-only --no-park was accepted"
fi
if "$campaign" --commit HEAD --out "$work/out3" --vary 'Bogus/Entry=1' > "$work/bogus.txt" 2>&1; then
  fail "--vary of an entry the decks lack was accepted"
fi
grep -q "sets no 'Bogus/Entry'" "$work/bogus.txt" || fail "the refused --vary does not say why: $(cat "$work/bogus.txt")"
[[ ! -e $work/out3 ]] || fail "a refused --vary wrote $work/out3"
for repeat in "--vary Particle-particle/Friction=0.2 --vary Particle-particle/Friction=0.3" \
              "--vary-for soy12_d40:Particle-particle/Friction=0.2 --vary-for soy12_d40:Particle-particle/Friction=0.3"; do
  # (--park-only: were the repeat let through, no sitting would start)
  # shellcheck disable=SC2086  # (the options split into words)
  if "$campaign" --commit HEAD --out "$work/out3" --park-only $repeat > "$work/repeat.txt" 2>&1 ||
     ! grep -q "twice: give each entry one value" "$work/repeat.txt"; then
    fail "an entry varied twice ($repeat) was not refused: $(cat "$work/repeat.txt")"
  fi
done

# The default RECORD's name is the same whatever the order of the --vary and --vary-for options: a
# copy of the script in a repository of its own parks a (made-up) checkpoint into its default record.
mkdir -p "$work/root/bench" "$work/fake/runs/soy12_d40/seed1/dem"
cp "$campaign" "$src/bench/deck-entries.sh" "$work/root/bench/"
ln -s "$src/cases" "$work/root/cases"
git -C "$work/root" init -q && git -C "$work/root" -c user.name=t -c user.email=t@t commit -q --allow-empty -m t
echo checkpoint > "$work/fake/runs/soy12_d40/seed1/dem/checkpoint.bin"
for order in "--vary Procedure/Jam~time=3 --vary Particle-particle/Friction=0.2 --vary-for soy12_d50:Procedure/Jam~time=4 --vary-for soy12_d40:Procedure/Jam~time=5" \
             "--vary-for soy12_d40:Procedure/Jam~time=5 --vary Particle-particle/Friction=0.2 --vary-for soy12_d50:Procedure/Jam~time=4 --vary Procedure/Jam~time=3"; do
  args=()
  for a in $order; do args+=("${a//\~/ }"); done  # (Jam~time: an entry name with a space)
  "$work/root/bench/validation-campaign" --commit HEAD --out "$work/fake" --park-only "${args[@]}" > "$work/order.txt" 2>&1 ||
    fail "--park-only with --vary exited $?: $(cat "$work/order.txt")"
done
records=$(ls "$work/root/results/validation")
[[ $records == "campaign_$(git -C "$work/root" rev-parse --short=12 HEAD)_particle-particle-friction0.2_procedure-jam-time3_soy12_d40-procedure-jam-time5_soy12_d50-procedure-jam-time4" ]] ||
  fail "the record's name depends on the order of the options, or is not the entries' in name order: $records"
echo "validation-campaign: all checks passed"
