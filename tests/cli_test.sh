#!/usr/bin/env bash
# The molten program end to end: exit codes, outputs, resume. Usage: cli_test.sh MOLTEN SCENES_DIR
set -u
molten=$1
scenes=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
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

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
