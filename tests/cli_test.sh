#!/usr/bin/env bash
# The molten program end to end: exit codes, outputs, resume. Usage: cli_test.sh MOLTEN SCENES_DIR
set -u
molten=$1
scenes=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1  # a command that should be refused but runs writes its scene's default folder here
failures=0
passes=0
expect() {  # expect CODE DESCRIPTION COMMAND...
  local want=$1 what=$2
  shift 2
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$want" ]; then
    echo "FAIL: $what: exit $got, expected $want"; cat "$work/out" "$work/err"; failures=$((failures + 1))
  else
    echo "ok: $what"; passes=$((passes + 1))
  fi
}
check() {  # check DESCRIPTION TEST-EXPRESSION...
  local what=$1
  shift
  if "$@"; then echo "ok: $what"; passes=$((passes + 1)); else echo "FAIL: $what"; failures=$((failures + 1)); fi
}

expect 0 "info on a ready scene" "$molten" info "$scenes/heat_bar.toml"
check "info names the particle count" grep -q "particles    1440" "$work/out"
check "info names the heat kernel's shared capacity" grep -q "^capacity     one sigma m for every particle" "$work/out"
expect 0 "info on a damped scene" "$molten" info "$scenes/sheet_iron.toml"
check "info names the damped kernel's theta records" grep -q "^capacity     theta read per pair with the velocities" "$work/out"
expect 0 "validate a ready scene" "$molten" validate "$scenes/sheet_iron.toml" --steps 3
expect 0 "run a ready scene" "$molten" run "$scenes/heat_bar.toml" --steps 40 --out "$work/run" --frames-every 20 \
  --checkpoint-every 20 --quiet
check "thermo table written" test -s "$work/run/thermo.csv"
check "frames written" test -s "$work/run/frames/frame-000000020.png" -a -s "$work/run/frames/frame-000000020.xyz"
check "checkpoints written" test -s "$work/run/checkpoints/step-000000020.ckpt" -a -s "$work/run/checkpoints/step-000000040.ckpt"
expect 0 "resume from a checkpoint" "$molten" run "$scenes/heat_bar.toml" --steps 40 --out "$work/resumed" \
  --resume "$work/run/checkpoints/step-000000020.ckpt" --frames-every 20 --quiet
check "resumed thermo table is a new file" test -s "$work/resumed/thermo-from-000000020.csv"
check "resumed run ends bitwise where the first one did" \
  cmp -s "$work/run/frames/frame-000000040.xyz" "$work/resumed/frames/frame-000000040.xyz"

printf 'name = "bad"\n[[body]]\ncells = [4, 4, 4]\n[forces]\ngravty = [0, 0, -1]\n' >"$work/bad.toml"
expect 2 "invalid scene is refused" "$molten" run "$work/bad.toml" --out "$work/bad-out" --quiet
check "the error names file, line and key" grep -q "bad.toml:5:1: key 'forces.gravty': unknown key (did you mean 'gravity'?)" "$work/err"
check "nothing is written for an invalid scene" test ! -e "$work/bad-out"
expect 2 "missing scene file" "$molten" run "$work/none.toml" --quiet
expect 2 "bad command-line value" "$molten" run "$scenes/heat_bar.toml" --threads 0
printf 'not a checkpoint\n' >"$work/fake.ckpt"
expect 3 "foreign checkpoint is refused" "$molten" run "$scenes/heat_bar.toml" --resume "$work/fake.ckpt" --quiet
# A well-formed checkpoint whose contents do not fit the scene: same name, dt,
# particle count and heat ledger, but half of its particles are of a second material.
cat >"$work/two_materials.toml" <<'EOF'
name = "heat_bar"
[[material]]
name = "bar"
[[material]]
name = "other"
[[body]]
material = "bar"
cells = [20, 3, 3]
[[body]]
material = "other"
cells = [20, 3, 3]
origin = [30.0, 0.0, 0.0]
[box]
lo = [-5.0, 0.0, 0.0]
hi = [62.0, 4.242640687119285, 4.242640687119285]
periodic = [false, true, true]
[[object]]
name = "heater"
shape = "plane"
normal = [1.0, 0.0, 0.0]
collides = false
[object.heat]
temperature = 1.0
conductance = 20.0
[run]
dt = 0.02
mechanics = false
EOF
two_ckpt="$work/two/checkpoints/step-000000000.ckpt"
expect 0 "a checkpoint of a two-material scene" "$molten" run "$work/two_materials.toml" --steps 0 --out "$work/two" --quiet
expect 2 "a checkpoint that does not fit the scene is refused" "$molten" run "$scenes/heat_bar.toml" \
  --resume "$two_ckpt" --out "$work/misfit" --quiet
check "the refusal names the file, the particle and the material index" \
  grep -q "checkpoint $two_ckpt: particle id [0-9]* has material index 1, the scene has 1 material$" "$work/err"
