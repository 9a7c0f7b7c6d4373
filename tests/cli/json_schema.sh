#!/usr/bin/env bash
# Every command's --json output on the shipped samples against its JSON Schema,
# docs/json/<command>.schema.json (docs/conventions.md, section JSON):
#   1. every command `ambkit help` lists whose help offers --json has a schema, and every
#      schema a command and at least one run below;
#   2. the schemas are strict: each object with properties names its required keys and
#      says whether others may appear (additionalProperties);
#   3. each run's document validates (python3-jsonschema, draft 2020-12);
#   4. the check can fail: each document with one key renamed, and with one required key
#      removed, is rejected.
# A new command with --json: add docs/json/<command>.schema.json and a `run` line below
# (JSON_SCHEMA_KEEP=DIR keeps the documents in DIR, to look at them).
source "$(dirname "$0")/lib.bash"
: "${AMBKIT_SRC:?AMBKIT_SRC must name the source tree}"
S=$AMBKIT_SAMPLES
R=$S/bath-rig.yaml
SCH=$AMBKIT_SRC/docs/json
J=$TMP/json
mkdir -p "$J"
python3 -c 'import jsonschema' 2>/dev/null ||
  { fail "python3-jsonschema is not installed (scripts/setup.sh installs it)"; finish; exit; }

# run COMMAND ARGS...: `ambkit COMMAND ARGS... --json` into $J/COMMAND.N.json
declare -A nrun
run() {
  local c=$1; local n=$((${nrun[$c]:-0} + 1)); nrun[$c]=$n
  if "$AMBKIT" "$@" --json >"$J/$c.$n.json" 2>"$TMP/err"; then ok; else
    fail "ambkit $* --json exited $?"; sed 's/^/  stderr: /' "$TMP/err" | head -5 >&2
    rm -f "$J/$c.$n.json"; fi
}

# --- the runs (the samples; small sizes: the test takes seconds) -------------------------
run rig "$R"
run rig "$S/overhung-rig.yaml"
run info "$R" "$S/runup-kp15900.amb"
run info "$S/excerpt-balance-ref-2400rpm.csv"
run convert "$S/excerpt-balance-ref-2400rpm.csv" -o "$TMP/ex.amb"
run balance --problem "$AMBKIT_TESTDATA/balance-thesis-e26.yaml" --masses 0.5g,1g,2g
run balance "$R" --ref "$S/balance-ref-2000rpm.amb" \
  --trial "disk1=7g@0:$S/balance-trial1-2000rpm.amb" --speeds 2000rpm --revs 10
run sync "$R" "$S/excerpt-balance-ref-2400rpm.csv" --orders 1,2 --revs 2
run sync "$R" "$S/runup-kp15900.amb" --slow-roll 250 --revs 20
# glitch: a log with A/D glitches, so that sync's glitches list has items
"$AMBKIT" simulate "$R" --speed 2400rpm --duration 2 --noise-um 1 --glitch-um 500 \
  --glitch-rate 2 -o "$TMP/glitch.amb" >/dev/null 2>&1 || fail "simulate glitch.amb"
run sync "$R" "$TMP/glitch.amb"
run sync "$R" "$TMP/glitch.amb" --despike off
run info "$R" "$TMP/glitch.amb"
run critical "$R" "$S/runup-kp15900.amb" --operating 450:600
run spectrum "$R" "$S/excerpt-balance-ref-2400rpm.csv" --channel xA --nfft 256
run spectrum "$R" "$S/excerpt-balance-ref-2400rpm.csv" --full A --nfft 256 --pad 2
run identify --pairs 18400:9.19e5,15900:7.2e5 --axis r
run identify "$R" "$S/runup-kp12400.amb" "$S/runup-kp15900.amb" "$S/runup-kp18400.amb"
run modes "$R" --count 3 --shapes
run modes "$R" --speed 500 --count 3
run modes "$R" --stiffness 1e6 --undamped --count 2
run campbell "$R" --speeds 0:1000:50 --count 2
run critical-map "$R" --stiffness 1e5:1e7 --points 3
run simulate "$R" --speed 2400rpm --duration 0.2 -o "$TMP/sim.amb"
run simulate "$S/heavy-rig.yaml" --speed 100 --duration 0.2 --gravity -90deg \
  --offset-um 20,-35,10,15 --glitch-um 50 --glitch-rate 1 -o "$TMP/sim2.amb"
