#!/usr/bin/env bash
# A run far past its stable time step, end to end (docs/tradeoff.md, "Stability
# at the extremes"). Usage: blowup_test.sh MOLTEN
#
# A 4 x 4 x 4 FCC block at dt = 3 times the mechanical estimate that `molten
# info` prints: the run must exit 4 within 5 steps with a message naming the
# step, the particle and the quantity; its thermo table and frames hold no nan or
# inf; it must write no checkpoint at or after the failing step; and its last
# checkpoint must be bitwise the final checkpoint of a run stopped at that step.
# A conductivity 1000 times past the explicit heat limit with one fixed
# substep is refused at the first step (exit 2), naming substeps = "auto".
set -u
molten=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failures=0
passes=0
check() {  # check DESCRIPTION TEST-COMMAND...
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; passes=$((passes + 1)); else echo "FAIL: $what"; failures=$((failures + 1)); fi
}

scene() {  # scene DT CONDUCTIVITY SUBSTEPS
  cat <<EOF
name = "blowup"
[[material]]
r_b = 1.3
conductivity = $2
[[body]]
cells = [4, 4, 4]
jitter = 0.02
temperature = 0.5
[heat]
substeps = $3
[run]
dt = $1
[output]
formats = ["xyz", "vtk"]
EOF
}

scene 0.001 1.0 1 >probe.toml
limit=$("$molten" info probe.toml | sed -n 's/.*stable below \([0-9.e+-]*\) (mechanics).*/\1/p')
[ -n "$limit" ] || { echo "FAIL: no mechanical estimate in molten info"; exit 1; }
dt=$(awk -v l="$limit" 'BEGIN { printf "%.6g", 3 * l }')
scene "$dt" 1.0 1 >fast.toml
echo "mechanical estimate $limit, dt = $dt"

"$molten" run fast.toml --out blown --steps 200 --thermo-every 1 --frames-every 1 --checkpoint-every 1 --quiet \
  >blown.log 2>blown.err
code=$?
check "a blow-up exits 4 (got $code)" test "$code" -eq 4
cat blown.err
pattern='unstable: particle id [0-9]+ moved [0-9.e+]+ r_o in one step at step [0-9]+'
check "the message names the particle, the displacement and the step" grep -qE "$pattern" blown.err
step=$(grep -oE "$pattern" blown.err | sed 's/.* at step //')
step=${step:-0}
check "caught within 5 steps (step $step; measured 4)" test "$step" -ge 2 -a "$step" -le 5

# Nothing non-finite anywhere: every number in the table and the frames.
check "thermo.csv has a row per good step and no nan or inf" \
  bash -c "[ \$(tail -n +2 blown/thermo.csv | wc -l) -eq $step ] && ! grep -qiwE 'nan|inf|infinity' blown/thermo.csv"
frames=$(ls blown/frames | wc -l)
check "frames for steps 0..$((step - 1)) only, xyz and vtk ($frames files)" test "$frames" -eq $((2 * step))
check "no frame holds nan or inf" bash -c "! grep -qiwE 'nan|inf|infinity' blown/frames/*"
last=$(printf 'step-%09d.ckpt' $((step - 1)))
check "no checkpoint at or after the failing step" \
  bash -c "[ \$(ls blown/checkpoints | wc -l) -eq $((step - 1)) ] && [ \$(ls blown/checkpoints | tail -n 1) = $last ]"

"$molten" run fast.toml --out stopped --steps $((step - 1)) --quiet >stopped.log 2>&1
check "the run stopped before the failing step succeeds" test $? -eq 0
check "the last checkpoint is bitwise the stopped run's ($last)" cmp -s "blown/checkpoints/$last" "stopped/checkpoints/$last"

# Heat: dt = 0.01 against a limit of about 1e-5 (sigma m r_o^2 / (4 k), k = 25000).
scene 0.01 25000.0 1 >hot.toml
"$molten" run hot.toml --out hot --steps 10 --quiet >hot.log 2>hot.err
code=$?
check "one substep certain to diverge is refused with exit 2 (got $code)" test "$code" -eq 2
cat hot.err
check "the refusal names the fix" grep -q 'substeps = "auto"' hot.err
check "nothing past step 0 was written" test ! -e hot/checkpoints/step-000000001.ckpt
scene 0.01 25000.0 '"auto"' >auto.toml
"$molten" run auto.toml --out auto --steps 10 --thermo-every 1 --quiet >auto.log 2>&1
check "with substeps = \"auto\" the same scene runs" test $? -eq 0
check "and its table holds no nan or inf" bash -c "! grep -qiwE 'nan|inf|infinity' auto/thermo.csv"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
