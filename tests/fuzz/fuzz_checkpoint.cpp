// Fuzz target: the checkpoint reader (binary, versioned, CRC-32 checked).
#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_input.hpp"
#include "io/checkpoint.hpp"
#include "io/parse_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Nearly every mutation of the payload would fail the checksum and never
  // reach the payload's parser, so the payload size (offset 16) and CRC
  // (offset 24) of the header are set to match what follows; magic, version and
  // byte order stay as fuzzed. test_checkpoint covers the size and CRC checks.
  constexpr std::size_t kHeader = 28;
  std::vector<std::uint8_t> bytes(data, data + size);
  if (size >= kHeader) {
    const std::uint64_t payload = size - kHeader;
    const std::uint32_t crc = molten::io::crc32(bytes.data() + kHeader, payload);
    std::memcpy(bytes.data() + 16, &payload, sizeof payload);
    std::memcpy(bytes.data() + 24, &crc, sizeof crc);
  }
  try {
    molten::io::read_checkpoint(molten::fuzz::as_file(bytes.data(), bytes.size(), ".ckpt"));
  } catch (const molten::io::ParseError&) {
  } catch (const molten::io::FileError&) {
  }
  return 0;
}
