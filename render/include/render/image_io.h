#pragma once
// Image files through OpenImageIO: PNG (8-bit), EXR (half float), JPEG, chosen by extension.
// Every write goes through rigmap's atomic writer (<base/atomic_file.h>): a unique temporary
// name in the same directory, the real extension last so OpenImageIO picks the format, renamed
// when complete.

#include <string>

#include "render/image.h"

namespace render {

struct ImageWriteOptions {
  int png_compression = 6;  // zlib level 0..9 (1 is several times faster than 6, files ~20% larger)
  int jpeg_quality = 92;    // 1..100
};

// Writes `image` to `path` (.png, .exr, .jpg / .jpeg). EXR holds linear values (the 8-bit
// display values decoded with gamma 2.2, as the renderer encodes them), as half floats, no alpha
// when the image is opaque. Throws rigmap::InputError for an unknown extension and
// rigmap::StageError when the file cannot be written (no partial file is left).
void write_image(const Image& image, const std::string& path,
                 const ImageWriteOptions& options = {});

// Reads any image OpenImageIO reads into 8-bit RGBA (grey is replicated, missing alpha is 255).
// Throws rig::InputError naming the file when it cannot be read.
Image read_image(const std::string& path);

// The width and height in an image file's header, without decoding its pixels. Throws
// rigmap::InputError naming the file when it cannot be opened as an image.
void read_image_size(const std::string& path, int& width, int& height);

}  // namespace render