check "nothing is written for a checkpoint that does not fit" test ! -e "$work/misfit"

# Out-of-range values are usage errors that name the option, never crashes or silent clamps.
refused() {  # refused OPTION-NAME-IN-MESSAGE ARGS...: exit 2, and the message names the option
  local name=$1
  shift
  expect 2 "refused: $*" "$molten" "$@"
  check "the refusal of '$*' names $name" grep -q -- "$name" "$work/err"
}
bar="$scenes/heat_bar.toml"
refused --threads run "$bar" --threads -1 --quiet
refused --threads run "$bar" --threads 100000 --quiet
refused --threads run "$bar" --threads two --quiet
refused --steps run "$bar" --steps -5 --quiet
refused --steps run "$bar" --steps 1e99 --quiet
refused --time run "$bar" --time 0 --quiet
refused --time run "$bar" --time -1 --quiet
refused --time run "$bar" --time 1e300 --quiet
refused --thermo-every run "$bar" --thermo-every -1 --quiet
refused --frames-every run "$bar" --frames-every -10 --quiet
refused --checkpoint-every run "$bar" --checkpoint-every -3 --quiet
refused --scale run "$bar" --scale 0 --quiet
refused --memory-limit run "$bar" --memory-limit 0 --quiet
refused --memory-limit run "$bar" --memory-limit 8X --quiet
refused --steps validate "$bar" --steps 0
refused --tolerance validate "$bar" --tolerance -1
check "no output folder from a refused command line" test ! -e "$work/molten-out"

# Resource limits: the estimate is checked before anything is built or written.
expect 0 "info reports the memory estimate" "$molten" info "$bar"
check "info names the estimate" grep -q "^estimate .* at the peak" "$work/out"
expect 2 "a scene over --memory-limit is refused" "$molten" info "$bar" --memory-limit 1M
check "the refusal gives the estimate and the limit" \
  grep -q 'scene "heat_bar" .* needs an estimated .* for 1440 particles .* more than the 1 MiB limit (--memory-limit 1M)' "$work/err"
expect 2 "a scene larger than the machine is refused" "$molten" run "$bar" --scale 1000 --out "$work/huge" --quiet
check "the refusal names the available memory" grep -q "1440000000000 particles.*limit (MemAvailable\|1440000000000 particles.*limit (the memory left" "$work/err"
check "nothing is written for a scene that does not fit" test ! -e "$work/huge"

# Signals: SIGTERM or SIGINT ends the current step, checkpoints it, flushes the
# thermo table and exits 5; resuming from that checkpoint continues bitwise.
# The bar at --scale 3 (about 1 s for 400 steps here): at scale 1 the run took
# 0.07 s and sometimes ended within the 0.05 s poll before its signal came.
steps=400
grow=(--scale 3)
expect 0 "an uninterrupted run" "$molten" run "$bar" "${grow[@]}" --steps $steps --out "$work/whole" --checkpoint-every 0 --quiet
stop_run() {  # stop_run SIGNAL DIR: starts a run, signals it once its first periodic checkpoint exists
  local sig=$1 dir=$2
  set -m  # own process group: a background job of a script otherwise starts with SIGINT ignored
  "$molten" run "$bar" "${grow[@]}" --steps $steps --out "$dir" --checkpoint-every 50 --thermo-every 7 --quiet \
    >"$work/out" 2>"$work/err" &
  local pid=$!
  set +m
  for _ in $(seq 300); do [ -e "$dir/checkpoints/step-000000050.ckpt" ] && break; sleep 0.05; done
  kill -s "$sig" "$pid"
  wait "$pid"
}
for sig in TERM INT; do
  dir="$work/stopped-$sig"
  stop_run $sig "$dir"
  got=$?
  check "SIG$sig stops the run with exit 5 (got $got)" test "$got" -eq 5
  check "SIG$sig: the message says where to continue" grep -q "stopped by SIG$sig at step [0-9]* of $steps; checkpoint" "$work/out"
  last=$(ls "$dir/checkpoints" | sort | tail -n 1)
  at=$(echo "$last" | sed 's/step-0*\([0-9]*\)\.ckpt/\1/')
  check "SIG$sig stopped before the end (step $at)" test "$at" -lt $steps
  check "SIG$sig: the thermo table ends at the checkpointed step" \
    test "$(tail -n 1 "$dir/thermo.csv" | cut -d, -f1)" = "$at"
  expect 0 "SIG$sig: resume from the stop's checkpoint" "$molten" run "$bar" "${grow[@]}" --steps $steps --out "$dir" \
    --resume "$dir/checkpoints/$last" --checkpoint-every 0 --quiet
  check "SIG$sig: the resumed run ends bitwise where the uninterrupted one did" \
    cmp -s "$work/whole/checkpoints/step-000000400.ckpt" "$dir/checkpoints/step-000000400.ckpt"
done

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
