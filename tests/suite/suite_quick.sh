#!/usr/bin/env bash
# `vsrun suite quick --law mine=examples/python/mean_ibvs.py:MeanIbvs` writes a card for mine and
# the five built-in laws and the leaderboard, and the cards say what docs/REPRODUCTION.md
# reproduces (check_cards.py); a small suite run twice, on 1 and on 2 threads, gives the same
# card.json bytes but the timings.
#   suite_quick.sh VSRUN SOURCE_DIR WORK_DIR
set -u
vsrun=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work" || exit 1
fail() { echo "suite_quick: $*" >&2; exit 1; }
py="$src/.venv/bin/python"
start=$SECONDS
"$vsrun" suite quick --law "mine=$src/examples/python/mean_ibvs.py:MeanIbvs" --out "$work/out" \
  --threads 2 -q > "$work/quick.out" 2> "$work/quick.err" || { cat "$work/quick.err" >&2; fail "quick: exit $?"; }
echo "suite_quick: quick suite in $((SECONDS - start)) s (load $(cut -d' ' -f1-3 /proc/loadavg))"
"$py" "$src/tests/suite/check_cards.py" "$work/out/quick" || fail "the quick suite's cards"

for threads in 1 2; do
  "$vsrun" suite "$src/tests/suite/tiny.yaml" --law "mine=$src/examples/python/mean_ibvs.py:MeanIbvs" \
    --out "$work/tiny$threads" --threads $threads -q > /dev/null 2> "$work/tiny$threads.err" \
    || { cat "$work/tiny$threads.err" >&2; fail "tiny on $threads threads: exit $?"; }
done
for law in ibvs hvs 2.5d kd pcsh mine; do
  for t in 1 2; do
    "$py" -c 'import json, sys; c = json.load(open(sys.argv[1])); c.pop("timings"); print(json.dumps(c, sort_keys=True))' \
      "$work/tiny$t/tiny/cards/$law/card.json" > "$work/tiny$t.$law.json" || fail "tiny: $law's card"
  done
  cmp -s "$work/tiny1.$law.json" "$work/tiny2.$law.json" || fail "tiny: $law's card.json differs between the runs"
  grep -q '"timings"' "$work/tiny1/tiny/cards/$law/card.json" || fail "tiny: $law's card has no timings"
done
echo "suite_quick: ok"
