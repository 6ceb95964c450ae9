#!/usr/bin/env bash
# molten and LAMMPS side by side on the same particles: writes the standard
# workload (perf/workload.hpp: jittered FCC block, r_o = 1, periodic, small
# random velocities; 32,000 particles by default) as a LAMMPS data file with
# molten's own writer (molten_workload), then runs, interleaved, K rounds of
#   molten   molten_bench step/verlet_heat (whole step, force + heat) and
#            step/verlet (whole step, heat off), 1 and 2 OpenMP threads
#   LAMMPS   Debian's lmp, pair_style lj/cut/opt and nm/cut (m = 2, n = 4: molten's
#            potential without the weight), 1 and 2 MPI ranks
# each for the same steps (velocity Verlet, dt 0.005, skin 0.2, cutoff sqrt 3,
# list checked every step), and prints median throughputs (atom-steps/s), the
# molten/LAMMPS ratios and both codes' neighbour counts. Rounds alternate their
# order so that the machine's drift spreads over both codes.
#
# usage: perf/lammps_side_by_side.sh [--runs K] [--cells N] [--steps S] [--build-dir DIR] [--no-build] [--keep DIR]
#   --runs K         rounds (default 5); every figure is the median of K runs
#   --cells N        FCC cells per side (default 20: 32,000 atoms)
#   --steps S        steps per run (default 200)
#   --build-dir DIR  build directory (default build/release; configured with the release preset if empty)
#   --no-build       use the molten_bench and molten_workload already built there
#   --keep DIR       keep the data file, inputs, logs and JSON in DIR (default: a temporary folder)
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
runs=5
cells=20
steps=200
build_dir=build/release
build=1
keep=""
while (($#)); do
  case "$1" in
    --runs) runs=${2:?--runs needs a number}; shift ;;
    --cells) cells=${2:?--cells needs a number}; shift ;;
    --steps) steps=${2:?--steps needs a number}; shift ;;
    --build-dir) build_dir=${2:?--build-dir needs a directory}; shift ;;
    --no-build) build=0 ;;
    --keep) keep=${2:?--keep needs a directory}; shift ;;
    -h|--help) sed -n '2,21p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "lammps_side_by_side.sh: unknown option '$1' (try --help)" >&2; exit 2 ;;
  esac
  shift
done
for v in runs cells steps; do
  [[ "${!v}" =~ ^[1-9][0-9]*$ ]] || { echo "lammps_side_by_side.sh: --$v must be a positive integer" >&2; exit 2; }
done

