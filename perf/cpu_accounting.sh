# Sourced by perf/record.sh, perf/run_benchmarks.sh and perf/ab.sh: how much CPU
# other processes took while a benchmark ran (a shared machine's main noise), and
# need_python3, which the scripts that run python3 call first.

# Busy CPU time of the whole machine, in clock ticks.
busy_ticks() { awk '/^cpu /{print $2 + $3 + $4 + $7 + $8 + $9}' /proc/stat; }
# Sets REPLY to the CPU seconds (user + system) of this shell's finished children.
# Called directly, never as $(...): a subshell would report its own, empty, children.
children_cpu() {
  local f
  f=$(mktemp)
  times > "$f"
  REPLY=$(awk 'NR == 2 {split($0, t, /[ ms]+/); print 60 * t[1] + t[2] + 60 * t[3] + t[4]}' "$f")
  rm -f "$f"
}

# others_start, then the benchmark as this shell's child, then others_stop, which
# sets others_wall (s), others_own (CPU-s of this shell's children meanwhile),
# others_cpu (CPU-s of every other process) and others_percent (others_cpu as a
# share of all the CPUs' time). Both called directly, for children_cpu's sake.
# Where /proc/stat cannot be read, others_percent is "?" and others_too_busy fails.
others_start() {
  children_cpu
  others_children_before=$REPLY
  others_busy_before=$(busy_ticks) || others_busy_before=""
  others_began=$(date +%s.%N)
}
others_stop() {
  local now
  now=$(busy_ticks) || now=""
  children_cpu
  if [[ ! "$now$others_busy_before" =~ ^[0-9]+$ ]] ||
     ! read -r others_wall others_own others_cpu others_percent < <(
    awk -v a="$others_began" -v b="$(date +%s.%N)" -v busy="$((now - others_busy_before))" -v hz="$(getconf CLK_TCK)" \
        -v before="$others_children_before" -v after="$REPLY" -v n="$(nproc)" \
        'BEGIN{wall = b - a; own = after - before; o = busy / hz - own; if (o < 0) o = 0;
               printf "%.1f %.1f %.1f %.1f\n", wall, own, o, 100 * o / ((wall > 0 ? wall : 1) * n)}'); then
    echo "cpu_accounting.sh: cannot tell how much CPU other processes took" >&2
    others_wall="?" others_own="?" others_cpu="?" others_percent="?"
  fi
}
# Succeeds when others took enough of the CPUs to make the timings suspect.
others_too_busy() { [[ "$others_percent" != "?" ]] && awk -v o="$others_percent" 'BEGIN{exit !(o > 5)}'; }

# Installs python3 where it is missing (apt-get, as root); $1 names the caller in the error.
need_python3() {
  if ! command -v python3 >/dev/null; then
    ((EUID == 0)) || { echo "$1: python3 is missing: run as root to install it, or install it" >&2; exit 2; }
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3 >/dev/null
  fi
}
