#include "render/renderer.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "parallel.h"
#include "peers/method.h"
#include "shs/density.h"
#include "shs/rng.h"

namespace shs::render {
namespace {

constexpr double kPi = std::numbers::pi;

// A drawn sample's direction, normalized in double.
Vector3d UnitDirection(const DirectionSample<float>& d) {
  const double inv = 1 / std::sqrt(double{d.x} * d.x + double{d.y} * d.y + double{d.z} * d.z);
  return {d.x * inv, d.y * inv, d.z * inv};
}

// One pixel's sums of estimates: RGB, and the luminance and its square.
struct PixelSums {
  double rgb[3] = {0, 0, 0};
  double y = 0, y2 = 0;
};

// Adds the estimate of direction w at normal n: the radiance times the clamped cosine over the
// defensive mixture's pdf alpha / 4 pi + (1 - alpha) p, p the density's pdf at w.
void AddEstimate(const Environment& environment, const Vector3d& n, const Vector3d& w, double alpha,
                 double p, PixelSums& sums) {
  const double cosine = n.x * w.x + n.y * w.y + n.z * w.z;
  if (cosine <= 0) return;
  const double weight = cosine / (alpha / (4 * kPi) + (1 - alpha) * p);
  const std::array<double, 3> radiance = environment.Radiance(w);
  double value[3];
  for (int k = 0; k < 3; ++k) {
    value[k] = radiance[k] * weight;
    sums.rgb[k] += value[k];
  }
  const double y = Luminance(value);
  sums.y += y;
  sums.y2 += y * y;
}

}  // namespace

const char* MethodName(Method method) {
  switch (method) {
    case Method::kUniform:
      return "uniform";
    case Method::kMixture:
      return "engine_mixture";
    case Method::kExact:
      return "engine_exact";
    case Method::kTent:
      return "engine_tent";
    case Method::kTabulated:
      return "tabulated";
    case Method::kAlias:
      return "alias";
    case Method::kBilinear:
      return "bilinear";
    case Method::kAuto:
      return "engine_auto";
  }
  return "?";
}

std::vector<std::string> MethodNames() {
  std::vector<std::string> names;
  names.reserve(kMethods.size());
  for (Method method : kMethods) names.emplace_back(MethodName(method));
  return names;
}

// One tile's proposal: the engine (a Density per pixel over the shared set, a Sampler per
// tile) or a grid peer. Uniform needs none.
class Renderer::Proposal {
 public:
  // vector_ns + spp sample_ns: the renderer's own cost of a pixel of spp samples, for kAuto.
  Proposal(Method method, const std::shared_ptr<const SequenceSet>& set, int degree,
           uint64_t stream, uint64_t engine_stream, StreamPartition partition, double vector_ns,
           double sample_ns)
      : set_(set), vector_ns_(vector_ns), sample_ns_(sample_ns) {
    if (method == Method::kTabulated || method == Method::kAlias || method == Method::kBilinear) {
      peers::MethodOptions o;
      o.degree = degree;
      o.stream = stream;
      peer_ = peers::MakeMethod(MethodName(method), o);
    } else {
      mode_ = method == Method::kExact ? SampleMode::kExact : SampleMode::kMixture;
      proposal_ = method == Method::kTent   ? shs::Proposal::kTent
                  : method == Method::kAuto ? shs::Proposal::kAuto
                                            : shs::Proposal::kLobes;
      SamplerOptions options;
      options.partition = partition;
      sampler_.emplace(set, engine_stream, options);
    }
  }

  // `spp`: the pixel's samples, each of which needs the density's pdf (kAuto weighs them).
  void SetCoefficients(std::span<const double> c, int spp) {
    if (peer_) {
      peer_->SetCoefficients(c);
      return;
    }
    density_.reset();
    density_.emplace(
        set_, c,
        DensityOptions{mode_, 0.0, proposal_, static_cast<double>(spp), 0,
                       proposal_ == shs::Proposal::kAuto ? vector_ns_ + spp * sample_ns_ : 0.0});
    tents_ += density_->proposal() == shs::Proposal::kTent;
    ++densities_;
  }
  void Sample(std::span<DirectionSample<float>> out) {
    if (peer_) {
      peer_->Sample(out);
    } else {
      sampler_->Sample<float>(*density_, out);
    }
  }
  double PDF(const Vector3d& w) const { return peer_ ? peer_->PDF(w) : density_->PDF(w); }
  SamplerCounters counters() const { return sampler_ ? sampler_->counters() : SamplerCounters{}; }
  double turns() const { return sampler_ ? sampler_->BusiestPool().turns() : 0.0; }
  uint64_t tents() const { return tents_; }
  uint64_t densities() const { return densities_; }