run plot orbit "$R" "$S/runup-kp15900.amb" --speed 400 -o "$TMP/orbit.png"
run plot waterfall "$R" "$S/excerpt-balance-ref-2400rpm.csv" --channel xA -o "$TMP/wf.png"
run plot fullspectrum "$R" "$S/runup-kp15900.amb" --channels A --speed 400 -o "$TMP/fs.png" --size 400x300
run plot fullspectrum "$R" "$S/excerpt-balance-ref-2400rpm.csv" --channels A --cascade -o "$TMP/fsc.png" --size 400x300
run plot bode "$R" "$S/runup-kp15900.amb" -o "$TMP/bode.png" --size 400x300
run plot polar "$R" "$S/runup-kp15900.amb" -o "$TMP/polar.png" --size 400x300
run plot campbell "$R" --speeds 0:1000:50 --count 2 -o "$TMP/campbell.png" --size 400x300
run plot modes "$R" --count 2 -o "$TMP/modes.png" --size 400x300
run stability "$R"
run stability "$S/overhung-rig.yaml" --speed 3000rpm --fmax 500
run stability "$R" --log "$S/runup-kp15900.amb" --kp-r 14000
run response "$R" --unbalance disk1:7g@0 --speeds 500rpm:4000rpm:500rpm --nodes 3
run response "$S/heavy-rig.yaml" --unbalance disk1:20g@90 --speeds 300rpm,600rpm --stiffness 2e6
run balance "$R" --model --ref "$S/balance-ref-2000rpm.amb","$S/balance-ref-2400rpm.amb" \
  --speeds 2000rpm,2400rpm --revs 10 --grade G2.5 --service-speed 3000rpm
[ -s "$J/balance.1.json" ] &&
  run plot balance "$J/balance.1.json" -o "$TMP/balance.png" --size 400x300
# a balance document saved before the keys were renamed (docs/conventions.md, JSON) still
# draws the same picture with the same table: plot balance reads the old names as well
if [ -s "$J/balance.1.json" ]; then
  jq '(.residual[] |= (.speed_rad_s = .speed_rad_per_s | del(.speed_rad_per_s)))
      | (.planes[].correction |= (.deg = .angle_deg | del(.angle_deg)))' "$J/balance.1.json" \
    > "$TMP/old-balance.json"
  "$AMBKIT" plot balance "$J/balance.1.json" -o "$TMP/b1.png" --size 400x300 >"$TMP/new.txt" 2>&1
  "$AMBKIT" plot balance "$TMP/old-balance.json" -o "$TMP/b2.png" --size 400x300 >"$TMP/old.txt" 2>&1
  if grep -q 'correction [0-9]' "$TMP/new.txt" && diff -q <(grep '^plane' "$TMP/new.txt") \
       <(grep '^plane' "$TMP/old.txt") >/dev/null; then ok; else
    fail "plot balance: old key names (speed_rad_s, correction.deg) not read as before"
    diff "$TMP/new.txt" "$TMP/old.txt" | head -10 >&2; fi
fi
# the live path: serve a log over TCP, record it (port chosen by the system)
"$AMBKIT" serve "$S/excerpt-balance-ref-2400rpm.csv" --listen tcp://127.0.0.1:0 --rate 20 \
  --wait 20 --json >"$J/serve.1.json" 2>"$TMP/serve.err" &
spid=$!; port=""
for _ in $(seq 200); do
  port=$(sed -n 's/.*listening on tcp:\/\/127\.0\.0\.1:\([0-9]*\).*/\1/p' "$TMP/serve.err")
  [ -n "$port" ] && break; kill -0 $spid 2>/dev/null || break; sleep 0.05
done
if [ -n "$port" ]; then
  run acquire "$R" --source "tcp://127.0.0.1:$port" -o "$TMP/acq.amb" --quiet
  wait $spid && ok || fail "serve exited $?"
else
  fail "serve did not start"; cat "$TMP/serve.err" >&2; kill $spid 2>/dev/null; wait $spid
fi
nrun[serve]=1

# --- 1. commands with --json <-> schemas <-> runs ----------------------------------------
cmds=$("$AMBKIT" help | awk '/^commands:/ {on = 1; next} on && /^  [a-z]/ {print $1}')
[ -n "$cmds" ] && ok || fail "no commands in 'ambkit help'"
for c in $cmds; do
  "$AMBKIT" help "$c" 2>/dev/null | grep -q -- '--json' || continue
  if [ -f "$SCH/$c.schema.json" ]; then ok; else
    fail "'ambkit $c' offers --json but has no schema: add docs/json/$c.schema.json"; fi
  if [ "${nrun[$c]:-0}" -gt 0 ]; then ok; else
    fail "'ambkit $c' offers --json but tests/cli/json_schema.sh does not run it"; fi
