// The renderer of the batch renderer (render.cpp): each method's Monte Carlo estimate of every
// pixel's irradiance, tile by tile.
//
// Defensive sampling: f+ is zero where the truncated product is negative, which can happen
// where the true integrand is not (the truncation rings), and there a method drawing f+ alone
// would never sample and its estimate would be biased. So every SH method draws each sample
// uniformly with probability --defensive (default 0.1), else from its density, and divides by
// the mixture pdf a / 4 pi + (1 - a) p(w), as a renderer mixes light and BSDF sampling.
//
// Threads: tiles of 16 x 16 pixels in parallel (oneTBB). The engine's tiles take partitions of
// one stream (tile t of T: partition t of T), so no two tiles draw the same stored sample and
// the pixels' estimates stay independent; the tabulated peer's tiles take the tile index as
// their stream. Each pixel's uniform draws come from a counter generator keyed by the pixel,
// so images do not depend on the thread count. All samplers share one baked set.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "render/frame.h"
#include "render/scene.h"
#include "shs/rng.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs::render {

inline constexpr int kTile = 16;  // tile width and height in pixels

// The engine in mixture mode with its signed lobes (kMixture), its tent (kTent) or whichever
// Proposal::kAuto picks per pixel for its spp (kAuto), in exact mode; the grid peers tabulated
// (CDF inversion), alias (the same grid, one alias table) and bilinear (Mitsuba's continuous
// Marginal2D on the tent's nodes).
enum class Method : uint8_t {
  kUniform,
  kMixture,
  kExact,
  kTent,
  kTabulated,
  kAlias,
  kBilinear,
  kAuto
};
inline constexpr std::array<Method, 8> kMethods = {
    Method::kUniform,   Method::kMixture, Method::kExact,    Method::kTent,
    Method::kTabulated, Method::kAlias,   Method::kBilinear, Method::kAuto};

const char* MethodName(Method method);
// Every method's name, in kMethods' order (render --methods).
std::vector<std::string> MethodNames();

// A uniform direction on the sphere from the next two draws of `rng`. (Its sine and cosine in
// float measured no faster here, and the tent's renders 1.7x slower; the cause was not found.)
inline Vector3d UniformDirection(CounterRng& rng) {
  const double z = 1 - 2 * UnitDouble(rng.Next()),
               phi = 2 * std::numbers::pi * UnitDouble(rng.Next());
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// Seconds on the steady clock since `start`.
inline double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Renders the sphere's irradiance by one method, in tiles of kTile x kTile pixels.
class Renderer {
 public:
  // `seed`: the samplers' (the engine's stream id, the pixels' uniform draws).
  Renderer(const Environment& environment, const LobeProduct& product,
           std::shared_ptr<const SequenceSet> set, int degree, int size, double defensive,
           uint64_t seed);

  int tiles() const { return tiles_x_ * tiles_x_; }
  // The renderer's own work, timed on one thread at construction: a pixel's density
  // coefficients (the product at its normal), and a sample's radiance lookup and estimate.
  // engine_auto tells Proposal::kAuto their sum for the pixel's samples (caller_ns).
  double vector_ns() const { return vector_ns_; }
  double sample_ns() const { return sample_ns_; }

  // The tiles with keep(tile) true at `spp` samples per pixel (the others left black), timed,
  // with the samplers' counters summed and the busiest tile's pool turns.
  Frame Render(Method method, int spp, const std::function<bool(int)>& keep) const;

 private:
  class Proposal;  // a tile's density and sampler (renderer.cpp)
  struct Scratch;  // a tile's buffers for one pixel's samples
  struct TileCounters {
    SamplerCounters counters;
    double turns = 0;
    uint64_t tents = 0, densities = 0;
  };

  TileCounters RenderTile(Method method, int spp, int tile, Frame& frame) const;
  void RenderPixel(Proposal* proposal, int spp, int px, int py, Scratch& scratch,
                   Frame& frame) const;

  const Environment& environment_;
  const LobeProduct& product_;
  std::shared_ptr<const SequenceSet> set_;
  int degree_, size_, tiles_x_;
  double defensive_;
  uint64_t seed_;
  double vector_ns_ = 0, sample_ns_ = 0;
};

}  // namespace shs::render
