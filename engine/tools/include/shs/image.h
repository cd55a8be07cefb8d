// Images in and out: high-dynamic-range environment maps (OpenEXR, Radiance .hdr) and 8-bit
// PNG pictures, through their libraries (OpenEXR; stb_image / stb_image_write).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "shs/export.h"

namespace shs {

// Linear RGB floats, 3 per pixel, row-major, row 0 at the top.
struct SHS_API Image {
  int width = 0, height = 0;
  std::vector<float> rgb;

  const float* Pixel(int x, int y) const { return &rgb[3 * (static_cast<size_t>(y) * width + x)]; }
};

// Reads .exr (any compression OpenEXR reads, DWAB included; its RGB channels) or .hdr, by the
// file's first bytes, not its name. Throws shs::Error: kIo if it cannot be read, kUnsupported
// for another format, kCorrupt for a damaged file or a non-finite pixel.
SHS_API Image LoadImage(const std::string& path);

// Writes 8-bit RGB (3 bytes per pixel, row 0 at the top) as PNG, atomically (shs::AtomicFile).
SHS_API void SavePng(const std::string& path, int width, int height, std::span<const uint8_t> rgb);

}  // namespace shs
