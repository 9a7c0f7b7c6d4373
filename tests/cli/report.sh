#!/usr/bin/env bash
# ambkit report identify / balance: one self-contained HTML page per job, rendered in a
# real browser (headless Chromium from Debian, installed by scripts/setup.sh): it loads
# without errors, its pictures decode (their width as the browser decoded them), and the
# tables' text is in the rendered DOM; the checksums are those of sha256sum; bad input.
set -u
. "$(dirname "$0")/lib.bash"
S="$AMBKIT_SAMPLES"
RIG="$S/bath-rig.yaml"
RUNS="$S/runup-kp12400.amb $S/runup-kp15900.amb $S/runup-kp18400.amb"
BROWSER=$(command -v chromium || command -v chromium-browser || true)
[ -n "$BROWSER" ] || echo "SKIP (browser part): chromium is not installed here; scripts/setup.sh installs it and CI has it"
# render PAGE: the DOM after load into $TMP/dom.html, the browser's messages into $TMP/chrome.err
render() {
  timeout 120 "$BROWSER" --headless --no-sandbox --disable-gpu --user-data-dir="$TMP/chrome" \
    --virtual-time-budget=5000 --enable-logging=stderr --v=0 --dump-dom "file://$1" \
    >"$TMP/dom.html" 2>"$TMP/chrome.err"
}
# no page error: nothing failed to load, no script error (dbus and GPU noise aside)
page_errors() { grep -E 'CONSOLE|Failed to load|net::ERR|Uncaught' "$TMP/chrome.err" | head -5; }

# --- identify ------------------------------------------------------------------------
# shellcheck disable=SC2086
expect_status 0 "$AMBKIT" report identify "$RIG" $RUNS -o "$TMP/identify.html"
expect_grep '^report  .*identify.html \([0-9]+ bytes, 4 input files\)' "$TMP/out"
P="$TMP/identify.html"
# self-contained: no reference to anything outside the file
if grep -Eq '(src|href)="(https?:|file:|/)' "$P"; then fail "the page refers to outside files"; else ok; fi
expect_grep 'src="data:image/png;base64,iVBOR' "$P"
expect_grep '@media print' "$P"
# the exact command, the version, the checksums (sha256sum's)
expect_grep "report identify $RIG" "$P"
expect_grep "<dd id=\"version\">$("$AMBKIT" --version | cut -d' ' -f2)</dd>" "$P"
for f in $RIG $RUNS; do
  expect_grep "$(sha256sum "$f" | cut -d' ' -f1)" "$P"
  expect_grep ">$(stat -c %s "$f")<" "$P"
done
# the table's numbers are identify's own: Method 2's ki of axis r as identify's text
# report prints it (kept on the page, the same run) is in the results table
ki=$(sed -n '/<pre class="report">/,/<\/pre>/p' "$P" | awk '$1 == "ki_r" {print $2; exit}')
# (the table keeps 3 decimals, the text 4 significant digits: equal to the text's last
# digit, compared as numbers)
[ -n "$ki" ] && python3 - "$P" "$ki" <<'PY' && ok || fail "ki_r of identify's text report ($ki) not in the results table"
import re, sys
page, ki = open(sys.argv[1]).read(), sys.argv[2]
half = 0.5 * 10 ** -(len(ki.split(".")[1]) if "." in ki else 0)
cells = [float(c) for c in re.findall(r"<td>(-?[0-9]+\.?[0-9]*)</td>", page)]
sys.exit(0 if any(abs(c - float(ki)) <= half + 1e-12 for c in cells) else 1)
PY
# one format per column in every table (no 847777 beside 1.17027e+06)
python3 "$(dirname "$0")/report_columns.py" "$P" >&2 && ok || fail "identify page: mixed number formats"
if [ -n "$BROWSER" ]; then
  render "$P" && ok || fail "chromium could not render $P"
  e=$(page_errors); [ -z "$e" ] && ok || fail "page errors: $e"
  expect_grep '<table id="results">' "$TMP/dom.html"
  expect_grep 'Method 1 \(critical speeds\)' "$TMP/dom.html"
  expect_grep 'Method 2 \(whole response\)' "$TMP/dom.html"
  expect_grep '<table id="runs">' "$TMP/dom.html"
  expect_grep 'samples/runup-kp15900.amb|runup-kp15900.amb' "$TMP/dom.html"
  expect_grep '<table id="peaks">' "$TMP/dom.html"
  expect_grep 'data-decoded-width="1500"' "$TMP/dom.html"   # the picture decoded
  expect_grep 'ambkit identify: rig' "$TMP/dom.html"       # the text report
  # a screenshot: the browser lays it out and paints it
  timeout 120 "$BROWSER" --headless --no-sandbox --disable-gpu --user-data-dir="$TMP/chrome" \
    --window-size=1200,2400 --screenshot="$TMP/shot.png" "file://$P" >/dev/null 2>&1
  [ "$(stat -c %s "$TMP/shot.png" 2>/dev/null || echo 0)" -gt 50000 ] && ok || fail "no screenshot of the page"