missing=()
command -v lmp >/dev/null || missing+=(lammps)
command -v mpirun >/dev/null || missing+=(openmpi-bin)
if ((${#missing[@]})); then
  echo "== installing ${missing[*]}"
  ((EUID == 0)) || { echo "lammps_side_by_side.sh: run as root to install ${missing[*]}, or install them" >&2; exit 2; }
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null
fi

cd "$root"
if ((build)); then
  [[ -f "$build_dir/CMakeCache.txt" ]] || cmake --preset release -B "$build_dir" >/dev/null
  cmake --build "$build_dir" --target molten_bench molten_workload
fi
for exe in molten_bench molten_workload; do
  [[ -x "$build_dir/perf/$exe" ]] || { echo "lammps_side_by_side.sh: $build_dir/perf/$exe not found" >&2; exit 1; }
done
bench=$(realpath "$build_dir/perf/molten_bench")

if [[ -n "$keep" ]]; then
  mkdir -p "$keep"
  work=$(realpath "$keep")
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
"$build_dir/perf/molten_workload" "$cells" "$work/workload.data"

# The same model in both codes where LAMMPS has it: lj/cut/opt (sigma = 2^(-1/6),
# so that its minimum sits at r_o = 1, like molten's) and nm/cut with E0 = 1,
# r0 = 1, N = 4, M = 2; cutoff r_b = sqrt 3, skin 0.2, list checked every step.
lammps_input() {  # style, coefficients
  cat <<EOF
units         lj
atom_style    atomic
boundary      p p p
read_data     workload.data
pair_style    $1 1.7320508075688772
pair_coeff    * * $2
neighbor      0.2 bin
neigh_modify  every 1 delay 0 check yes
timestep      0.005
fix           1 all nve
thermo        $steps
run           $steps
EOF
}
lammps_input lj/cut/opt "1.0 0.8908987181403393" > "$work/in.lj"
lammps_input nm/cut "1.0 1.0 4.0 2.0" > "$work/in.nm"

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
run_molten() {  # round
  if ! OMP_NUM_THREADS=2 "$bench" --molten_sizes="$cells" --molten_threads=1,2 --molten_steps="$steps" \
      --molten_step_force --benchmark_filter='^step/' --benchmark_repetitions=1 \
      --benchmark_out="$work/molten-$1.json" --benchmark_out_format=json >"$work/molten-$1.out" 2>&1; then
    tail -20 "$work/molten-$1.out" >&2
    echo "lammps_side_by_side.sh: molten_bench failed (output above)" >&2
    exit 1
  fi
}
run_lammps() {  # style, ranks, round
  local log="lammps-$1-$2-$3.log"
  if ! (cd "$work" && mpirun -np "$2" lmp -in "in.$1" -log "$log" -screen none >/dev/null 2>&1); then
    tail -20 "$work/$log" >&2
    echo "lammps_side_by_side.sh: lmp failed on in.$1 with $2 ranks (log above)" >&2
    exit 1
  fi
}
jobs=(molten "lammps lj 1" "lammps lj 2" "lammps nm 1" "lammps nm 2")
echo "== $runs rounds: molten_bench step/*, then lmp lj/cut/opt and nm/cut on 1 and 2 ranks;" \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
start=$(date +%s)
for ((r = 1; r <= runs; r++)); do
  order=("${jobs[@]}")
  if ((r % 2 == 0)); then  # even rounds run backwards
    order=()
    for ((k = ${#jobs[@]} - 1; k >= 0; k--)); do order+=("${jobs[k]}"); done
  fi
  for job in "${order[@]}"; do
    read -r code style ranks <<< "$job"
    if [[ "$code" == molten ]]; then run_molten "$r"; else run_lammps "$style" "$ranks" "$r"; fi
  done
  echo "   round $r done ($(($(date +%s) - start)) s, load average $(cut -d' ' -f1 /proc/loadavg))"
done

/usr/bin/env python3 - "$work" "$runs" <<'EOF'
import glob, json, os, re, statistics, sys

work, runs = sys.argv[1], int(sys.argv[2])
LOOP = re.compile(r"Loop time of ([\d.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms")
NEIGH = re.compile(r"Total # of neighbors = (\d+)")
BUILDS = re.compile(r"Neighbor list builds = (\d+)")

rates, extra = {}, {}
for path in sorted(glob.glob(os.path.join(work, "molten-*.json"))):
    for b in json.load(open(path, encoding="utf-8"))["benchmarks"]:
        m = re.match(r"step/(verlet_heat|verlet)/N:(\d+)/omp:(\d+)", b["name"])
        if not m:
            continue
        key = ("molten " + ("force + heat" if m[1] == "verlet_heat" else "force only"), int(m[3]))
        rates.setdefault(key, []).append(b["particle_steps_per_s"])
        extra[key] = (b["entries_per_particle_end"], b["rebuilds"])
for path in sorted(glob.glob(os.path.join(work, "lammps-*.log"))):
    style, ranks = re.match(r"lammps-(\w+)-(\d+)-\d+\.log", os.path.basename(path)).groups()
    text = open(path, encoding="utf-8").read()
    loop = LOOP.search(text)
    if not loop:
        sys.exit(f"no 'Loop time' line in {path}: did LAMMPS fail?")
    seconds, procs, nsteps, atoms = float(loop[1]), int(loop[2]), int(loop[3]), int(loop[4])
    key = ("LAMMPS " + {"lj": "lj/cut/opt", "nm": "nm/cut"}[style], int(ranks))
    rates.setdefault(key, []).append(atoms * nsteps / seconds)
    # LAMMPS counts a half list (newton on): each pair once; molten lists it twice.
    extra[key] = (2 * int(NEIGH.search(text)[1]) / atoms, int(BUILDS.search(text)[1]))

def med(key):
    return statistics.median(rates[key]) if key in rates else float("nan")

def spread(key):
    v = rates.get(key, [])
    return (max(v) - min(v)) / statistics.median(v) if len(v) > 1 else 0.0

rows = ["molten force + heat", "molten force only", "LAMMPS lj/cut/opt", "LAMMPS nm/cut"]
# Lists and builds as the widest run saw them (every run of a code lists the same pairs).
threads = sorted({t for _, t in rates})
print(f"\nmedians of {runs} runs, atom-steps/s (spread = (max - min) / median); "
      f"threads for molten, MPI ranks for LAMMPS\n")
print("| code, work | " + " | ".join(f"{t} thread{'s' if t > 1 else ''}/rank{'s' if t > 1 else ''}" for t in threads)
      + f" | listed neighbours per atom (full list), {threads[-1]} | list builds in the run |")
print("|---|" + "---|" * len(threads) + "---|---|")
for row in rows:
    cells = [f"{med((row, t)):.3g} ({100 * spread((row, t)):.0f}%)" for t in threads]
    e = extra.get((row, threads[-1]), (float("nan"), float("nan")))
    print(f"| {row} | " + " | ".join(cells) + f" | {e[0]:.1f} | {e[1]:.0f} |")
print("\nratios, molten / LAMMPS (same thread and rank count)\n")
print("| molten / LAMMPS | " + " | ".join(str(t) for t in threads) + " |")
print("|---|" + "---|" * len(threads))
for mine in rows[:2]:
    for theirs in rows[2:]:
        print(f"| {mine} / {theirs} | " + " | ".join(f"{med((mine, t)) / med((theirs, t)):.2f}" for t in threads) + " |")
EOF
echo "== load average now: $(cut -d' ' -f1-3 /proc/loadavg)"
