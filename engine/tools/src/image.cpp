#include "shs/image.h"

#include <OpenEXR/ImfArray.h>
#include <OpenEXR/ImfRgbaFile.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <fstream>
#include <iterator>
#include <vector>

#include "shs/error.h"
#include "shs/file.h"

namespace shs {
namespace {

[[noreturn]] void Fail(ErrorCode code, const std::string& path, const std::string& what) {
  throw Error(code, "image '" + path + "': " + what);
}

// Environment maps are at most 16K x 8K; a header claiming more is refused before anything
// is allocated for it (a hostile header must not make us allocate unbounded memory).
constexpr long kMaxPixels = long{1} << 27;

void CheckSize(const std::string& path, long width, long height) {
  if (width <= 0 || height <= 0 || width > kMaxPixels / height) {
    Fail(ErrorCode::kCorrupt, path,
         std::to_string(width) + " x " + std::to_string(height) +
             " pixels: not an image size this reader accepts (at most 2^27 pixels)");
  }
}

Image LoadExr(const std::string& path) {
  try {
    Imf::RgbaInputFile file(path.c_str());
    const Imath::Box2i window = file.dataWindow();
    const long width = static_cast<long>(window.max.x) - window.min.x + 1;
    const long height = static_cast<long>(window.max.y) - window.min.y + 1;
    CheckSize(path, width, height);
    if ((file.channels() & Imf::WRITE_RGB) != Imf::WRITE_RGB) {
      Fail(ErrorCode::kUnsupported, path, "no R, G and B channels");
    }
    Imf::Array2D<Imf::Rgba> pixels(height, width);
    file.setFrameBuffer(&pixels[0][0] - window.min.x - window.min.y * width, 1,
                        static_cast<size_t>(width));
    file.readPixels(window.min.y, window.max.y);
    Image image;
    image.width = static_cast<int>(width);
    image.height = static_cast<int>(height);
    image.rgb.resize(3 * static_cast<size_t>(width) * height);
    float* out = image.rgb.data();
    for (long y = 0; y < height; ++y) {
      for (long x = 0; x < width; ++x) {
        const Imf::Rgba& p = pixels[y][x];
        *out++ = p.r;
        *out++ = p.g;
        *out++ = p.b;
      }
    }
    return image;
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {  // OpenEXR's Iex exceptions: a damaged or foreign file
    Fail(ErrorCode::kCorrupt, path, e.what());
  }
}

// stb reads a truncated .hdr as if the missing bytes were zero; reading through callbacks
// that note a read attempted at the end turns that into an error.
struct HdrSource {
  std::vector<char> bytes;
  size_t at = 0;
  bool short_read = false;
};

Image LoadHdr(const std::string& path) {
  HdrSource source;
  {
    std::ifstream in(path, std::ios::binary);
    source.bytes.assign(std::istreambuf_iterator<char>(in), {});
    if (in.bad()) Fail(ErrorCode::kIo, path, "read failed");
  }
  // The resolution line follows the header's blank line: "-Y H +X W" (the usual orientation;
  // stb reads only that one).
  const std::string text(source.bytes.begin(), source.bytes.end());
  const size_t blank = text.find("\n\n");
  long width = 0, height = 0;
  if (blank == std::string::npos ||
      std::sscanf(text.c_str() + blank + 2, "-Y %ld +X %ld", &height, &width) != 2) {
    Fail(ErrorCode::kCorrupt, path, "no '-Y H +X W' resolution line after the header");
  }
  CheckSize(path, width, height);
  stbi_io_callbacks callbacks;
  callbacks.read = [](void* user, char* data, int size) {
    auto* s = static_cast<HdrSource*>(user);
    if (s->at >= s->bytes.size() && size > 0) {
      // Asked again with nothing left: truncated. stb's run-length decoder spins on zeros,
      // so feed it bytes that end its rows (flat 0xFF pixels), and fail afterwards.
      s->short_read = true;
      std::memset(data, 0xFF, static_cast<size_t>(size));
      return size;
    }
    const size_t n = std::min(static_cast<size_t>(std::max(size, 0)), s->bytes.size() - s->at);
    std::memcpy(data, s->bytes.data() + s->at, n);
    s->at += n;  // a short read here is stb's read-ahead meeting the end: normal
    return static_cast<int>(n);
  };
  callbacks.skip = [](void* user, int n) {
    auto* s = static_cast<HdrSource*>(user);
    s->at = std::min(s->bytes.size(), s->at + static_cast<size_t>(std::max(n, 0)));
  };
  callbacks.eof = [](void* user) {
    const auto* s = static_cast<const HdrSource*>(user);
    return s->at >= s->bytes.size() && s->short_read ? 1 : 0;
  };
  int w = 0, h = 0, channels = 0;
  float* data = stbi_loadf_from_callbacks(&callbacks, &source, &w, &h, &channels, 3);
  if (!data) Fail(ErrorCode::kCorrupt, path, stbi_failure_reason());
  Image image;
  image.width = w;
  image.height = h;
  image.rgb.assign(data, data + 3 * static_cast<size_t>(w) * h);
  stbi_image_free(data);
  if (source.short_read) Fail(ErrorCode::kCorrupt, path, "truncated: the pixels end early");
  return image;
}

}  // namespace

Image LoadImage(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail(ErrorCode::kIo, path, std::string("cannot open: ") + std::strerror(errno));
  unsigned char magic[10] = {};
  in.read(reinterpret_cast<char*>(magic), sizeof magic);
  in.close();
  Image image;
  if (magic[0] == 0x76 && magic[1] == 0x2f && magic[2] == 0x31 && magic[3] == 0x01) {
    image = LoadExr(path);
  } else if (std::memcmp(magic, "#?RADIANCE", 10) == 0 || std::memcmp(magic, "#?RGBE", 6) == 0) {
    image = LoadHdr(path);
  } else {
    Fail(ErrorCode::kUnsupported, path, "not an OpenEXR or Radiance .hdr image");
  }
  for (size_t k = 0; k < image.rgb.size(); ++k) {
    if (!std::isfinite(image.rgb[k])) {
      const size_t pixel = k / 3;
      Fail(ErrorCode::kCorrupt, path,
           "pixel (" + std::to_string(pixel % image.width) + ", " +
               std::to_string(pixel / image.width) + ") is not finite");
    }
  }
  return image;
}

void SavePng(const std::string& path, int width, int height, std::span<const uint8_t> rgb) {
  if (width <= 0 || height <= 0 || rgb.size() != 3 * static_cast<size_t>(width) * height) {
    throw Error(ErrorCode::kInvalidArgument, "SavePng: " + std::to_string(rgb.size()) +
                                                 " bytes for " + std::to_string(width) + " x " +
                                                 std::to_string(height) + " RGB pixels");
  }
  struct Sink {
    AtomicFile file;
    std::string error;  // no exception may cross stb's C frames: kept here, thrown after
  } sink{AtomicFile(path), {}};
  const auto write = [](void* context, void* data, int size) {
    auto* s = static_cast<Sink*>(context);
    if (!s->error.empty()) return;
    try {
      s->file.Write(data, static_cast<size_t>(size));
    } catch (const std::exception& e) {
      s->error = e.what();
    }
  };
  if (stbi_write_png_to_func(write, &sink, width, height, 3, rgb.data(), 3 * width) == 0) {
    throw Error(ErrorCode::kIo, "SavePng: cannot encode '" + path + "'");
  }
  if (!sink.error.empty()) throw Error(ErrorCode::kIo, sink.error);
  sink.file.Commit();
}

}  // namespace shs