fi

# --- balance -------------------------------------------------------------------------
runs() { local l="" sp; for sp in 2000 2400; do l="$l${l:+,}$S/balance-$1-${sp}rpm.amb"; done; echo "$l"; }
expect_status 0 "$AMBKIT" report balance "$RIG" --ref "$(runs ref)" \
  --trial "disk1=7g@0:$(runs trial1)" --trial "disk2=7g@15:$(runs trial2)" \
  --trial "disk3=7g@30:$(runs trial3)" --speeds 2000rpm,2400rpm -o "$TMP/balance.html"
expect_grep '9 input files' "$TMP/out"
B="$TMP/balance.html"
expect_grep "$(sha256sum "$S/balance-trial2-2400rpm.amb" | cut -d' ' -f1)" "$B"
# balance's own corrections: the table of 'ambkit balance' gives disk1's mass
"$AMBKIT" balance "$RIG" --ref "$(runs ref)" --trial "disk1=7g@0:$(runs trial1)" \
  --trial "disk2=7g@15:$(runs trial2)" --trial "disk3=7g@30:$(runs trial3)" \
  --speeds 2000rpm,2400rpm > "$TMP/bal.txt"
m=$(awk '/^correction/ {on=1; next} on && $1 == "disk1" {print $2; exit}' "$TMP/bal.txt")
[ -n "$m" ] && expect_grep "<td>disk1</td><td class=\"l\">yes</td><td>[^<]*</td><td>$m</td>" "$B" || fail "no disk1 mass in balance's table"
expect_grep 'plane disk2 dropped' "$B"                     # the warning
python3 "$(dirname "$0")/report_columns.py" "$B" >&2 && ok || fail "balance page: mixed number formats"
if [ -n "$BROWSER" ]; then
  render "$B" && ok || fail "chromium could not render $B"
  e=$(page_errors); [ -z "$e" ] && ok || fail "page errors: $e"
  expect_grep '<table id="corrections">' "$TMP/dom.html"
  expect_grep '<table id="residuals">' "$TMP/dom.html"
  expect_grep 'in hole' "$TMP/dom.html"
  expect_grep 'data-decoded-width="[1-9][0-9]+"' "$TMP/dom.html"
fi

# --- usage and bad input -------------------------------------------------------------
expect_status 1 "$AMBKIT" report
expect_status 1 "$AMBKIT" report nothing
expect_status 1 "$AMBKIT" report identify "$RIG" $RUNS
expect_grep 'expected -o' "$TMP/err"
expect_status 2 "$AMBKIT" report identify "$RIG" $RUNS -o "$P"       # exists
expect_grep 'force' "$TMP/err"
expect_status 1 "$AMBKIT" report identify "$RIG" $RUNS -o "$TMP/j.html" --json
printf 't,x\n1,2\n' > "$TMP/bad.csv"
expect_status 2 "$AMBKIT" report identify "$RIG" "$TMP/bad.csv" -o "$TMP/bad.html"
expect_grep 'bad.csv' "$TMP/err"
[ ! -e "$TMP/bad.html" ] && ok || fail "a page was written for bad input"
ls "$TMP"/*.part* >/dev/null 2>&1 && fail "temporary files left behind" || ok
finish
