#include "render/image_io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "base/atomic_file.h"
#include "base/error.h"
#include "rig/error.h"

namespace render {

namespace fs = std::filesystem;

namespace {

// A PNG whose chunks run past the end of the file (a truncated download, a frame cut short by a
// full disk) is refused here, naming the chunk, before libpng sees it: libpng reports it by a
// longjmp out of OpenImageIO's reader, which leaks (OIIO 2.4) and says only "Read error".
// Files that do not start with the PNG signature are left to OpenImageIO.
void check_png_chunks(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return;  // OpenImageIO reports it
  static const unsigned char kSignature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  unsigned char head[8];
  std::string problem;
  if (std::fread(head, 1, 8, f) == 8 && std::memcmp(head, kSignature, 8) == 0) {
    std::error_code error;
    const uint64_t size = fs::file_size(path, error);
    uint64_t at = 8;
    for (;;) {
      unsigned char chunk[8];
      if (at == size) {
        problem = "truncated PNG: the file ends at byte " + std::to_string(size) +
                  " before its IEND chunk";
        break;
      }
      if (std::fseek(f, static_cast<long>(at), SEEK_SET) != 0 || std::fread(chunk, 1, 8, f) != 8) {
        problem = "truncated PNG: a chunk header at byte " + std::to_string(at) +
                  " runs past the end of the file (" + std::to_string(size) + " bytes)";
        break;
      }
      const uint64_t length = (uint64_t{chunk[0]} << 24) | (uint64_t{chunk[1]} << 16) |
                              (uint64_t{chunk[2]} << 8) | uint64_t{chunk[3]};
      const std::string type(reinterpret_cast<const char*>(chunk + 4), 4);
      const uint64_t end = at + 12 + length;  // length, type, data, CRC
      if (end > size) {
        problem = "truncated PNG: chunk " + type + " at byte " + std::to_string(at) + " needs " +
                  std::to_string(end) + " bytes, the file has " + std::to_string(size);
        break;
      }
      if (type == "IEND") break;
      at = end;
    }
  }
  std::fclose(f);
  if (!problem.empty()) throw rig::InputError(path, "", problem);
}

std::string lower_extension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool is_opaque(const Image& image) {
  for (size_t i = 3; i < image.pixels.size(); i += 4) {
    if (image.pixels[i] != 255) return false;
  }
  return true;
}

}  // namespace

void write_image(const Image& image, const std::string& path, const ImageWriteOptions& options) {
  if (image.empty()) throw rigmap::InputError(path, "", "cannot write an image without pixels");
  const std::string ext = lower_extension(path);
  const bool exr = ext == ".exr";
  const bool jpeg = ext == ".jpg" || ext == ".jpeg";
  if (!exr && !jpeg && ext != ".png") {
    throw rig::InputError(path, 0, 0,
                          "cannot write: unknown image extension (expected .png, .exr, .jpg)");
  }
  rigmap::AtomicFile file(path, rigmap::AtomicFile::Writer::kExternal);
  const std::string& tmp = file.temporary_path();
  auto out = OIIO::ImageOutput::create(tmp);
  if (!out) {
    throw rigmap::StageError("cannot write '" + path + "': " + OIIO::geterror());
  }
  const int channels = (jpeg || is_opaque(image)) ? 3 : 4;
  OIIO::ImageSpec spec(image.width, image.height, channels,
                       exr ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::UINT8);
  if (ext == ".png") {
    spec.attribute("png:compressionLevel", std::clamp(options.png_compression, 0, 9));
  }
  if (jpeg) spec.attribute("CompressionQuality", std::clamp(options.jpeg_quality, 1, 100));
  if (exr) spec.attribute("compression", "zip");
  if (!out->open(tmp, spec)) {
    throw rigmap::StageError("cannot write '" + path + "': " + out->geterror());
  }
  bool ok = false;
  const OIIO::stride_t xstride = 4;  // bytes per source pixel (RGBA); channels beyond are skipped
  if (exr) {
    float lut[256];
    for (int i = 0; i < 256; ++i) lut[i] = std::pow(i / 255.0f, 2.2f);
    std::vector<float> row(static_cast<size_t>(image.width) * channels);
    ok = true;
    for (int y = 0; y < image.height && ok; ++y) {
      const uint8_t* p = image.pixel(0, y);
      for (int x = 0; x < image.width; ++x) {
        for (int c = 0; c < channels; ++c) {
          row[static_cast<size_t>(x) * channels + c] =
              c == 3 ? p[x * 4 + c] / 255.0f : lut[p[x * 4 + c]];
        }
      }
      ok = out->write_scanline(y, 0, OIIO::TypeDesc::FLOAT, row.data());
    }
  } else {
    ok = out->write_image(OIIO::TypeDesc::UINT8, image.pixels.data(), xstride);
  }
  const std::string error = ok ? "" : out->geterror();
  const bool closed = out->close();
  if (!ok || !closed) {
    throw rigmap::StageError("cannot write '" + path + "': " + (ok ? out->geterror() : error));
  }
  file.commit();
}

void read_image_size(const std::string& path, int& width, int& height) {
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw rig::InputError(path, "", "cannot read image: " + OIIO::geterror());
  width = in->spec().width;
  height = in->spec().height;
}

Image read_image(const std::string& path) {
  check_png_chunks(path);
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw rig::InputError(path, "", "cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width < 1 || spec.height < 1 || spec.nchannels < 1) {
    throw rig::InputError(path, "", "image has no pixels");
  }
  std::vector<uint8_t> data(static_cast<size_t>(spec.width) * spec.height * spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, data.data())) {
    throw rig::InputError(path, "", "cannot read image: " + in->geterror());
  }
  Image image;
  image.resize(spec.width, spec.height);
  const int nc = spec.nchannels;
  for (size_t i = 0, n = static_cast<size_t>(spec.width) * spec.height; i < n; ++i) {
    const uint8_t* s = data.data() + i * nc;
    uint8_t* d = image.pixels.data() + i * 4;
    if (nc >= 3) {
      d[0] = s[0];
      d[1] = s[1];
      d[2] = s[2];
    } else {
      d[0] = d[1] = d[2] = s[0];
    }
    d[3] = nc == 4 ? s[3] : (nc == 2 ? s[1] : 255);
  }
  return image;
}

}  // namespace render
