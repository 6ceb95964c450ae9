#!/usr/bin/env bash
# Fault injection (docs/robustness.md). Usage: fault_injection.sh MOLTEN SCENES_DIR [KILLS]
#
# 1. SIGKILL at random points while a run writes frames and checkpoints every
#    few steps, KILLS times (default 25); each killed run is resumed from the
#    newest checkpoint on disk. After every kill, every checkpoint and frame
#    under its final name must be bitwise the uninterrupted run's file of the
#    same step: complete, valid, and the same state. A chain that reaches the
#    end is compared with the uninterrupted run's last checkpoint and frame, so
#    each resume is checked bitwise through to the end.
# 2. A full disk (a 192 KiB tmpfs; skipped where mount is not permitted), a
#    file-size limit (RLIMIT_FSIZE, SIGXFSZ ignored) and unwritable folders:
#    exit 3 with a message naming the file and the system's reason, and
#    nothing partial left under a final name, nor temporaries.
#
# FAULT_SEED=<n> FAULT_WINDOW_MS=<ms> replay the kill times of an earlier run (each
# run prints both: the window follows the reference run's time on its machine).
set -u
molten=$1
kills=${3:-25}
seed=${FAULT_SEED:-$$}
# A replay's values are checked before anything runs.
if ! [[ $seed =~ ^(0|[1-9][0-9]{0,17})$ ]]; then
  echo "FAIL: FAULT_SEED=$seed: give a whole number, without leading zeros"
  exit 1
fi
if [ -n "${FAULT_WINDOW_MS:-}" ] && ! [[ $FAULT_WINDOW_MS =~ ^[1-9][0-9]{0,2}$ ]]; then
  echo "FAIL: FAULT_WINDOW_MS=$FAULT_WINDOW_MS: give a whole number of milliseconds from 1 to 999, without leading zeros"
  exit 1
fi
RANDOM=$seed
# In memory where possible: fsync there costs nothing, so the run's speed and
# the spread of kill times do not depend on how busy the disk is.
work=$(mktemp -d -p "$([ -w /dev/shm ] && echo /dev/shm || echo "${TMPDIR:-/tmp}")")
cleanup() {
  mountpoint -q "$work/tiny" 2>/dev/null && umount "$work/tiny"
  rm -rf "$work"
}
trap cleanup EXIT
chmod 755 "$work"  # readable by the unprivileged user of the permission checks
cd "$work" || exit 1
failures=0
passes=0
ok() { echo "ok: $1"; passes=$((passes + 1)); }
fail() { echo "FAIL: $1"; failures=$((failures + 1)); }
check() {  # check DESCRIPTION TEST-COMMAND...
  local what=$1
  shift
  if "$@"; then ok "$what"; else fail "$what"; fi
}
echo "seed $seed"

# A block dropped onto a hot plate: mechanics, heat and list rebuilds all run,
# so a resume that lost any state would drift from the reference.
cat >"$work/drop.toml" <<'EOF'
name = "drop"
[[material]]
r_b = 1.3
conductivity = 2.0
[[body]]
cells = [5, 5, 5]
origin = [0, 0, 0.5]
temperature = 1.0
jitter = 0.02
velocity = [0.0, 0.0, -0.2]
[forces]
gravity = [0.0, 0.0, -0.1]
[[object]]
name = "plate"
shape = "plane"
[object.heat]
temperature = 4.0
conductance = 0.5
[run]
dt = 0.005
[output]
formats = ["xyz", "vtk"]
EOF
steps=2500
final=$(printf 'step-%09d.ckpt' $steps)
final_frame=$(printf 'frame-%09d.xyz' $steps)
# One thread: kill times then spread over the run the same way however loaded
# the machine is (results do not depend on the thread count; other tests check that).
run_args=(--threads 1 run "$work/drop.toml" --steps $steps --frames-every 10 --checkpoint-every 10 --thermo-every 10
  --quiet)
run() { "$molten" "${run_args[@]}" "$@"; }

started=$(date +%s%N)
run --out ref >ref.log 2>&1 || { cat ref.log; echo "FAIL: the uninterrupted reference run"; exit 1; }
ref_ms=$((($(date +%s%N) - started) / 1000000))
# Kill times fall in the first three quarters of the reference run, from 50
# ms to 0.8 s: with a fixed 0.8 s, a run of 0.5 s on a fast machine finished before
# its kill in about half the tries, and the check below failed by chance.
window_ms=$((ref_ms * 3 / 4))
window_ms=${FAULT_WINDOW_MS:-$((window_ms < 50 ? 50 : window_ms > 800 ? 800 : window_ms))}
echo "reference run: $steps steps in $ref_ms ms; kills within the first $window_ms ms of a run"
echo "FAULT_SEED=$seed FAULT_WINDOW_MS=$window_ms replays these kill times"
(cd ref && find checkpoints frames -type f -print0 | xargs -0 sha256sum) >ref.sums

# Every checkpoint and frame under its final name written since the marker was
# touched is bitwise the reference's file of that step (one sha256sum for all:
# a cmp per file costs a fork each).
same_as_reference() {  # same_as_reference DIR [ABSOLUTE-MARKER]: prints each file that differs; false if any
  local dir=$1 marker=${2:-}
  local newer=()
  [ -n "$marker" ] && newer=(-newer "$marker")
  (cd "$dir" && find checkpoints frames -type f ! -name '.*' "${newer[@]}" -print0 2>/dev/null | xargs -0 -r sha256sum) \
    >got.sums
  if grep -vxFf ref.sums got.sums >bad.sums; then
    sed 's/^[0-9a-f]*  /  differs from the reference: /' bad.sums
    return 1
  fi
}
newest_checkpoint() { ls "$1/checkpoints" 2>/dev/null | grep -E '^step-[0-9]+\.ckpt$' | sort | tail -n 1; }

