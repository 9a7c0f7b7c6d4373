#!/usr/bin/env bash
# ambkit report balance: the reference run's logs, one per speed, get their spectra: a
# table per log of every station's full spectrum (the whirl radii at +-1X, +-2X, the
# strongest line outside DC's main lobe, DC x and y) and a full-spectrum picture per
# station. The table's numbers are those of `ambkit spectrum --full STATION --nfft 4096
# --pad 4 --json` run here on the same log (the mean over its frames, computed with jq);
# the peak is the 1X (33.33 Hz at 2000 rpm, 40 Hz at 2400 rpm, within a frame bin); one
# number format per column; the page renders in headless Chromium with its pictures
# decoded.
set -u
. "$(dirname "$0")/lib.bash"
S="$AMBKIT_SAMPLES"
RIG="$S/bath-rig.yaml"
runs() { local l="" sp; for sp in 2000 2400; do l="$l${l:+,}$S/balance-$1-${sp}rpm.amb"; done; echo "$l"; }
expect_status 0 "$AMBKIT" report balance "$RIG" --ref "$(runs ref)" \
  --trial "disk1=7g@0:$(runs trial1)" --trial "disk2=7g@15:$(runs trial2)" \
  --trial "disk3=7g@30:$(runs trial3)" --speeds 2000rpm,2400rpm -o "$TMP/balance.html"
B="$TMP/balance.html"
expect_grep '<h2 id="spectra-h">Spectra of the logs at one speed</h2>' "$B"
expect_grep '<caption>Full spectra of [^<]*balance-ref-2000rpm.amb at 2000 rpm' "$B"
expect_grep '<caption>Full spectra of [^<]*balance-ref-2400rpm.amb at 2400 rpm' "$B"
n=$(grep -o 'alt="full spectrum of station [AB]"' "$B" | wc -l)
[ "$n" -eq 4 ] && ok || fail "$n full-spectrum pictures, expected 4 (2 logs x 2 stations)"
# the rows against the spectrum command's own numbers
k=0
for sp in 2000 2400; do
  k=$((k + 1))
  for st in A B; do
    "$AMBKIT" spectrum "$RIG" "$S/balance-ref-${sp}rpm.amb" --full "$st" --nfft 4096 --pad 4 \
        --orders 1,2 --json > "$TMP/s.json" || fail "spectrum --full $st"
    want=$(jq -r 'def m(f): ([.frames[] | f] | add / length);
        [m(.orders[0].forward_amp), m(.orders[0].backward_amp), m(.orders[1].forward_amp),
         m(.orders[1].backward_amp)] | map(. * 1000 | round / 1000) | map(tostring) | join(" ")' "$TMP/s.json")
    pk=$(jq -r '[.frames[] | .peak_Hz] | add / length' "$TMP/s.json")
    dc=$(jq -r 'def m(f): ([.frames[] | f] | add / length); "\(m(.dc_x)) \(m(.dc_y))"' "$TMP/s.json")
    row=$(python3 - "$B" "$k" "$st" <<'PY'
import re, sys
page, k, st = open(sys.argv[1]).read(), sys.argv[2], sys.argv[3]
t = re.search(r'<table id="spectrum%s">(.*?)</table>' % k, page, re.S).group(1)
for r in re.findall(r'<tr>(.*?)</tr>', t, re.S):
    c = [re.sub(r'<[^>]+>', '', x) for x in re.findall(r'<td[^>]*>(.*?)</td>', r, re.S)]
    if c and c[0] == st:
        print(' '.join(c[1:]))
PY
)
    read -r f1 b1 f2 b2 ppk pa dx dy <<< "$row"
    got=$(python3 -c "print(' '.join(str(round(float(v), 3)) for v in '$f1 $b1 $f2 $b2'.split()))")
    want=$(python3 -c "print(' '.join(str(round(float(v), 3)) for v in '$want'.split()))")
    [ "$got" = "$want" ] && ok || fail "$sp rpm station $st: table +-1X, +-2X '$got', spectrum's '$want'"
    python3 - "$ppk" "$pk" "$sp" "$dx" "$dy" $dc <<'PY' && ok || fail "$sp rpm station $st: peak $ppk Hz (spectrum's $pk), DC $dx $dy ($dc)"
import sys
ppk, pk, sp, dx, dy, wx, wy = map(float, sys.argv[1:])
bin = 5000 / 4096          # a frame bin of the 5 kHz logs
ok = abs(ppk - pk) <= 0.005 and abs(ppk - sp / 60) < bin
ok = ok and abs(dx - wx) <= 0.0005 and abs(dy - wy) <= 0.0005
sys.exit(0 if ok else 1)
PY
  done
done
python3 "$(dirname "$0")/report_columns.py" "$B" >&2 && ok || fail "balance page: mixed number formats"
BROWSER=$(command -v chromium || command -v chromium-browser || true)
if [ -n "$BROWSER" ]; then
  timeout 120 "$BROWSER" --headless --no-sandbox --disable-gpu --user-data-dir="$TMP/chrome" \
    --virtual-time-budget=5000 --dump-dom "file://$B" >"$TMP/dom.html" 2>/dev/null && ok ||
    fail "chromium could not render $B"
  expect_grep '<table id="spectrum1">' "$TMP/dom.html"
  expect_grep '<table id="spectrum2">' "$TMP/dom.html"
  n=$(grep -o 'data-decoded-width="1000"' "$TMP/dom.html" | wc -l)
  [ "$n" -eq 4 ] && ok || fail "$n full-spectrum pictures decoded by the browser, expected 4"
else
  echo "SKIP (browser part): chromium is not installed here; scripts/setup.sh installs it"
fi
ls "$TMP"/*.part* >/dev/null 2>&1 && fail "temporary files left behind" || ok
finish
