#!/usr/bin/env bash
# Every command in the table (`ambkit help`) has a man page and a bash-completion entry,
# made at build time from its help text (scripts/docgen): the page renders without a
# groff warning, carries the table's summary and every option the help text lists; the
# completion offers every command, each command's options (each one the command's
# parser accepts), the values of options such as --method, and plot's kinds. A new
# command or option without them fails here.
set -u
. "$(dirname "$0")/lib.bash"
: "${AMBKIT_BUILD:?the build tree}"
M="$AMBKIT_BUILD/docgen/man"
C="$AMBKIT_BUILD/docgen/completion/ambkit"
[ -f "$C" ] || { fail "no completion $C (built by the ambkit_docs target)"; finish; exit; }
cd "$TMP" || exit 1
"$AMBKIT" help | awk '/^commands:/ { on = 1; next } on && NF { n = $1; sub(/^ +[^ ]+ +/, ""); print n "\t" $0 }' > table
[ -s table ] && ok || fail "no commands in 'ambkit help'"
cmds=$(cut -f1 table)

# complete WORD...: what the completion offers for the last word, as bash asks it
. "$C"
complete_words() {
  COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMPREPLY=()
  _ambkit
  printf '%s\n' "${COMPREPLY[@]}"
}
# known CMD [KIND] -- OPTION...: prints the options CMD's parser does not know. getopt
# reads argv in order, so one run with every option (each given an argument, in case it
# takes one) knows all before the one its error names: unknown, or a bad value (known),
# or none named (all parsed); the rest is asked again.
unknown_opts() {
  local pre=() rest i o name
  while [ "$1" != -- ]; do pre+=("$1"); shift; done; shift
  rest=("$@")
  while [ ${#rest[@]} -gt 0 ]; do
    argv=()
    for o in "${rest[@]}"; do argv+=("$o" 1); done
    "$AMBKIT" "${pre[@]}" "${argv[@]}" < /dev/null > /dev/null 2> err.txt
    err=$(< err.txt) name=""
    for i in "${!rest[@]}"; do
      o=${rest[$i]}
      if [[ $err == *"'$o'"* || $err =~ (^|[^-a-z])$o([^-a-z]|$) ]]; then name=$i; break; fi
    done
    [ -z "$name" ] && return 0
    [[ $err == *"unknown option '${rest[$name]}'"* ]] && echo "${rest[$name]}"
    rest=("${rest[@]:$((name + 1))}")
  done
}

# page_ok PAGE: groff (all warnings on) has nothing to say; the text as page.txt (man -l
# on the installed pages: tests/cli/install.sh)
page_ok() {
  groff -man -Tutf8 -ww -P-cbou -rLL=80n "$1" > page.txt 2> warn.txt
  [ $? -eq 0 ] && [ ! -s warn.txt ] && ok || { fail "groff warns on $1"; head -5 warn.txt >&2; }
}

# ambkit(1): every command, in COMMANDS and in SEE ALSO
page_ok "$M/ambkit.1"
MANWIDTH=80 man -l "$M/ambkit.1" > man.txt 2> man-err.txt && [ ! -s man-err.txt ] && ok || fail "man -l ambkit.1"
for c in $cmds; do
  expect_grep "^       $c( |\$)" page.txt
  expect_grep "ambkit-$c\(1\)" page.txt
done
[ "$(ls "$M" | wc -l)" -eq $(($(echo "$cmds" | wc -w) + 1)) ] && ok ||
  fail "$(ls "$M" | wc -l) pages for $(echo "$cmds" | wc -w) commands + ambkit.1: $(ls "$M" | tr '\n' ' ')"

top=$(complete_words ambkit "")
sub=$(complete_words ambkit help "")
while IFS=$'\t' read -r c summary; do
  page="$M/ambkit-$c.1"
  [ -f "$page" ] || { fail "no man page for '$c' ($page)"; continue; }
  page_ok "$page"
  # NAME is the table's summary (man joins the line as it fills it)
  name=$(sed -n '/^NAME/,/^[A-Z]/p' page.txt | sed '1d;$d' | tr -s ' \n' '  ' | sed 's/^ //; s/ $//')
  [ "$name" = "ambkit-$c - $summary" ] && ok || fail "ambkit-$c(1) NAME '$name', table '$summary'"
  [[ $'\n'$top$'\n' == *$'\n'"$c"$'\n'* ]] && ok || fail "'ambkit <TAB>' does not offer $c"
  [[ $'\n'$sub$'\n' == *$'\n'"$c"$'\n'* ]] && ok || fail "'ambkit help <TAB>' does not offer $c"
  # the options the help text lists (an indented line starting with one), found here
  # independently of the generator
  "$AMBKIT" help "$c" > help.txt
  listed=$(grep -oE '^ +(-[A-Za-z0-9], )?--?[A-Za-z0-9][-A-Za-z0-9]*' help.txt | awk '{ print $NF }' | sort -u)
  offered=$(complete_words ambkit "$c" -)
  text=$(< page.txt)
  for o in $listed; do
    [[ $text == *"$o"* ]] && ok || fail "ambkit-$c(1) lacks $o"
    [[ $'\n'$offered$'\n' == *$'\n'"$o"$'\n'* ]] && ok || fail "'ambkit $c -<TAB>' does not offer $o"
  done
  # every option offered is one the parser knows; a command with kinds (plot) is asked
  # kind by kind with the options no kind before knew
  left=$(unknown_opts "$c" -- $offered)
  for k in $(complete_words ambkit "$c" ""); do
    [ -n "$left" ] && left=$(unknown_opts "$c" "$k" -- $left)
  done
  for o in $left; do fail "'ambkit $c -<TAB>' offers $o, which $c does not know"; done
  [ -z "$left" ] && ok
  [ -n "$offered" ] && ok || fail "no options offered for $c"
done < table

# option values and first arguments, each one the command takes
for v in $(complete_words ambkit identify --method ""); do
  "$AMBKIT" identify --method "$v" 2> err.txt; grep -q "'$v'" err.txt && fail "--method $v refused" || ok
done
[ "$(complete_words ambkit identify --method "" | tr '\n' ' ')" = "match fit both " ] && ok ||
  fail "identify --method <TAB>: $(complete_words ambkit identify --method "" | tr '\n' ' ')"
kinds=$(complete_words ambkit plot "")
for k in $("$AMBKIT" help plot | grep -oE 'ambkit plot [a-z]+' | awk '{ print $3 }' | sort -u); do
  grep -qx "$k" <<< "$kinds" && ok || fail "'ambkit plot <TAB>' does not offer $k (an example uses it)"
done
for k in $kinds; do
  "$AMBKIT" plot "$k" 2> err.txt; grep -q "is not a KIND" err.txt && fail "plot kind $k refused" || ok
done
# a file argument falls back to file names (complete -o default)
grep -qx 'complete -o default -F _ambkit ambkit' "$C" && ok || fail "completion not registered for ambkit"
finish