# --- 1. SIGKILL at random points --------------------------------------------
chain=chain
resume=()
killed=0 finished=0 diverged=0 temporaries=0 resumes=0
for ((k = 1; k <= kills; k++)); do
  touch "$work/marker"
  # Not through run(): $! must be molten itself, not a subshell around it.
  "$molten" "${run_args[@]}" --out "$chain" "${resume[@]}" >kill.log 2>&1 &
  pid=$!
  # The start, the build, a resume, and writes of every kind are all hit.
  sleep "$(printf '0.%03d' $((RANDOM % window_ms)))"
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null  # no "Killed" notice from the shell
  rc=$?
  if [ $rc -eq 137 ]; then
    killed=$((killed + 1))
  elif [ $rc -eq 0 ]; then
    finished=$((finished + 1))  # it reached the end before the kill
  else
    fail "kill $k: the run failed by itself (exit $rc)"; cat kill.log
  fi
  same_as_reference "$chain" "$work/marker" || { diverged=$((diverged + 1)); fail "kill $k: files on disk differ from the reference"; }
  temporaries=$((temporaries + $(find "$chain" -name '.*.tmp.*' -newer "$work/marker" | wc -l)))
  if [ $rc -eq 0 ]; then
    if cmp -s "ref/checkpoints/$final" "$chain/checkpoints/$final" &&
      cmp -s "ref/frames/$final_frame" "$chain/frames/$final_frame"; then
      ok "kill $k: the chain of $resumes resumes ends bitwise where the uninterrupted run does"
    else
      fail "kill $k: the chain of $resumes resumes ends elsewhere than the uninterrupted run"
    fi
    rm -rf "$chain"
    resume=()
    resumes=0
    continue
  fi
  newest=$(newest_checkpoint "$chain")
  if [ -n "$newest" ]; then
    resume=(--resume "$chain/checkpoints/$newest")
    resumes=$((resumes + 1))
  else
    resume=()  # killed before its first checkpoint: start again
  fi
done
check "$killed of $kills runs were killed mid-run" test "$killed" -ge $((kills / 2))
check "after every kill the checkpoints and frames on disk were the reference's ($diverged kills left others)" \
  test "$diverged" -eq 0
echo "  killed writers left $temporaries hidden temporary files in all (never read; a later write uses a new name)"
# Finish the last chain: it too must end exactly where the uninterrupted run does.
run --out "$chain" "${resume[@]}" >kill.log 2>&1
check "resuming the last chain runs to the end" test $? -eq 0
check "the last chain ends bitwise where the uninterrupted run does" \
  cmp -s "ref/checkpoints/$final" "$chain/checkpoints/$final"

# --- 2. Full disk, file-size limit, unwritable folders ----------------------
# A failed write: exit 3, a message naming the file and the reason, no
# temporaries left, and every final-named file still the reference's.
expect_failed_write() {  # expect_failed_write WHAT DIR REASON-REGEX RC
  local what=$1 dir=$2 reason=$3 rc=$4
  check "$what: exit 3 (got $rc)" test "$rc" -eq 3
  check "$what: the message names the file and the reason" grep -Eq "molten: .*$dir.*: .*($reason)" err.log
  check "$what: no temporary files are left" test -z "$(find "$dir" -name '.*.tmp.*' 2>/dev/null)"
  check "$what: every checkpoint and frame left is complete" same_as_reference "$dir"
}

if mkdir tiny && mount -t tmpfs -o size=192k tmpfs tiny 2>/dev/null; then
  run --out tiny/run >out.log 2>err.log
  expect_failed_write "full disk" tiny/run "No space left on device" $?
  umount tiny
else
  echo "skip: full disk (mounting a tmpfs is not permitted here)"
fi

# RLIMIT_FSIZE: a write past it fails with EFBIG instead of raising SIGXFSZ.
(ulimit -f 50 && trap '' XFSZ && exec "$molten" "${run_args[@]}" --out fsize) >out.log 2>err.log
expect_failed_write "file-size limit" fsize "File too large" $?

# Permissions bind root only through a user without them.
as_user() { if [ "$(id -u)" -eq 0 ]; then setpriv --reuid=65534 --regid=65534 --clear-groups "$@"; else "$@"; fi; }
if [ "$(id -u)" -ne 0 ] || command -v setpriv >/dev/null; then
  mkdir locked && chmod 555 locked
  as_user "$molten" --threads 1 run "$work/drop.toml" --steps 20 --quiet --out locked/run >out.log 2>err.log
  rc=$?
  check "unwritable output folder: exit 3 (got $rc)" test $rc -eq 3
  check "unwritable output folder: the message names it and the reason" grep -q "locked/run.*Permission denied\|Permission denied.*locked/run" err.log
  check "unwritable output folder: nothing is created" test ! -e locked/run

  mkdir -p ro/checkpoints && chmod 777 ro && chmod 555 ro/checkpoints
  as_user "$molten" --threads 1 run "$work/drop.toml" --steps 20 --checkpoint-every 10 --quiet --out ro >out.log 2>err.log
  expect_failed_write "unwritable checkpoint folder" ro "Permission denied" $?
  check "unwritable checkpoint folder: no checkpoint exists" test -z "$(ls -A ro/checkpoints)"
else
  echo "skip: unwritable folders (running as root without setpriv)"
fi

echo "$passes passed, $failures failed; $killed kills, $finished chains finished, seed $seed"
[ "$failures" -eq 0 ]
