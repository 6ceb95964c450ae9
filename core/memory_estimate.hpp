#pragma once
// What a scene will need in memory, known before a single particle is
// allocated, and the limit it has to fit: `molten run` and `molten info`
// refuse a scene whose estimate exceeds the limit instead of being killed by
// the kernel's OOM killer halfway through building it.
//
// The estimate is the run's peak: the particle store, the neighbour lists and
// cell grid, the bonds the thermo table's bond fraction compares against, and
// the transient copies a checkpoint write makes (the run state, and the
// serialised payload). Neighbours per particle come from the close-packed
// density of the scene's lattices within the list range (cutoff + skin), which
// is what a condensed body holds; a gas holds fewer, so it is an upper bound.

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

#include "scene/scene.hpp"

namespace molten {

struct MemoryEstimate {
  std::size_t particles = 0;
  int threads = 1;  // the OpenMP threads whose rebuild peak `neighbours` counts
  double neighbours_per_particle = 0.0;  // listed per particle (full lists)
  std::uint64_t store = 0;       // particle store columns
  std::uint64_t neighbours = 0;  // Verlet lists at a rebuild's peak with its scratch, cell grid, built positions
  std::uint64_t analysis = 0;    // reference bonds and per-frame bond fractions
  std::uint64_t checkpoint = 0;  // transient: state copy and payload while a checkpoint is written
  [[nodiscard]] std::uint64_t total() const { return store + neighbours + analysis + checkpoint; }
};

// "2 threads (store 4.1 MiB, neighbour lists 5.3 MiB, analysis 1.2 MiB,
// checkpoint and build copies 3.3 MiB)": the estimate's threads and its parts,
// as `molten info` and the refusal name them.
std::string describe_parts(const MemoryEstimate& estimate);

// `threads`: the OpenMP threads the run builds its lists on (below 1 taken as
// 1); a rebuild's peak grows with them. Throws scene::SceneError (as building
// would) for a body whose data file is unreadable.
MemoryEstimate estimate_memory(const scene::Scene& scene, int threads);
// The same on omp_get_max_threads(), the threads a run in this process builds
// on once --threads has been applied.
MemoryEstimate estimate_memory(const scene::Scene& scene);

struct MemoryLimit {
  std::uint64_t bytes = 0;
  std::string source;  // where it came from, for messages: "--memory-limit 8G", "MemAvailable in /proc/meminfo"
};

// "8G", "500M", "1.5G", "64K", "1T" (binary multiples, an optional trailing
// "B" or "iB", any case) or a plain byte count. Throws std::invalid_argument
// for anything else, zero, or more than 2^64 bytes.
std::uint64_t parse_memory_size(std::string_view text);

// The memory this process may still take: MemAvailable from /proc/meminfo,
// lowered to what the process's cgroup (v2) still allows when it sets a
// limit. nullopt when /proc/meminfo cannot be read.
std::optional<MemoryLimit> available_memory();

// Throws MemoryLimitError, with the estimate and the limit, when the scene does not fit.
void check_memory(const scene::Scene& scene, const MemoryEstimate& estimate, const MemoryLimit& limit);

// "1.5 GiB", "640 KiB", "12 bytes".
std::string format_bytes(std::uint64_t bytes);

class MemoryLimitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace molten
