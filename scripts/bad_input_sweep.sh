#!/bin/bash
# Bad files through the command line (issue 11.4 / 11.7; not a CTest): each must give exit 1 and
# a one-line error naming the file; a crash (a signal, exit >= 128) or exit 0 is a failure.
# usage: scripts/bad_input_sweep.sh build/ahqp [WORK]
set -u
AHQP=$(readlink -f "$1")
WORK=${2:-/tmp/ahqp_bad_inputs}
SRC=$(cd "$(dirname "$0")/.." && pwd)
rm -rf "$WORK" && mkdir -p "$WORK/scenarios" && ln -s "$SRC/models" "$WORK/models"
fails=0
expect_error() {  # LABEL WANT(regex in stderr) CMD...
  local label=$1 want=$2
  shift 2
  local err rc
  err=$(timeout 120 "$@" 2>&1 >/dev/null)
  rc=$?
  local verdict=ok
  if [ $rc -eq 0 ] || [ $rc -ge 124 ]; then verdict="FAIL (exit $rc)"; fails=$((fails + 1));
  elif ! grep -qE -- "$want" <<<"$err"; then verdict="FAIL (message)"; fails=$((fails + 1)); fi
  printf '| %s | %d | %s | %s |\n' "$label" "$rc" "$verdict" "$(head -c 200 <<<"$err" | tr '\n' ' ')"
}
scenario() {  # NAME TEXT: a scenario file beside models/
  printf '%s' "$2" >"$WORK/scenarios/$1.yaml"
  echo "$WORK/scenarios/$1.yaml"
}
HEAD='name: t
duration: 1.0
robot:
  model: ../models/panda/panda.xml
plant:
  scene: ../models/scenes/panda_table.xml
'
echo "| input | exit | verdict | stderr |"
echo "|---|---|---|---|"
expect_error "scenario: empty file" "t0.yaml" "$AHQP" run "$(scenario t0 '')" --out "$WORK/o0"
expect_error "scenario: tab indentation" "t1.yaml:[0-9]+" "$AHQP" run "$(scenario t1 "$HEAD"$'controller:\n\tm: 3\n')" --out "$WORK/o1"
expect_error "scenario: duplicate key" "t2.yaml:[0-9]+:[0-9]+.*duration" "$AHQP" run "$(scenario t2 "$HEAD"'duration: 2.0
')" --out "$WORK/o2"
expect_error "scenario: push 1e400 N" "t3.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t3 "$HEAD"'disturbances:
  - {t: 0.5, duration: 0.1, direction: [0, 1, 0], magnitude: 1e400}
')" --out "$WORK/o3"
expect_error "scenario: push .nan" "t4.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t4 "$HEAD"'disturbances:
  - {t: 0.5, duration: 0.1, direction: [0, 1, 0], magnitude: .nan}
')" --out "$WORK/o4"
expect_error "scenario: push 600 N" "t5.yaml:[0-9]+:[0-9]+.*magnitude" "$AHQP" run "$(scenario t5 "$HEAD"'disturbances:
  - {t: 0.5, duration: 0.1, direction: [0, 1, 0], magnitude: 600}
')" --out "$WORK/o5"
expect_error "scenario: m: 4" "t6.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t6 "$HEAD"'controller:
  m: 4
')" --out "$WORK/o6"
expect_error "scenario: joint_limits_scale 1.5" "t7.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t7 "$HEAD"'controller:
  joint_limits_scale: 1.5
')" --out "$WORK/o7"
expect_error "scenario: initial_q 6 entries" "t8.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t8 "${HEAD/robot:/robot:
  initial_q: [0, 0, 0, -1, 0, 1, ]}")" --out "$WORK/o8"
expect_error "scenario: noise q_stddev -1" "t9.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t9 "${HEAD/plant:/plant:
  noise: \{q_stddev: -1, dq_stddev: 0\}}")" --out "$WORK/o9"
expect_error "scenario: binary garbage" "t10.yaml" "$AHQP" run "$(scenario t10 "$(head -c 300 /dev/urandom | tr -d '\0')")" --out "$WORK/o10"
expect_error "scenario: push duration 0" "t11.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t11 "$HEAD"'disturbances:
  - {t: 0.5, duration: 0, direction: [0, 1, 0], magnitude: 100}
')" --out "$WORK/o11"
expect_error "scenario: direction [0,0,0]" "t12.yaml:[0-9]+:[0-9]+" "$AHQP" run "$(scenario t12 "$HEAD"'disturbances:
  - {t: 0.5, duration: 0.1, direction: [0, 0, 0], magnitude: 100}
')" --out "$WORK/o12"
expect_error "scenario: model missing" "robot.model" "$AHQP" run "$(scenario t13 "${HEAD/panda\/panda.xml/panda\/nothere.xml}")" --out "$WORK/o13"

