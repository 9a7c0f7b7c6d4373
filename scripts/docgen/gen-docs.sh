#!/usr/bin/env bash
# gen-docs.sh AMBKIT OUTDIR SUMMARY DOCDIR SAMPLEDIR
# Writes the man pages OUTDIR/man/ambkit.1 and OUTDIR/man/ambkit-<command>.1 and the bash
# completion OUTDIR/completion/ambkit from what the built binary AMBKIT prints: the
# command table of `ambkit help` and each `ambkit help <command>` (helptext.awk turns a
# help text into roff or completion words). Nothing is copied by hand, so a new command
# or option is in the pages and the completion at the next build. SUMMARY is the
# one-line description of ambkit(1); DOCDIR and SAMPLEDIR are where the documentation
# and the samples are installed (named in the pages). Run by CMake at build time
# (scripts/cmake/install.cmake).
set -euo pipefail
[ $# -eq 5 ] || { echo "usage: $0 AMBKIT OUTDIR SUMMARY DOCDIR SAMPLEDIR" >&2; exit 1; }
A=$1 OUT=$2 SUMMARY=$3 DOCDIR=$4 SAMPLEDIR=$5
HERE=$(cd "$(dirname "$0")" && pwd)
AWK=${AWK:-awk}
export LC_ALL=C  # helptext.awk reads bytes (UTF-8 decoded by hand)
helptext() { "$AWK" -f "$HERE/helptext.awk" "$@"; }

overview=$("$A" help)
version=$("$A" --version)
version=${version#ambkit }
# the command table: "  name   summary" lines after "commands:"
table=$(printf '%s\n' "$overview" | "$AWK" '/^commands:/ { on = 1; next }
  on && /^  [a-z]/ { name = $1; sub(/^ +[^ ]+ +/, ""); print name "\t" $0 }')
[ -n "$table" ] || { echo "$0: no commands in '$A help'" >&2; exit 1; }
cmds=$(printf '%s\n' "$table" | cut -f1)
exit_status=$(printf '%s\n' "$overview" | sed -n 's/^Exit status: //p')

mkdir -p "$OUT/man" "$OUT/completion"
rm -f "$OUT"/man/*.1

# header PAGE: .TH and the settings every page shares (no hyphenation, ragged right)
header() {
  local title
  title=$(printf '%s' "$1" | tr '[:lower:]' '[:upper:]')
  printf '.\\" %s(1): generated from `ambkit help` by scripts/docgen/gen-docs.sh; do not edit.\n' "$1"
  printf '.TH %s 1 "" "ambkit %s" "ambkit manual"\n.nh\n.ad l\n' "$title" "$version"
}
# see_also TEXT SELF: ambkit(1), the pages of the commands TEXT names, the docs it cites
see_also() {
  local refs="" c first=1 docs named
  [ "$2" = ambkit ] || refs="ambkit"
  named=" $(printf '%s\n' "$1" | grep -Eo 'ambkit (help )?[a-z][a-z-]*' | sed 's/^ambkit //; s/^help //' |
           tr '\n' ' ') "
  for c in $cmds; do
    [ "$c" != "$2" ] && [[ $named == *" $c "* ]] && refs="$refs ambkit-$c"
  done
  printf '.SH "SEE ALSO"\n'
  for c in $refs; do
    [ $first -eq 1 ] || printf ',\n'
    printf '.BR %s (1)' "${c//-/\\-}"; first=0
  done
  printf '\n'
  docs=$(printf '%s\n' "$1" | grep -Eo 'docs/[a-z0-9_-]+\.md' | sort -u | sed 's|^docs/||' || true)
  if [ -n "$docs" ]; then
    printf '.PP\nThe documentation:\n'
    printf "$DOCDIR/%s\n" $docs | sed 's/-/\\-/g; $!s/^\(.*\)$/.IR \1 ,/; $s/^/.I /'
  fi
}

# ambkit(1): the overview, the files, every command's page
{
  header ambkit
  printf '%s\n' "$overview" | helptext -v mode=man -v page=ambkit -v summary="$SUMMARY"
  printf '.SH FILES\n.TP\n.I %s\n' "$(printf '%s' "$SAMPLEDIR" | sed 's/-/\\-/g')"
  printf 'the sample rig (bath\\-rig.yaml) and simulated rig logs that the examples in these\n'
  printf 'pages name as samples/...; README.md there says what each holds.\n'
  printf '.TP\n.I %s\n' "$(printf '%s' "$DOCDIR" | sed 's/-/\\-/g')"
  printf 'the documentation that the help texts name as docs/...\n'
  see_also "$(printf '%s\n' "$cmds" | sed 's/^/ambkit help /')" ambkit
} > "$OUT/man/ambkit.1"

# one page per command, and the completion words of each
comp="$OUT/completion/words"
: > "$comp"
while IFS=$'\t' read -r c summary; do
  text=$("$A" help "$c")
  {
    header "ambkit-$c"
    printf '%s\n' "$text" | helptext -v mode=man -v page="ambkit-$c" -v summary="$summary" \
      -v exit_status="$exit_status"
    see_also "$text" "$c"
  } > "$OUT/man/ambkit-$c.1"
  printf '%s\n' "$text" | helptext -v mode=comp | sed "s/^/$c /" >> "$comp"
done <<< "$table"

# the bash completion: commands, each command's options, option values, first arguments
{
  cat <<'EOF'
# bash completion for ambkit                                    -*- shell-script -*-
# Generated from `ambkit help` and every `ambkit help <command>` by
# scripts/docgen/gen-docs.sh at build time; do not edit.
_ambkit()
{
    local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]}
    local cmd=${COMP_WORDS[1]} words=
    COMPREPLY=()
EOF
  printf '    local cmds="%s"\n' "$(printf '%s\n' "$cmds" | tr '\n' ' ' | sed 's/ $//')"
  cat <<'EOF'
    if [ "$COMP_CWORD" -eq 1 ]; then
        words="help --help --version $cmds"
    elif [ "$cmd" = help ]; then
        [ "$COMP_CWORD" -eq 2 ] && words=$cmds
    else
        case "$cmd $prev" in
EOF
  "$AWK" '$2 == "vals" { v = $4; for (i = 5; i <= NF; i++) v = v " " $i
    printf "        \"%s %s\") words=\"%s\" ;;\n", $1, $3, v }' "$comp"
  cat <<'EOF'
        esac
        if [ -z "$words" ]; then
            case "$cur" in
            -*)
                case "$cmd" in
EOF
  # every command takes -h and --help (main.c), whether its text lists them or not
  "$AWK" '$2 == "opts" { v = ""; for (i = 3; i <= NF; i++) v = v " " $i
    if (index(v " ", " -h ") == 0) v = v " -h"
    if (index(v " ", " --help ") == 0) v = v " --help"
    printf "                %s) words=\"%s\" ;;\n", $1, substr(v, 2) }' "$comp"
  cat <<'EOF'
                esac ;;
            *)
                if [ "$COMP_CWORD" -eq 2 ]; then
                    case "$cmd" in
EOF
  "$AWK" '$2 == "args" { v = $3; for (i = 4; i <= NF; i++) v = v " " $i
    printf "                    %s) words=\"%s\" ;;\n", $1, v }' "$comp"
  cat <<'EOF'
                    esac
                fi ;;
            esac
        fi
    fi
    # nothing to offer: file names (complete -o default)
    [ -n "$words" ] && COMPREPLY=($(compgen -W "$words" -- "$cur"))
    return 0
}
complete -o default -F _ambkit ambkit
EOF
} > "$OUT/completion/ambkit.tmp"
mv "$OUT/completion/ambkit.tmp" "$OUT/completion/ambkit"
rm -f "$comp"
