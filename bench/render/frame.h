// A rendered image of the batch renderer (render.cpp), its error against the reference, and
// its PNG.
#pragma once

#include <string>
#include <vector>

#include "shs/sampler.h"

namespace shs::render {

struct Frame {
  std::vector<double> rgb;       // irradiance per pixel, 0 off the sphere
  std::vector<double> variance;  // of the luminance estimate, per pixel
  double seconds = 0;
  SamplerCounters counters;
  double turns = 0;       // the busiest lobe's draws over its segment, in the busiest tile
  double tent_share = 0;  // of the engine's pixel densities, those that took the tent
};

// Error of a frame against the reference, over the sphere's pixels.
struct Errors {
  double rmse = 0;    // over RGB, relative to the reference's mean
  double bias = 0;    // mean luminance difference, relative to the reference's mean
  double bias_z = 0;  // the same in standard errors (from the per-pixel sample variances)
};

Errors Compare(const Frame& frame, const std::vector<double>& reference, int size);

// Tonemapped sRGB: exposure scales the reference's 99th-percentile luminance to 0.9.
void SaveFrame(const std::string& path, const std::vector<double>& rgb, int size, double exposure);

}  // namespace shs::render