 private:
  std::shared_ptr<const SequenceSet> set_;
  double vector_ns_, sample_ns_;
  SampleMode mode_ = SampleMode::kMixture;
  shs::Proposal proposal_ = shs::Proposal::kLobes;
  std::optional<Sampler> sampler_;
  std::optional<Density> density_;
  uint64_t tents_ = 0, densities_ = 0;  // pixel densities built, and those on the tent
  std::unique_ptr<peers::Method> peer_;
};

// The pixel's density coefficients (and K_n's, the product's scratch), its drawn samples, and
// which of its samples are uniform.
struct Renderer::Scratch {
  std::vector<double> c, kernel;
  std::vector<DirectionSample<float>> drawn;
  std::vector<bool> uniform;
};

Renderer::Renderer(const Environment& environment, const LobeProduct& product,
                   std::shared_ptr<const SequenceSet> set, int degree, int size, double defensive,
                   uint64_t seed)
    : environment_(environment),
      product_(product),
      set_(std::move(set)),
      degree_(degree),
      size_(size),
      tiles_x_((size + kTile - 1) / kTile),
      defensive_(defensive),
      seed_(seed) {
  // Medians would be steadier; the decision needs the order of magnitude.
  constexpr int kVectors = 64, kSamples = 4096;
  std::vector<double> scratch(product_.count()), c(product_.count());
  CounterRng rng(99, 0);
  auto start = std::chrono::steady_clock::now();
  for (int k = 0; k < kVectors; ++k) product_.Coefficients(UniformDirection(rng), scratch, c);
  vector_ns_ = 1e9 * Seconds(start) / kVectors;
  PixelSums sums;
  const Vector3d n{0, 0, 1};
  start = std::chrono::steady_clock::now();
  for (int k = 0; k < kSamples; ++k) {
    AddEstimate(environment_, n, UniformDirection(rng), 0.1, 1, sums);
  }
  sample_ns_ = 1e9 * Seconds(start) / kSamples;
  volatile double sink = sums.y;  // the lookups must not be optimized away
  (void)sink;
}

Frame Renderer::Render(Method method, int spp, const std::function<bool(int)>& keep) const {
  Frame frame;
  const size_t pixels = static_cast<size_t>(size_) * size_;
  frame.rgb.assign(3 * pixels, 0.0);
  frame.variance.assign(pixels, 0.0);
  std::vector<TileCounters> counters(tiles());
  const auto start = std::chrono::steady_clock::now();
  detail::ParallelFor(0, tiles(), [&](int tile) {
    if (keep(tile)) counters[tile] = RenderTile(method, spp, tile, frame);
  });
  frame.seconds = Seconds(start);
  uint64_t tents = 0, densities = 0;
  for (const TileCounters& c : counters) {
    frame.counters += c.counters;
    frame.turns = std::max(frame.turns, c.turns);
    tents += c.tents;
    densities += c.densities;
  }
  frame.tent_share =
      densities > 0 ? static_cast<double>(tents) / static_cast<double>(densities) : 0;
  return frame;
}

Renderer::TileCounters Renderer::RenderTile(Method method, int spp, int tile, Frame& frame) const {
  std::optional<Proposal> proposal;
  if (method != Method::kUniform) {
    proposal.emplace(method, set_, degree_, seed_ * tiles() + tile + 1, seed_,
                     StreamPartition{static_cast<uint32_t>(tile), static_cast<uint32_t>(tiles())},
                     vector_ns_, sample_ns_);
  }
  Scratch scratch{std::vector<double>(product_.count()), std::vector<double>(product_.count()),
                  std::vector<DirectionSample<float>>(spp), std::vector<bool>(spp)};
  const int x0 = tile % tiles_x_ * kTile, y0 = tile / tiles_x_ * kTile;
  for (int py = y0; py < std::min(size_, y0 + kTile); ++py) {
    for (int px = x0; px < std::min(size_, x0 + kTile); ++px) {
      RenderPixel(proposal ? &*proposal : nullptr, spp, px, py, scratch, frame);
    }
  }
  if (!proposal) return {};
  return {proposal->counters(), proposal->turns(), proposal->tents(), proposal->densities()};
}

// Which samples are uniform comes from the pixel's own generator; the others are drawn from the
// pixel's density, whose pdf the uniform ones need too. Uniform alone (no proposal): alpha = 1.
void Renderer::RenderPixel(Proposal* proposal, int spp, int px, int py, Scratch& scratch,
                           Frame& frame) const {
  const std::optional<Vector3d> n = Normal(px, py, size_);
  if (!n) return;
  const double alpha = proposal ? defensive_ : 1.0;
  const size_t pixel = static_cast<size_t>(py) * size_ + px;
  CounterRng rng(7 + seed_, pixel);
  size_t from_density = 0;
  for (int i = 0; i < spp; ++i) {
    scratch.uniform[i] = UnitDouble(rng.Next()) < alpha;
    from_density += scratch.uniform[i] ? 0 : 1;
  }
  if (proposal) {
    product_.Coefficients(*n, scratch.kernel, scratch.c);
    proposal->SetCoefficients(scratch.c, spp);
    proposal->Sample(std::span(scratch.drawn).first(from_density));
  }
  PixelSums sums;
  size_t next = 0;
  for (int i = 0; i < spp; ++i) {
    Vector3d w;
    double p = 0;  // the density's pdf at w
    if (scratch.uniform[i]) {
      w = UniformDirection(rng);
      if (alpha < 1) p = proposal->PDF(w);
    } else {
      const DirectionSample<float>& d = scratch.drawn[next++];
      w = UnitDirection(d);
      p = d.pdf;
    }
    AddEstimate(environment_, *n, w, alpha, p, sums);
  }
  for (int k = 0; k < 3; ++k) frame.rgb[3 * pixel + k] = sums.rgb[k] / spp;
  const double mean = sums.y / spp;
  frame.variance[pixel] = spp > 1 ? (sums.y2 - spp * mean * mean) / (spp - 1) / spp : 0;
}

}  // namespace shs::render
