#include "io/vtk.hpp"

#include <utility>

#include <fmt/format.h>

#include "io/atomic_file.hpp"

namespace molten::io {
namespace {

// Output is built in memory and handed to the stream in blocks of about this size.
constexpr std::size_t kFlushBytes = 1 << 16;

template <class... Args>
void put(fmt::memory_buffer& buf, fmt::format_string<Args...> format, Args&&... args) {
  fmt::format_to(fmt::appender(buf), format, std::forward<Args>(args)...);
}

// Appends one line per particle, flushing full blocks to `out`.
template <class Line>
void each_particle(std::ostream& out, fmt::memory_buffer& buf, std::size_t n, Line&& line) {
  for (std::size_t i = 0; i < n; ++i) {
    line(i);
    if (buf.size() > kFlushBytes) {
      out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
      buf.clear();
    }
  }
}

}  // namespace

void write_vtk(const std::filesystem::path& path, const FrameView& frame) {
  write_atomically(path, [&frame](std::ostream& out) {
    const ParticleStore& s = frame.store;
    const std::size_t n = s.size();
    fmt::memory_buffer buf;

    put(buf, "# vtk DataFile Version 3.0\n");
    put(buf, "molten step {} time {}\n", frame.step, frame.time);
    put(buf, "ASCII\nDATASET POLYDATA\n");
    put(buf, "FIELD FieldData 2\nTIME 1 1 double\n{}\nCYCLE 1 1 vtktypeint64\n{}\n", frame.time, frame.step);

    put(buf, "POINTS {} double\n", n);
    each_particle(out, buf, n, [&](std::size_t i) { put(buf, "{} {} {}\n", s.x[i], s.y[i], s.z[i]); });
    put(buf, "VERTICES {} {}\n", n, 2 * n);
    each_particle(out, buf, n, [&](std::size_t i) { put(buf, "1 {}\n", i); });

    // The first SCALARS block becomes the active scalars, the ones a viewer colours by.
    put(buf, "POINT_DATA {}\n", n);
    put(buf, "SCALARS temperature double 1\nLOOKUP_TABLE default\n");
    each_particle(out, buf, n, [&](std::size_t i) { put(buf, "{}\n", frame.temperature(i)); });
    put(buf, "SCALARS psi double 1\nLOOKUP_TABLE default\n");
    each_particle(out, buf, n, [&](std::size_t i) { put(buf, "{}\n", s.psi[i]); });
    put(buf, "SCALARS id vtktypeint64 1\nLOOKUP_TABLE default\n");
    each_particle(out, buf, n, [&](std::size_t i) { put(buf, "{}\n", s.id[i]); });
    put(buf, "VECTORS velocity double\n");
    each_particle(out, buf, n, [&](std::size_t i) { put(buf, "{} {} {}\n", s.vx[i], s.vy[i], s.vz[i]); });
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

}  // namespace molten::io
