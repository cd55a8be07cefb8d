#include "render/frame.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "render/scene.h"
#include "shs/image.h"

namespace shs::render {

Errors Compare(const Frame& frame, const std::vector<double>& reference, int size) {
  double squared = 0, total = 0, difference = 0, luminance = 0, variance = 0;
  size_t count = 0;
  for (int py = 0; py < size; ++py) {
    for (int px = 0; px < size; ++px) {
      if (!Normal(px, py, size)) continue;
      const size_t k = static_cast<size_t>(py) * size + px;
      for (int c = 0; c < 3; ++c) {
        const double d = frame.rgb[3 * k + c] - reference[3 * k + c];
        squared += d * d;
        total += reference[3 * k + c];
      }
      difference += Luminance(&frame.rgb[3 * k]) - Luminance(&reference[3 * k]);
      luminance += Luminance(&reference[3 * k]);
      variance += frame.variance[k];
      ++count;
    }
  }
  Errors e;
  e.rmse = std::sqrt(squared / (3.0 * count)) / (total / (3.0 * count));
  e.bias = difference / luminance;
  e.bias_z = variance > 0 ? difference / std::sqrt(variance) : 0;
  return e;
}

// Tonemapped sRGB: exposure scales the reference's 99th-percentile luminance to 0.9.
void SaveFrame(const std::string& path, const std::vector<double>& rgb, int size, double exposure) {
  std::vector<uint8_t> bytes(rgb.size());
  for (size_t k = 0; k < rgb.size(); ++k) {
    const double v = std::clamp(rgb[k] * exposure, 0.0, 1.0);
    const double s = v <= 0.0031308 ? 12.92 * v : 1.055 * std::pow(v, 1 / 2.4) - 0.055;
    bytes[k] = static_cast<uint8_t>(std::lround(s * 255));
  }
  SavePng(path, size, size, bytes);
}

}  // namespace shs::render