done
shopt -s nullglob
for f in "$SCH"/*.schema.json; do
  c=$(basename "$f" .schema.json)
  if grep -qx -- "$c" <<<"$cmds"; then ok; else
    fail "docs/json/$c.schema.json: no command '$c' in 'ambkit help'"; fi
done

# --- 2.-4. strict schemas, valid documents, and a check that can fail --------------------
python3 - "$SCH" "$J" >"$TMP/py.out" 2>&1 <<'EOF'
import copy, glob, json, os, sys
import jsonschema
sch_dir, doc_dir = sys.argv[1], sys.argv[2]
bad = 0
def say(msg):
    global bad
    bad += 1
    print("FAIL:", msg)

def loose(node, where, out):
    """Objects with properties that do not say required / additionalProperties."""
    if isinstance(node, dict):
        if "properties" in node:
            for k in ("required", "additionalProperties"):
                if k not in node:
                    out.append("%s has properties but no '%s'" % (where or "/", k))
            for k, v in node["properties"].items():
                if "description" not in v and "$ref" not in v:
                    out.append("%s/%s has no description" % (where, k))
        for k, v in node.items():
            if k not in ("if", "not"):    # conditions, not structures
                loose(v, where + "/" + str(k), out)
    elif isinstance(node, list):
        for i, v in enumerate(node):
            loose(v, "%s[%d]" % (where, i), out)

validators = {}
for f in sorted(glob.glob(os.path.join(sch_dir, "*.schema.json"))):
    name = os.path.basename(f)[:-len(".schema.json")]
    try:
        s = json.load(open(f))
        jsonschema.Draft202012Validator.check_schema(s)
    except Exception as e:
        say("docs/json/%s.schema.json is not a valid draft 2020-12 schema: %s" % (name, e))
        continue
    out = []
    loose(s, "", out)
    for m in out:
        say("docs/json/%s.schema.json: %s" % (name, m))
    validators[name] = jsonschema.Draft202012Validator(s)

def first_required(v, doc):
    """A key the schema requires at the top of doc (for plot: the branch of its kind)."""
    s = v.schema
    for br in s.get("oneOf", []) + [s]:
        if br is not s and br.get("properties", {}).get("kind", {}).get("const") != doc.get("kind"):
            continue
        for k in br.get("required", []):
            if k in doc:
                return k
    return None

ndoc = 0
for f in sorted(glob.glob(os.path.join(doc_dir, "*.json"))):
    name = os.path.basename(f).rsplit(".", 2)[0]
    try:
        doc = json.load(open(f))
    except Exception as e:
        say("%s: not JSON: %s" % (os.path.basename(f), e))
        continue
    v = validators.get(name)
    if v is None:
        continue                      # reported by the shell part
    ndoc += 1
    errs = sorted(v.iter_errors(doc), key=lambda e: list(e.absolute_path))
    for e in errs[:5]:
        say("%s against docs/json/%s.schema.json at /%s: %s" % (
            os.path.basename(f), name, "/".join(map(str, e.absolute_path)), e.message[:300]))
    k = first_required(v, doc)
    if not isinstance(doc, dict) or k is None:
        say("%s: no required top-level key to test the schema with" % os.path.basename(f))
        continue
    ren = {(kk + "_renamed" if kk == k else kk): vv for kk, vv in doc.items()}
    if v.is_valid(ren):
        say("%s: renaming key '%s' still validates: the schema is not strict" % (
            os.path.basename(f), k))
    gone = copy.deepcopy(doc)
    del gone[k]
    if v.is_valid(gone):
        say("%s: without key '%s' it still validates" % (os.path.basename(f), k))
print("%d documents checked against %d schemas" % (ndoc, len(validators)))
sys.exit(1 if bad else 0)
EOF
if [ $? -eq 0 ]; then ok; cat "$TMP/py.out"; else fail "schema checks:"; cat "$TMP/py.out" >&2; fi
[ -n "${JSON_SCHEMA_KEEP:-}" ] && mkdir -p "$JSON_SCHEMA_KEEP" && cp "$J"/*.json "$JSON_SCHEMA_KEEP"/
finish
