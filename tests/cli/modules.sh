#!/usr/bin/env bash
# The loadable modules (docs/develop.md, "Modules"): the program itself links neither
# OpenCV nor matio nor a numerical library; ambkit-canvas.so is loaded by the first
# picture, ambkit-mat.so by the first .mat file and ambkit-num.so by the commands over
# BLAS, LAPACK, SuiteSparse, ARPACK and FFTW (and their help texts), each only then; a
# missing, broken or foreign module is an error that names the file, the folders looked
# in and the loader's reason, with exit status 2 and no output file left behind.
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
NUMLIBS='(blas|lapack|cholmod|umfpack|klu|arpack|fftw|comedi)'
if grep -Eq "NEEDED.*$NUMLIBS" needed.txt; then
  fail "ambkit links a numerical library itself"; grep NEEDED needed.txt >&2
else ok; fi
[ -f "$DIR/ambkit-canvas.so" ] && [ -f "$DIR/ambkit-mat.so" ] && [ -f "$DIR/ambkit-num.so" ] && ok ||
  fail "no ambkit-canvas.so, ambkit-mat.so and ambkit-num.so beside $AMBKIT"
readelf -d "$DIR/ambkit-canvas.so" | grep -q 'NEEDED.*opencv_imgproc' && ok || fail "canvas module without OpenCV"
readelf -d "$DIR/ambkit-mat.so" | grep -q 'NEEDED.*matio' && ok || fail "mat module without matio"
readelf -d "$DIR/ambkit-num.so" > num-needed.txt
for lib in lapack cholmod klu arpack fftw3; do
  grep -q "NEEDED.*lib$lib" num-needed.txt && ok || fail "num module without lib$lib"
done
# the numerics module keeps its own copies of the stages' code (no amb_* or acq_* symbol
# of it exported, so none of its calls goes to the program's copies) ...
if nm -D --defined-only "$DIR/ambkit-num.so" | grep -Eq ' (amb|acq)_'; then
  fail "ambkit-num.so exports stage functions"; nm -D --defined-only "$DIR/ambkit-num.so" | grep -E ' (amb|acq)_' | head -3 >&2
else ok; fi
# ... while the canvas and mat modules, also loaded from inside it, call back into the
# program: each amb_* and acq_* function they need is in the program's symbol table
for m in canvas mat; do
  missing_syms=""
  for sym in $(nm -D --undefined-only "$DIR/ambkit-$m.so" | awk '$2 ~ /^(amb|acq)_/ { print $2 }'); do
    nm -D --defined-only "$AMBKIT" | grep -q " $sym\$" || missing_syms="$missing_syms $sym"
  done
  [ -z "$missing_syms" ] && ok || fail "ambkit-$m.so needs$missing_syms, not in the program"
done

# what each command loads (the loader's own log): --version, rig, info and a command's
# help of the program nothing, a picture the numerics and the canvas, a .mat file only
# the mat module, identify and its help only the numerics
loaded() { LD_DEBUG=files "$@" 2>&1 >/dev/null | sed -n 's/.*file=\([^ ]*\) .*dynamically loaded by.*/\1/p' |
           xargs -r -n1 basename | sort -u | tr '\n' ' '; }
got=$(loaded "$AMBKIT" --version)
[ -z "$got" ] && ok || fail "--version loaded modules: $got"
got=$(loaded "$AMBKIT" rig "$RIG")
[ -z "$got" ] && ok || fail "rig loaded modules: $got"
got=$(loaded "$AMBKIT" info "$LOG")
[ -z "$got" ] && ok || fail "info loaded modules: $got"
got=$(loaded "$AMBKIT" help convert)
[ -z "$got" ] && ok || fail "help convert loaded modules: $got"
# and no numerical library comes in through another door (the loader's list of files)
LD_DEBUG=files "$AMBKIT" info "$LOG" 2>libs.txt >/dev/null
if grep -Eq "file=[^ ]*$NUMLIBS" libs.txt; then
  fail "info loaded a numerical library"; grep -E "file=[^ ]*$NUMLIBS" libs.txt | head -3 >&2