# URDF files (ahqp model).
U="$SRC/tests/robot/data/two_link.urdf"
sed 's/type="revolute"/type="rotary"/' "$U" >"$WORK/u1.urdf"
expect_error "urdf: invalid joint type" "u1.urdf" "$AHQP" model "$WORK/u1.urdf"
sed 's/lower="-2.0" upper="2.0"/lower="2.0" upper="-2.0"/' "$U" >"$WORK/u2.urdf"
expect_error "urdf: inverted range" "u2.urdf" "$AHQP" model "$WORK/u2.urdf"
sed 's/origin xyz="0.5 0 0" rpy/origin xyz="nan 0 0" rpy/' "$U" >"$WORK/u3.urdf"
expect_error "urdf: NaN origin" "u3.urdf" "$AHQP" model "$WORK/u3.urdf"
head -c 400 "$U" >"$WORK/u4.urdf"
expect_error "urdf: truncated" "u4.urdf" "$AHQP" model "$WORK/u4.urdf"
sed 's/<parent link="upper"\/>/<parent link="nowhere"\/>/' "$U" >"$WORK/u5.urdf"
expect_error "urdf: unknown parent" "u5.urdf" "$AHQP" model "$WORK/u5.urdf"
sed 's/<mass value="2.0"\/>/<mass value="-2.0"\/>/' "$U" >"$WORK/u6.urdf"
expect_error "urdf: negative mass" "u6.urdf" "$AHQP" model "$WORK/u6.urdf"
: >"$WORK/u7.urdf"
expect_error "urdf: empty" "u7.urdf" "$AHQP" model "$WORK/u7.urdf"

# Limits files (ahqp model --limits).
L="$SRC/models/panda/limits.yaml"
sed 's/joints: \[joint1, joint2/joints: [joint1, joint1/' "$L" >"$WORK/l1.yaml"
expect_error "limits: duplicate joint" "l1.yaml:[0-9]+:[0-9]+" "$AHQP" model "$SRC/models/panda/panda.xml" --limits "$WORK/l1.yaml"
sed 's/^dq_max: \[2.1750, /dq_max: [/' "$L" >"$WORK/l2.yaml"
expect_error "limits: 6 dq_max" "l2.yaml:[0-9]+:[0-9]+" "$AHQP" model "$SRC/models/panda/panda.xml" --limits "$WORK/l2.yaml"
sed 's/^tau_max: \[87.0/tau_max: [-87.0/' "$L" >"$WORK/l3.yaml"
expect_error "limits: negative tau_max" "l3.yaml:[0-9]+:[0-9]+" "$AHQP" model "$SRC/models/panda/panda.xml" --limits "$WORK/l3.yaml"
sed 's/^ddq_max: \[15.0/ddq_max: [.inf/' "$L" >"$WORK/l4.yaml"
expect_error "limits: inf ddq_max" "l4.yaml:[0-9]+:[0-9]+" "$AHQP" model "$SRC/models/panda/panda.xml" --limits "$WORK/l4.yaml"

# hlsp files.
printf '{"format": "hlsp-v1", "n": 2, "levels": [{"A": [[1, 0]], "b": [1e308], "C": [], "d_lower": [], "d_upper": []}]}' >"$WORK/h1.json"
expect_error "hlsp: b = 1e308" "h1.json" "$AHQP" hlsp solve "$WORK/h1.json"
printf '{"format": "hlsp-v1", "n": 100000, "levels": []}' >"$WORK/h2.json"
expect_error "hlsp: n = 100000" "h2.json" "$AHQP" hlsp solve "$WORK/h2.json"
printf '{"format": "hlsp-v1", "n": 2, "levels": [{"A": [[1, NaN]], "b": [1]}]}' >"$WORK/h3.json"
expect_error "hlsp: NaN" "h3.json" "$AHQP" hlsp solve "$WORK/h3.json"
printf '{"format": "hlsp-v1", "n": 2, "levels": [{"A": [[1, 0, 3]], "b": [1]}]}' >"$WORK/h4.json"
expect_error "hlsp: row of 3 for n = 2" "h4.json" "$AHQP" hlsp solve "$WORK/h4.json"

# Logs (ahqp check).
"$AHQP" run "$(scenario good "$HEAD")" --out "$WORK/good" >/dev/null 2>&1
awk 'NR == 1 || NR > 2' "$WORK/good/log.csv" >"$WORK/c1.csv"
expect_error "log: first row missing (t starts at 0.001, ok) then a row removed" "line" bash -c "awk 'NR != 300' '$WORK/c1.csv' > '$WORK/c2.csv'; '$AHQP' check '$WORK/c2.csv'"
awk -F, 'BEGIN{OFS=","} NR == 1 {print; next} {$1 = $1 * 2; print}' "$WORK/good/log.csv" >"$WORK/c3.csv"
expect_error "log: every t doubled (2 ms)" "period|expected" "$AHQP" check "$WORK/c3.csv"
head -1 "$WORK/good/log.csv" | cut -d, -f1-10 >"$WORK/c4.csv"
expect_error "log: header of 10 columns only" "c4.csv" "$AHQP" check "$WORK/c4.csv"
echo "$fails failure(s)"
