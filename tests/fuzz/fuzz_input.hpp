#pragma once
// What every fuzz target shares: the file readers take a path, so each input
// is written to one scratch file per process (in /dev/shm where there is one:
// no disk traffic per execution), and the documented errors are caught. Any
// other exception escapes to libFuzzer, which reports it as a finding: a
// reader must refuse bad input with ParseError, FileError or SceneError only.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace molten::fuzz {

// Removed when the process exits, so replays and fuzz runs leave nothing behind.
struct ScratchFile {
  std::filesystem::path path;
  ~ScratchFile() {
    std::error_code ignored;
    std::filesystem::remove(path, ignored);
  }
};

inline const std::filesystem::path& scratch_file(const char* extension) {
  static const ScratchFile file{[extension] {
    const std::filesystem::path dir = std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : "/tmp";
    return dir / ("molten-fuzz-" + std::to_string(::getpid()) + extension);
  }()};
  return file.path;
}

// The input as the file the reader will open.
inline const std::filesystem::path& as_file(const std::uint8_t* data, std::size_t size, const char* extension) {
  const std::filesystem::path& path = scratch_file(extension);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) {
    std::perror(path.c_str());
    std::abort();  // a harness fault, not a finding in the reader
  }
  return path;
}

}  // namespace molten::fuzz
