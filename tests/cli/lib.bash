# Shared helpers for the CLI tests: sourced, not run. Prints "N passed, N failed".
: "${AMBKIT:?AMBKIT must name the binary}"
_pass=0; _fail=0
TMP=$(mktemp -d); trap 'rm -rf "$TMP"' EXIT
fail() { echo "FAIL: $*" >&2; _fail=$((_fail + 1)); }
ok() { _pass=$((_pass + 1)); }
# expect_status CODE CMD...: run CMD, check its exit status.
expect_status() {
  local want=$1; shift
  "$@" >"$TMP/out" 2>"$TMP/err"; local got=$?
  if [ "$got" -eq "$want" ]; then ok; else
    fail "$* exited $got, expected $want"; sed 's/^/  stderr: /' "$TMP/err" | head -5 >&2; fi
}
# expect_grep PATTERN FILE: FILE contains PATTERN (extended regex).
expect_grep() { if grep -Eq -- "$1" "$2"; then ok; else fail "'$1' not in $2"; head -20 "$2" | sed 's/^/  /' >&2; fi; }
finish() { echo "$_pass passed, $_fail failed"; [ "$_fail" -eq 0 ]; }
# skip_under_asan WHY: under the AddressSanitizer build, say what is left out and why, and end.
skip_under_asan() {
  if ldd "$AMBKIT" 2>/dev/null | grep -q libasan; then
    echo "AddressSanitizer build: left out ($1)"; finish; exit
  fi
}
# balance_logs PREFIX "RPM ..." "PLANE=TRIAL ...": a reference log and one trial log per
# plane at each speed, made by the caller's `sim OUT RPM MORE...` (references first, in
# that order, so its seeds follow), named PREFIX-ref-RPM.amb and PREFIX-PLANE-RPM.amb;
# sets the caller's `refs` (comma list) and `args` (the --trial options for balance).
balance_logs() {
  local pre=$1 speeds=$2 trials=$3 rpm t p m l
  refs=""; args=()
  for rpm in $speeds; do sim "$pre-ref-$rpm.amb" "$rpm"; refs="$refs${refs:+,}$pre-ref-$rpm.amb"; done
  for t in $trials; do
    p=${t%%=*}; m=${t#*=}; l=""
    for rpm in $speeds; do
      sim "$pre-$p-$rpm.amb" "$rpm" --unbalance "$p:$m"
      l="$l${l:+,}$pre-$p-$rpm.amb"
    done
    args+=(--trial "$p=$m:$l")
  done
}