else ok; fi
got=$(loaded "$AMBKIT" help identify)
[ "$got" = "ambkit-num.so " ] && ok || fail "help identify loaded '$got', expected ambkit-num.so"
got=$(loaded "$AMBKIT" identify "$RIG" "$S/runup-kp12400.amb" "$LOG" --method fit)
[ "$got" = "ambkit-num.so " ] && ok || fail "identify loaded '$got', expected ambkit-num.so"
got=$(loaded "$AMBKIT" plot modes "$RIG" -o modes.png)
[ "$got" = "ambkit-canvas.so ambkit-num.so " ] && ok ||
  fail "plot modes loaded '$got', expected ambkit-canvas.so and ambkit-num.so"
[ -s modes.png ] && ok || fail "plot modes wrote no picture"
got=$(loaded "$AMBKIT" convert "$LOG" -o run.mat)
[ "$got" = "ambkit-mat.so " ] && ok || fail "convert to .mat loaded '$got', expected ambkit-mat.so"
got=$(loaded "$AMBKIT" info run.mat)
[ "$got" = "ambkit-mat.so " ] && ok || fail "info run.mat loaded '$got', expected ambkit-mat.so"
# a .mat file read by a command of the numerics module: the mat module loaded from it
got=$(loaded "$AMBKIT" sync "$RIG" run.mat --revs 10)
[ "$got" = "ambkit-mat.so ambkit-num.so " ] && ok || fail "sync run.mat loaded '$got'"

# missing: AMBKIT_MODULE_DIR names a folder without the module (empty, or with only the
# numerics module: links to the built ones)
mkdir empty nocanvas nomat
ln -s "$DIR/ambkit-num.so" "$DIR/ambkit-mat.so" nocanvas/
ln -s "$DIR/ambkit-num.so" "$DIR/ambkit-canvas.so" nomat/
missing() {   # missing MODULE FOLDER CMD...: exit 2 and a message that names what and where
  local mod=$1 dir=$TMP/$2; shift 2
  AMBKIT_MODULE_DIR="$dir" expect_status 2 "$@"
  expect_grep "^ambkit: $dir/ambkit-$mod.so: cannot load the module for .*No such file.*looked in $dir \(set by AMBKIT_MODULE_DIR\)" "$TMP/err"
}
missing canvas nocanvas "$AMBKIT" plot modes "$RIG" -o m2.png
[ ! -e m2.png ] && [ -z "$(ls m2.png* 2>/dev/null)" ] && ok || fail "a missing module left $(ls m2.png*)"
missing canvas nocanvas "$AMBKIT" plot orbit "$RIG" "$LOG" --speed 3000rpm -o orbit.png
missing mat empty "$AMBKIT" convert "$LOG" -o run2.mat
[ -z "$(ls run2.mat* 2>/dev/null)" ] && ok || fail "a missing module left $(ls run2.mat*)"
missing mat empty "$AMBKIT" info run.mat
missing mat nomat "$AMBKIT" sync "$RIG" run.mat --revs 10
# a report page is not written without its pictures
missing canvas nocanvas "$AMBKIT" report identify "$RIG" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" \
  "$S/runup-kp18400.amb" -o page.html
[ ! -e page.html ] && ok || fail "report wrote a page without its pictures"
# the numerics: its commands and their help texts stop, nothing written
missing num empty "$AMBKIT" identify "$RIG" "$S/runup-kp12400.amb" "$LOG"
expect_grep "the module for the numerical commands \(BLAS, LAPACK, SuiteSparse, ARPACK, FFTW\)" "$TMP/err"
missing num empty "$AMBKIT" help identify
[ ! -s "$TMP/out" ] && ok || fail "help identify without the module printed $(head -1 "$TMP/out")"
missing num empty "$AMBKIT" modes --help
missing num empty "$AMBKIT" simulate "$RIG" -o sim.amb
[ -z "$(ls sim.amb* 2>/dev/null)" ] && ok || fail "a missing module left $(ls sim.amb*)"
# the other commands do not need them
AMBKIT_MODULE_DIR="$TMP/empty" expect_status 0 "$AMBKIT" info "$LOG"
AMBKIT_MODULE_DIR="$TMP/empty" expect_status 0 "$AMBKIT" --version
AMBKIT_MODULE_DIR="$TMP/empty" expect_status 0 "$AMBKIT" rig "$RIG"
AMBKIT_MODULE_DIR="$TMP/empty" expect_status 0 "$AMBKIT" convert "$LOG" -o run3.csv
AMBKIT_MODULE_DIR="$TMP/empty" expect_status 0 "$AMBKIT" help
expect_grep '^  identify +AMB current gain' "$TMP/out"
AMBKIT_MODULE_DIR="$TMP/empty" expect_status 0 "$AMBKIT" help serve
expect_grep '^usage: ambkit serve' "$TMP/out"

