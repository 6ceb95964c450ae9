#pragma once
// Writing a file so that readers only ever see the old or the complete new
// content: write a temporary file beside it, flush it to disk, rename it over
// the target. A crash or a full disk leaves the previous file intact and no
// partial file under the target's name.

#include <filesystem>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>

namespace molten::io {

class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Calls write(stream) on a temporary file in the target's folder, then
// fsyncs and renames it to `path`. Throws FileError naming the path (and the
// system's reason) when the folder is missing or unwritable, the disk is full,
// or `write` throws; the temporary file is removed in every failure.
void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

}  // namespace molten::io
