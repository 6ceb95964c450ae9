# Sourced by perf/record.sh and perf/run_benchmarks.sh: how much CPU other
# processes took while a benchmark ran (a shared machine's main noise).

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