# broken: not a shared object
mkdir broken brokennum
echo "not a module" > broken/ambkit-canvas.so
ln -s "$DIR/ambkit-num.so" broken/
AMBKIT_MODULE_DIR="$TMP/broken" expect_status 2 "$AMBKIT" plot modes "$RIG" -o m3.png
expect_grep "^ambkit: $TMP/broken/ambkit-canvas.so: cannot load the module for pictures \(OpenCV\): $TMP/broken/ambkit-canvas.so: " "$TMP/err"
echo "not a module" > brokennum/ambkit-num.so
AMBKIT_MODULE_DIR="$TMP/brokennum" expect_status 2 "$AMBKIT" modes "$RIG"
expect_grep "^ambkit: $TMP/brokennum/ambkit-num.so: cannot load the module for the numerical commands .*: $TMP/brokennum/ambkit-num.so: " "$TMP/err"

# the default places: the program's folder, then ../lib/ambkit from there
mkdir -p inst/bin inst/lib/ambkit
cp "$AMBKIT" inst/bin/
expect_status 2 inst/bin/ambkit plot modes "$RIG" -o m4.png
expect_grep "looked in $TMP/inst/bin and $TMP/inst/bin/../lib/ambkit \(beside the program" "$TMP/err"
expect_grep "inst/bin/../lib/ambkit/ambkit-num.so: cannot load the module for the numerical commands" "$TMP/err"
cp "$DIR/ambkit-num.so" inst/lib/ambkit/
expect_status 2 inst/bin/ambkit plot modes "$RIG" -o m4.png
expect_grep "inst/bin/../lib/ambkit/ambkit-canvas.so: cannot load the module for pictures" "$TMP/err"
cp "$DIR/ambkit-canvas.so" inst/lib/ambkit/
AMBKIT_MODULE_DIR= expect_status 0 inst/bin/ambkit plot modes "$RIG" -o m4.png

# a module from another build (its table's version) and one without the table
if command -v cc >/dev/null; then
  mkdir foreign notable foreignnum
  echo 'const unsigned ambkit_canvas_module = 999;' | cc -shared -fPIC -x c - -o foreign/ambkit-canvas.so
  echo 'int unrelated = 1;' | cc -shared -fPIC -x c - -o notable/ambkit-canvas.so
  ln -s "$DIR/ambkit-num.so" foreign/
  ln -s "$DIR/ambkit-num.so" notable/
  echo 'const unsigned ambkit_num_module = 999;' | cc -shared -fPIC -x c - -o foreignnum/ambkit-num.so
  AMBKIT_MODULE_DIR="$TMP/foreignnum" expect_status 2 "$AMBKIT" help balance
  expect_grep "ambkit-num.so: the module for the numerical commands .* is from another build of ambkit \(table version 999, this program needs [0-9]+\)" "$TMP/err"
  AMBKIT_MODULE_DIR="$TMP/foreign" expect_status 2 "$AMBKIT" plot modes "$RIG" -o m5.png
  expect_grep "ambkit-canvas.so: the module for pictures \(OpenCV\) is from another build of ambkit \(table version 999, this program needs [0-9]+\)" "$TMP/err"
  AMBKIT_MODULE_DIR="$TMP/notable" expect_status 2 "$AMBKIT" plot modes "$RIG" -o m5.png
  expect_grep "ambkit-canvas.so: the module for pictures \(OpenCV\) has no table ambkit_canvas_module" "$TMP/err"
fi
finish
