#pragma once
// Image files through OpenImageIO: PNG (8-bit), EXR (half float), JPEG, chosen by extension.
// Every write goes to a temporary name in the same directory (".NAME.tmp.EXT", the real
// extension last so OpenImageIO picks the format) and is renamed when complete.

#include <string>

#include "render/image.h"

namespace render {

struct ImageWriteOptions {
  int png_compression = 6;  // zlib level 0..9 (1 is several times faster than 6, files ~20% larger)
  int jpeg_quality = 92;    // 1..100
};

// Writes `image` to `path` (.png, .exr, .jpg / .jpeg). EXR holds linear values (the 8-bit
// display values decoded with gamma 2.2, as the renderer encodes them), as half floats, no alpha
// when the image is opaque. Throws std::invalid_argument for an unknown extension and
// std::runtime_error when the file cannot be written (no partial file is left).
void write_image(const Image& image, const std::string& path, const ImageWriteOptions& options = {});

// Reads any image OpenImageIO reads into 8-bit RGBA (grey is replicated, missing alpha is 255).
// Throws rig::InputError naming the file when it cannot be read.
Image read_image(const std::string& path);

// ".NAME.tmp.EXT" beside `path`: where writers put a file before renaming it to `path`.
std::string temporary_path(const std::string& path);

// Renames `from` to `to` (same directory), throwing std::runtime_error naming both on failure.
void commit_file(const std::string& from, const std::string& to);

}  // namespace render
