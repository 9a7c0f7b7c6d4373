#!/usr/bin/env bash
# cpack -G DEB from the build tree into a temporary folder, then the package as dpkg sees
# it: its control fields (the version is ambkit --version's, Depends comes from
# dpkg-shlibdeps: the run-time libraries, no -dev package), its files extracted with
# dpkg-deb -x into a temporary root, and the extracted binary run on the extracted
# samples; the man pages in it name /usr, where the package installs.
set -u
. "$(dirname "$0")/lib.bash"
: "${AMBKIT_BUILD:?the build tree}"
CPACK=${AMBKIT_CPACK:-cpack}
for tool in dpkg-deb dpkg-shlibdeps; do
  command -v "$tool" >/dev/null || { fail "$tool missing (scripts/setup.sh installs dpkg-dev)"; finish; exit; }
done
cd "$TMP" || exit 1
t0=$(date +%s%N)
expect_status 0 "$CPACK" -G DEB --config "$AMBKIT_BUILD/CPackConfig.cmake" -B "$TMP/pkg"
echo "cpack -G DEB: $(( ($(date +%s%N) - t0) / 1000000 )) ms"
deb=$(ls "$TMP"/pkg/ambkit_*.deb 2>/dev/null | head -1)
[ -n "$deb" ] || { fail "no ambkit_*.deb in $TMP/pkg"; sed 's/^/  /' "$TMP/out" | tail -5 >&2; finish; exit; }

# control fields
dpkg-deb -I "$deb" > info.txt || fail "dpkg-deb -I $deb"
sed -n 's/^ Depends: /Depends: /p' info.txt
version=$("$AMBKIT" --version); version=${version#ambkit }
[ "$(dpkg-deb -f "$deb" Package)" = ambkit ] && ok || fail "Package: $(dpkg-deb -f "$deb" Package)"
[ "$(dpkg-deb -f "$deb" Version)" = "$version-1" ] && ok ||
  fail "Version: $(dpkg-deb -f "$deb" Version), ambkit --version: $version"
[ "$(basename "$deb")" = "ambkit_${version}-1_$(dpkg --print-architecture).deb" ] && ok ||
  fail "file name $(basename "$deb")"
depends=$(dpkg-deb -f "$deb" Depends)
# what the binary and its modules link (CMakeLists.txt): each library's package with a version from shlibs
for lib in libc6 libfftw3-double3 libjansson4 libfyaml0 libmatio libopencv-core libopencv-imgproc \
           libpng16-16 libumfpack libcholmod libarpack2 liblapacke; do
  case ", $depends" in *", $lib"*" (>= "*) ok ;; *) fail "Depends has no versioned $lib: $depends" ;; esac
done
case "$depends" in *-dev*) fail "Depends names a -dev package: $depends" ;; *) ok ;; esac
# and each is a package this machine has (the one the binary was linked against)
for p in $(echo "$depends" | tr ',' '\n' | sed 's/(.*//; s/|.*//'); do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && ok ||
    fail "Depends: $p is not an installed package"
done
expect_grep '^ Recommends: fonts-dejavu-core' info.txt
expect_grep '^ Maintainer: .+<.+>' info.txt

# the files, extracted, and the binary run from them
R="$TMP/root"
dpkg-deb -x "$deb" "$R" || fail "dpkg-deb -x"
for f in usr/bin/ambkit usr/share/ambkit/samples/bath-rig.yaml usr/share/ambkit/samples/runup-kp15900.amb \
         usr/share/doc/ambkit/README.md usr/share/doc/ambkit/rig.md usr/share/man/man1/ambkit.1.gz \
         usr/share/man/man1/ambkit-plot.1.gz usr/share/bash-completion/completions/ambkit \
         usr/lib/ambkit/ambkit-canvas.so usr/lib/ambkit/ambkit-mat.so usr/lib/ambkit/ambkit-num.so; do
  [ -f "$R/$f" ] && ok || fail "$f not in the package"
done
A="$R/usr/bin/ambkit"
expect_status 0 "$A" --version
[ "$("$A" --version)" = "ambkit $version" ] && ok || fail "extracted --version: $("$A" --version)"
expect_status 0 "$A" help identify
expect_grep '^usage: ambkit identify' "$TMP/out"
expect_status 0 "$A" rig "$R/usr/share/ambkit/samples/bath-rig.yaml" --json
if jq -e '.nodes | length > 0' "$TMP/out" >/dev/null; then ok; else fail "rig --json of the packaged rig"; fi
expect_status 0 "$A" sync "$R/usr/share/ambkit/samples/bath-rig.yaml" \
  "$R/usr/share/ambkit/samples/balance-ref-2400rpm.amb" --revs 10
# the modules, found in ../lib/ambkit from the binary: the numerics (help identify and
# sync above), a picture and a .mat file
expect_status 0 "$A" plot modes "$R/usr/share/ambkit/samples/bath-rig.yaml" -o "$TMP/deb-modes.png"
expect_status 0 "$A" convert "$R/usr/share/ambkit/samples/balance-ref-2400rpm.amb" -o "$TMP/deb.mat"
# stripped (CPACK_STRIP_FILES): no debugging sections in the packaged binary
if readelf -S "$A" | grep -q '\.debug_info'; then fail "packaged binary not stripped"; else ok; fi
# the packaged pages name /usr, where dpkg puts the files
MANWIDTH=80 man -l "$R/usr/share/man/man1/ambkit.1.gz" > man.txt 2>/dev/null
expect_grep '^ +/usr/share/ambkit/samples$' man.txt
finish
