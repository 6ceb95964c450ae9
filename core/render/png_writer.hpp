#pragma once
// PNG output of a rendered image (8-bit RGB, libpng), written atomically.

#include <filesystem>

#include "image.hpp"

namespace molten::render {

// Writes the image through io::write_atomically: a reader sees the previous
// file or the complete new one, never a partial PNG. Throws io::FileError
// naming the path when the folder is missing or unwritable, the disk is full
// or libpng fails, and std::invalid_argument when the image is empty or its
// buffer does not hold width x height pixels.
void write_png(const std::filesystem::path& path, const Image& image);

}  // namespace molten::render
