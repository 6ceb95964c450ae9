#pragma once
// Checkpoints: the complete run state in a versioned binary file with a
// checksum, written atomically, so a crash while writing leaves the previous
// checkpoint intact, and resuming continues bitwise like the uninterrupted run.
//
// Layout (little-endian; docs/file-formats.md):
//   header  "MOLTCKPT" | u32 format version | u32 0x01020304 (byte-order mark)
//           | u64 payload bytes | u32 CRC-32 (IEEE) of the payload
//   payload string scene name | f64 dt | u64 N | u8 has specific_heat | u8 has conductivity
//           | the store's columns, each N values: x y z vx vy vz fx fy fz mass psi heat_rate
//             theta n_neighbours (f64), material (i32), id (i64), then the optional columns
//           | i64 step | f64 time | i64 list builds | f64 x N built x, y, z
//           | u64 count, f64 x count ledger | u64 count, f64 x count source power
// A string is a u64 length and its bytes.

#include <cstdint>
#include <filesystem>
#include <string>

#include "simulation.hpp"

namespace molten::scene {
struct Scene;
}

namespace molten::io {

inline constexpr std::uint32_t kCheckpointVersion = 1;

struct Checkpoint {
  std::string scene;  // name of the scene that wrote it
  double dt = 0.0;    // its time step: resuming with another would not continue the run
  RunState state;
};

void write_checkpoint(const std::filesystem::path& path, const Checkpoint& checkpoint);

// Throws ParseError (io/parse_error.hpp) for a file that is not a molten
// checkpoint, was written by another format version, is truncated or fails
// its checksum; FileError when it cannot be opened.
Checkpoint read_checkpoint(const std::filesystem::path& path);

// Checks, before a resume, that the checkpoint read from `file` fits the scene
// and holds nothing a run cannot have; `built` is the scene's freshly built
// particles. Every message names the file and, for one particle, its id and field.
// Throws std::invalid_argument where the checkpoint does not fit the scene
// (another scene or dt, particle count, ids, optional columns, material
// index beyond the scene's materials, heat-ledger entries), and ParseError
// where its content is impossible in any run (a non-finite value, mass or
// specific heat <= 0, negative conductivity or material index, an id twice,
// negative step or build count).
void validate_against(const Checkpoint& checkpoint, const scene::Scene& scene, const ParticleStore& built,
                      const std::filesystem::path& file);

// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) of the bytes.
std::uint32_t crc32(const void* data, std::size_t size);

}  // namespace molten::io
