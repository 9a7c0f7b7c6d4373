#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then the installed ambkit used as a lab would,
# from another working directory: help and --version (the project's version), man on the
# installed pages (by file and by name through the prefix's man folder), identify on the
# installed samples (the same files as samples/), a plot that finds its font, and the
# bash completion found where bash-completion looks for it.
set -u
. "$(dirname "$0")/lib.bash"
: "${AMBKIT_BUILD:?the build tree}" "${AMBKIT_SRC:?the source tree}"
CMAKE=${AMBKIT_CMAKE:-cmake}
P="$TMP/prefix"
expect_status 0 "$CMAKE" --install "$AMBKIT_BUILD" --prefix "$P"
A="$P/bin/ambkit"
S="$P/share/ambkit/samples"
[ -x "$A" ] || { fail "no $A after cmake --install"; finish; exit; }
mkdir -p "$TMP/elsewhere"
cd "$TMP/elsewhere" || exit 1

# help and version: the installed binary is the built one, its version the project's
expect_status 0 "$A" help
"$A" help > installed-help.txt; "$AMBKIT" help > built-help.txt
if cmp -s installed-help.txt built-help.txt; then ok; else fail "installed 'ambkit help' differs from the build's"; fi
want=$(sed -n 's/^project(ambkit VERSION \([0-9.]*\).*/\1/p' "$AMBKIT_SRC/CMakeLists.txt")
got=$("$A" --version)
[ -n "$want" ] && [ "$got" = "ambkit $want" ] && ok || fail "--version '$got', project(VERSION) '$want'"

# man: an installed page by file, and every page by name with the prefix's man folder
page="$P/share/man/man1/ambkit-identify.1.gz"
MANWIDTH=80 man -l "$page" > man-identify.txt 2> man-err.txt
[ $? -eq 0 ] && [ ! -s man-err.txt ] && ok || { fail "man -l $page"; head -5 man-err.txt >&2; }
expect_grep '^NAME' man-identify.txt
expect_grep 'ambkit-identify - AMB current gain ki' man-identify.txt
expect_grep '^ +--update-rig OUT' man-identify.txt
MANWIDTH=80 man -l "$P/share/man/man1/ambkit.1.gz" > man-ambkit.txt
# the pages name the folders of this prefix, not the build's
expect_grep "^ +$P/share/ambkit/samples\$" man-ambkit.txt
expect_grep "^ +$P/share/doc/ambkit\$" man-ambkit.txt
for c in $("$A" help | awk '/^commands:/ { on = 1; next } on && NF { print $1 }'); do
  if MANPATH="$P/share/man" man -w "ambkit-$c" 2>/dev/null | grep -qx "$P/share/man/man1/ambkit-$c.1.gz"
  then ok; else fail "man does not find ambkit-$c in $P/share/man"; fi
done

# the installed samples are the repository's, and identify runs on them from here
for f in "$AMBKIT_SRC"/samples/*.yaml "$AMBKIT_SRC"/samples/*.amb "$AMBKIT_SRC"/samples/*.csv; do
  cmp -s "$f" "$S/$(basename "$f")" && ok || fail "$S/$(basename "$f") is not samples/$(basename "$f")"
done
[ -f "$P/share/doc/ambkit/rig.md" ] && [ -f "$P/share/doc/ambkit/README.md" ] && ok ||
  fail "docs not in $P/share/doc/ambkit"
expect_status 0 "$A" identify "$S/bath-rig.yaml" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" \
  "$S/runup-kp18400.amb" --method match --json
# ki within 2% of the samples' truth (samples/README.md: 92 / 101 N/A on r / s); the
# accuracy itself is tests/cli/identify_samples.sh's
if jq -e '(.match.r.ki_N_per_A / 92 - 1 | fabs) < 0.02 and (.match.s.ki_N_per_A / 101 - 1 | fabs) < 0.02' \
     "$TMP/out" >/dev/null; then ok; else fail "identify on installed samples"; head -c 400 "$TMP/out" >&2; fi
# plots find the system's font by its system path, not by one relative to the binary
expect_status 0 "$A" plot modes "$S/bath-rig.yaml" -o modes.png
expect_grep 'font DejaVu Sans' "$TMP/out"

# bash completion: bash-completion finds it for this prefix (XDG_DATA_DIRS), and it
# completes a command and an option of the installed binary
bc=/usr/share/bash-completion/bash_completion
if [ -f "$bc" ]; then
  got=$(XDG_DATA_DIRS="$P/share" bash -c '. "$1" >/dev/null 2>&1; __load_completion ambkit &&
    complete -p ambkit && COMP_WORDS=(ambkit ide) COMP_CWORD=1 && _ambkit && echo "${COMPREPLY[*]}" &&
    COMP_WORDS=(ambkit identify --upd) COMP_CWORD=2 && _ambkit && echo "${COMPREPLY[*]}"' _ "$bc")
  [ "$got" = "complete -o default -F _ambkit ambkit
identify
--update-rig" ] && ok || fail "bash completion from $P: '$got'"
else
  fail "bash-completion is not installed (scripts/setup.sh installs it)"
fi
finish
