// Fuzz target: the LAMMPS data reader (atom_style atomic), periodic and open boxes.
#include <array>
#include <cstdint>

#include "fuzz_input.hpp"
#include "io/lammps_data.hpp"
#include "io/parse_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // The first byte picks the boundary conditions, so both code paths are fuzzed.
  if (size == 0) return 0;
  const std::array<bool, 3> periodic{(data[0] & 1) != 0, (data[0] & 2) != 0, (data[0] & 4) != 0};
  try {
    molten::io::read_lammps_data(molten::fuzz::as_file(data + 1, size - 1, ".data"), periodic);
  } catch (const molten::io::ParseError&) {
  } catch (const molten::io::FileError&) {
  }
  return 0;
}
