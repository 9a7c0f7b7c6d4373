#!/usr/bin/env bash
# The loadable modules (docs/develop.md, "Modules"): the program itself links neither
# OpenCV nor matio; ambkit-canvas.so is loaded by the first picture and ambkit-mat.so by
# the first .mat file, each only then; a missing, broken or foreign module is an error
# that names the file, the folders looked in and the loader's reason, with exit status 2
# and no output file left behind.
set -u
. "$(dirname "$0")/lib.bash"
S=${AMBKIT_SAMPLES:?}
RIG="$S/bath-rig.yaml"
LOG="$S/runup-kp15900.amb"
DIR=$(dirname "$AMBKIT")
cd "$TMP" || exit 1

# the program's own dependencies, and the modules' (what moved out of every start)
readelf -d "$AMBKIT" > needed.txt
if grep -Eq 'NEEDED.*(opencv|matio|hdf5|png)' needed.txt; then
  fail "ambkit links OpenCV, matio, HDF5 or libpng itself"; grep NEEDED needed.txt >&2
else ok; fi
[ -f "$DIR/ambkit-canvas.so" ] && [ -f "$DIR/ambkit-mat.so" ] && ok ||
  fail "no ambkit-canvas.so and ambkit-mat.so beside $AMBKIT"
readelf -d "$DIR/ambkit-canvas.so" | grep -q 'NEEDED.*opencv_imgproc' && ok || fail "canvas module without OpenCV"
readelf -d "$DIR/ambkit-mat.so" | grep -q 'NEEDED.*matio' && ok || fail "mat module without matio"

# what each command loads (the loader's own log): --version nothing, a picture only the
# canvas, a .mat file only the mat module
loaded() { LD_DEBUG=files "$@" 2>&1 >/dev/null | sed -n 's/.*file=\([^ ]*\) .*dynamically loaded by.*/\1/p' |
           xargs -r -n1 basename | sort -u | tr '\n' ' '; }
got=$(loaded "$AMBKIT" --version)
[ -z "$got" ] && ok || fail "--version loaded modules: $got"
got=$(loaded "$AMBKIT" plot modes "$RIG" -o modes.png)
[ "$got" = "ambkit-canvas.so " ] && ok || fail "plot modes loaded '$got', expected ambkit-canvas.so"
[ -s modes.png ] && ok || fail "plot modes wrote no picture"
got=$(loaded "$AMBKIT" convert "$LOG" -o run.mat)
[ "$got" = "ambkit-mat.so " ] && ok || fail "convert to .mat loaded '$got', expected ambkit-mat.so"
got=$(loaded "$AMBKIT" info run.mat)
[ "$got" = "ambkit-mat.so " ] && ok || fail "info run.mat loaded '$got', expected ambkit-mat.so"

# missing: AMBKIT_MODULE_DIR names an empty folder
mkdir empty
missing() {   # missing MODULE CMD...: exit 2 and a message that names what and where
  local mod=$1; shift
  AMBKIT_MODULE_DIR="$TMP/empty" expect_status 2 "$@"
  expect_grep "^ambkit: $TMP/empty/ambkit-$mod.so: cannot load the module for .*No such file.*looked in $TMP/empty \(set by AMBKIT_MODULE_DIR\)" "$TMP/err"
}
missing canvas "$AMBKIT" plot modes "$RIG" -o m2.png
[ ! -e m2.png ] && [ -z "$(ls m2.png* 2>/dev/null)" ] && ok || fail "a missing module left $(ls m2.png*)"
missing canvas "$AMBKIT" plot orbit "$RIG" "$LOG" --speed 3000rpm -o orbit.png
missing mat "$AMBKIT" convert "$LOG" -o run2.mat
[ -z "$(ls run2.mat* 2>/dev/null)" ] && ok || fail "a missing module left $(ls run2.mat*)"
missing mat "$AMBKIT" info run.mat
# a report page is not written without its pictures
missing canvas "$AMBKIT" report identify "$RIG" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" \
  "$S/runup-kp18400.amb" -o page.html
[ ! -e page.html ] && ok || fail "report wrote a page without its pictures"
# the other commands do not need them
AMBKIT_MODULE_DIR="$TMP/empty" expect_status 0 "$AMBKIT" info "$LOG"

# broken: not a shared object
mkdir broken
echo "not a module" > broken/ambkit-canvas.so
AMBKIT_MODULE_DIR="$TMP/broken" expect_status 2 "$AMBKIT" plot modes "$RIG" -o m3.png
expect_grep "^ambkit: $TMP/broken/ambkit-canvas.so: cannot load the module for pictures \(OpenCV\): $TMP/broken/ambkit-canvas.so: " "$TMP/err"

# the default places: the program's folder, then ../lib/ambkit from there
mkdir -p inst/bin inst/lib/ambkit
cp "$AMBKIT" inst/bin/
expect_status 2 inst/bin/ambkit plot modes "$RIG" -o m4.png
expect_grep "looked in $TMP/inst/bin and $TMP/inst/bin/../lib/ambkit \(beside the program" "$TMP/err"
cp "$DIR/ambkit-canvas.so" inst/lib/ambkit/
AMBKIT_MODULE_DIR= expect_status 0 inst/bin/ambkit plot modes "$RIG" -o m4.png

# a module from another build (its table's version) and one without the table
if command -v cc >/dev/null; then
  mkdir foreign notable
  echo 'const unsigned ambkit_canvas_module = 999;' | cc -shared -fPIC -x c - -o foreign/ambkit-canvas.so
  echo 'int unrelated = 1;' | cc -shared -fPIC -x c - -o notable/ambkit-canvas.so
  AMBKIT_MODULE_DIR="$TMP/foreign" expect_status 2 "$AMBKIT" plot modes "$RIG" -o m5.png
  expect_grep "ambkit-canvas.so: the module for pictures \(OpenCV\) is from another build of ambkit \(table version 999, this program needs [0-9]+\)" "$TMP/err"
  AMBKIT_MODULE_DIR="$TMP/notable" expect_status 2 "$AMBKIT" plot modes "$RIG" -o m5.png
  expect_grep "ambkit-canvas.so: the module for pictures \(OpenCV\) has no table ambkit_canvas_module" "$TMP/err"
fi
finish
