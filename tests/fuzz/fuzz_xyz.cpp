// Fuzz target: the extended XYZ reader.
#include <cstdint>

#include "fuzz_input.hpp"
#include "io/parse_error.hpp"
#include "io/xyz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    molten::io::read_xyz(molten::fuzz::as_file(data, size, ".xyz"));
  } catch (const molten::io::ParseError&) {
  } catch (const molten::io::FileError&) {
  }
  return 0;
}
