#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace molten::io {
namespace {

std::string reason() { return std::strerror(errno); }

void fsync_path(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

void write_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  // Built by appending: GCC 12 warns falsely (-Wrestrict, bug 105329) on "." + string.
  // Unique per process and per call, so concurrent writers never share a temporary.
  static std::atomic<unsigned> serial{0};
  std::string name(".");
  name.append(path.filename().string()).append(".tmp.").append(std::to_string(::getpid()));
  name.append(".").append(std::to_string(serial.fetch_add(1)));
  const std::filesystem::path temp = folder / name;
  try {
    {
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out) throw FileError("cannot write " + path.string() + ": " + reason());
      out.exceptions(std::ios::badbit | std::ios::failbit);
      write(out);
      out.flush();
    }
    fsync_path(temp, O_RDONLY);
    std::error_code ec;
    std::filesystem::rename(temp, path, ec);
    if (ec) throw FileError("cannot rename " + temp.string() + " to " + path.string() + ": " + ec.message());
    fsync_path(folder, O_RDONLY | O_DIRECTORY);
  } catch (const std::ios_base::failure&) {
    const std::string why = reason();
    std::filesystem::remove(temp);
    throw FileError("writing " + path.string() + " failed: " + why);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temp, ignored);
    throw;
  }
}

}  // namespace molten::io
