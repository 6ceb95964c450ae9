#include "render/png_writer.hpp"

#include <png.h>

#include <csetjmp>
#include <cstring>
#include <exception>
#include <new>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/atomic_file.hpp"

namespace molten::render {
namespace {

// What libpng's callbacks share with the caller. libpng reports errors by
// longjmp, which must not cross C++ frames with live objects, so the
// callbacks record what went wrong here and the caller rethrows it.
struct Sink {
  std::ostream* out = nullptr;
  std::exception_ptr stream_failure;
  char message[256] = {};
};

Sink& sink_of(png_structp png) { return *static_cast<Sink*>(png_get_io_ptr(png)); }

void write_bytes(png_structp png, png_bytep data, png_size_t length) {
  Sink& sink = sink_of(png);
  bool failed = false;
  try {
    sink.out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
  } catch (...) {
    sink.stream_failure = std::current_exception();
    failed = true;
  }
  // Outside the handler: png_error longjmps and must not leave a catch block.
  if (failed) png_error(png, "the output stream failed");
}

void flush_bytes(png_structp png) { sink_of(png).out->flush(); }

[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  Sink& sink = *static_cast<Sink*>(png_get_error_ptr(png));
  std::strncpy(sink.message, message, sizeof(sink.message) - 1);
  png_longjmp(png, 1);
}

// Warnings (e.g. about ancillary chunks) do not affect the pixels written.
void on_warning(png_structp, png_const_charp) {}

// The libpng calls between setjmp and a possible longjmp. Nothing here has a
// destructor, so the jump back skips no cleanup; returns false on a libpng error.
bool encode(png_structp png, png_infop info, const Image& image, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, png_get_error_ptr(png), write_bytes, flush_bytes);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}

// Owns libpng's write and info structures.
class PngWriter {
 public:
  explicit PngWriter(Sink& sink)
      : png_(png_create_write_struct(PNG_LIBPNG_VER_STRING, &sink, on_error, on_warning)),
        info_(png_ ? png_create_info_struct(png_) : nullptr) {
    if (!info_) {
      png_destroy_write_struct(&png_, nullptr);
      throw std::bad_alloc();
    }
  }
  PngWriter(const PngWriter&) = delete;
  PngWriter& operator=(const PngWriter&) = delete;
  ~PngWriter() { png_destroy_write_struct(&png_, &info_); }

  [[nodiscard]] png_structp png() const { return png_; }
  [[nodiscard]] png_infop info() const { return info_; }

 private:
  png_structp png_;
  png_infop info_;
};

}  // namespace

void write_png(const std::filesystem::path& path, const Image& image) {
  if (image.width < 1 || image.height < 1) throw std::invalid_argument("write_png: the image is empty");
  if (image.rgb.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) * 3)
    throw std::invalid_argument("write_png: the pixel buffer does not hold width x height RGB pixels");

  // libpng's row pointers are non-const but png_write_image only reads through them.
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) rows[y] = const_cast<png_bytep>(image.rgb.data() + image.offset(0, y));

  io::write_atomically(path, [&](std::ostream& out) {
    Sink sink;
    sink.out = &out;
    const PngWriter writer(sink);
    if (encode(writer.png(), writer.info(), image, rows.data())) return;
    if (sink.stream_failure) std::rethrow_exception(sink.stream_failure);
    throw io::FileError("writing " + path.string() + " failed: libpng: " + sink.message);
  });
}

}  // namespace molten::render
