// A batch renderer that shows what importance sampling an SH density buys: the irradiance of
// a white sphere under a real environment map, one Monte Carlo estimate per pixel, by uniform
// sphere sampling, the engine in mixture and exact modes, and the tabulate-and-invert peer,
// at equal sample counts and at equal time, against a deterministic reference.
//
//   render [--map FILE] [--degree L] [--size N] [--spp S] [--time-budget SECONDS]
//          [--threads T] [--out-dir DIR] [--quick] [--check]
//
// Per pixel with normal n the integrand is the map's true RGB radiance (nearest pixel) times
// max(0, n.w); the SH density of that pixel is only the proposal. Every estimator divides by
// the density its directions were drawn from, so each is unbiased for the true integral.
//
// The proposal of a pixel: the luminance map projected to degree 2L (M), times the clamped
// cosine about n truncated to degree L (K_n), projected to degree L. K_n is windowed (Lanczos
// sigma factors): its ringing would otherwise put negative lobes into the product, which f+
// clips and which make exact mode's Z+ slower (more sign changes to integrate between). The product
// is linear in K_n's coefficients, c = T k(n) with T_ij = integral M Y_i Y_j, so T is computed once
// by a product quadrature exact for the degree-4L integrand, and a pixel costs one basis evaluation
// at n and a (L+1)^2 square matrix-vector product (a few microseconds at L = 8), instead of a
// quadrature of the product per pixel. K_n's coefficients are those of the zonal kernel rotated to
// n: a_l 4 pi / (2l + 1) Y_lm(n) (the addition theorem).
//
// Defensive sampling: f+ is zero where the truncated product is negative, which can happen
// where the true integrand is not (the truncation rings), and there a method drawing f+ alone
// would never sample and its estimate would be biased. So every SH method draws each sample
// uniformly with probability --defensive (default 0.1), else from its density, and divides by
// the mixture pdf a / 4 pi + (1 - a) p(w), as a renderer mixes light and BSDF sampling.
//
// Reference: for each pixel, sum over map pixels p of L_p max(0, n . M_p), M_p = integral of
// w over p in closed form. Exact for the nearest-pixel map on every map pixel wholly above or
// below n's horizon; only those the horizon crosses are approximated (the full run checks it
// against an 8 x 8 supersampled sum).
//
// Threads: tiles of 16 x 16 pixels in parallel (oneTBB). The engine's tiles take partitions of
// one stream (tile t of T: partition t of T), so no two tiles draw the same stored sample and
// the pixels' estimates stay independent; the tabulated peer's tiles take the tile index as
// their stream. Each pixel's uniform draws come from a counter generator keyed by the pixel,
// so images do not depend on the thread count. All samplers share one baked set.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "json.h"
#include "parallel.h"
#include "peers/method.h"
#include "quadrature.h"
#include "render/frame.h"
#include "render/scene.h"
#include "render/tile_pools.h"
#include "shs/basis.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/file.h"
#include "shs/image.h"
#include "shs/project.h"
#include "shs/rng.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs::render {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kTile = 16;

struct Options {
  std::string map = "/usr/share/blender/datafiles/studiolights/world/forest.exr";
  int degree = 6;
  int size = 128;
  int spp = 32;
  double time_budget = 2;  // seconds per image
  double defensive = 0.1;
  int pool_bits = 0;       // > 0: 2^pool_bits candidates per lobe, else pools planned (below)
  double pool_spp = 4096;  // planned pools: every tile's share holds this many spp's draws
  int repeat = 3;          // timed renders per image; the median is reported
  int threads = 0;
  std::string out_dir = "bench/results/render";
  bool quick = false;
  bool check = false;
  bool equal_count_only = false;
  uint64_t seed = 0;
};

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

enum class Method : uint8_t { kUniform, kMixture, kExact, kTabulated };
constexpr std::array<Method, 4> kMethods = {Method::kUniform, Method::kMixture, Method::kExact,
                                            Method::kTabulated};

const char* MethodName(Method method) {
  switch (method) {
    case Method::kUniform:
      return "uniform";
    case Method::kMixture:
      return "engine_mixture";
    case Method::kExact:
      return "engine_exact";
    case Method::kTabulated:
      return "tabulated";
  }
  return "?";
}

// One tile's proposal: the engine (a Density per pixel over the shared set, a Sampler per
// tile) or the tabulated peer. Uniform needs none.
class Proposal {
 public:
  Proposal(Method method, const std::shared_ptr<const SequenceSet>& set, int degree,
           uint64_t stream, uint64_t engine_stream, StreamPartition partition)
      : set_(set) {
    if (method == Method::kTabulated) {
      peers::MethodOptions o;
      o.degree = degree;
      o.stream = stream;
      peer_ = peers::MakeMethod("tabulated", o);
    } else {
      mode_ = method == Method::kExact ? SampleMode::kExact : SampleMode::kMixture;
      SamplerOptions options;
      options.partition = partition;
      sampler_.emplace(set, engine_stream, options);
    }
  }

  void SetCoefficients(std::span<const double> c) {
    if (peer_) {
      peer_->SetCoefficients(c);
      return;
    }
    density_.reset();
    density_.emplace(set_, c, mode_);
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

 private:
  std::shared_ptr<const SequenceSet> set_;
  SampleMode mode_ = SampleMode::kMixture;
  std::optional<Sampler> sampler_;
  std::optional<Density> density_;
  std::unique_ptr<peers::Method> peer_;
};

struct TileCounters {
  SamplerCounters counters;
  double turns = 0;
};

// Renders the tiles with `keep(tile)` true at `spp` samples per pixel.
class Renderer {
 public:
  Renderer(const Environment& environment, const LobeProduct& product,
           std::shared_ptr<const SequenceSet> set, int degree, int size, double defensive,
           uint64_t seed)
      : environment_(environment),
        product_(product),
        set_(std::move(set)),
        degree_(degree),
        size_(size),
        tiles_x_((size + kTile - 1) / kTile),
        defensive_(defensive),
        seed_(seed) {}

  int tiles() const { return tiles_x_ * tiles_x_; }

  template <class Keep>
  Frame Render(Method method, int spp, const Keep& keep) const {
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
    for (const TileCounters& c : counters) {
      frame.counters += c.counters;
      frame.turns = std::max(frame.turns, c.turns);
    }
    return frame;
  }

 private:
  TileCounters RenderTile(Method method, int spp, int tile, Frame& frame) const {
    const double alpha = method == Method::kUniform ? 1.0 : defensive_;
    std::optional<Proposal> proposal;
    if (method != Method::kUniform) {
      proposal.emplace(
          method, set_, degree_, seed_ * tiles() + tile + 1, seed_,
          StreamPartition{static_cast<uint32_t>(tile), static_cast<uint32_t>(tiles())});
    }
    std::vector<double> c(product_.count()), kernel(product_.count());
    std::vector<DirectionSample<float>> drawn(spp);
    std::vector<bool> uniform(spp);
    const int x0 = tile % tiles_x_ * kTile, y0 = tile / tiles_x_ * kTile;
    for (int py = y0; py < std::min(size_, y0 + kTile); ++py) {
      for (int px = x0; px < std::min(size_, x0 + kTile); ++px) {
        const std::optional<Vector3d> n = Normal(px, py, size_);
        if (!n) continue;
        const size_t pixel = static_cast<size_t>(py) * size_ + px;
        CounterRng rng(7 + seed_, pixel);
        size_t from_density = 0;
        for (int i = 0; i < spp; ++i) {
          uniform[i] = UnitDouble(rng.Next()) < alpha;
          from_density += uniform[i] ? 0 : 1;
        }
        if (proposal) {  // its pdf is needed at the uniform samples too
          product_.Coefficients(*n, kernel, c);
          proposal->SetCoefficients(c);
          proposal->Sample(std::span(drawn).first(from_density));
        }
        double sum[3] = {0, 0, 0}, sum_y = 0, sum_y2 = 0;
        size_t next = 0;
        for (int i = 0; i < spp; ++i) {
          Vector3d w;
          double p = 0;  // the density's pdf at w
          if (uniform[i]) {
            const double z = 1 - 2 * UnitDouble(rng.Next()), phi = 2 * kPi * UnitDouble(rng.Next());
            const double s = std::sqrt(std::max(0.0, 1 - z * z));
            w = {s * std::cos(phi), s * std::sin(phi), z};
            if (alpha < 1) p = proposal->PDF(w);
          } else {
            const DirectionSample<float>& d = drawn[next++];
            const double len = std::sqrt(double{d.x} * d.x + double{d.y} * d.y + double{d.z} * d.z);
            w = {d.x / len, d.y / len, d.z / len};
            p = d.pdf;
          }
          const double cosine = n->x * w.x + n->y * w.y + n->z * w.z;
          if (cosine <= 0) continue;
          const double q = alpha / (4 * kPi) + (1 - alpha) * p;
          const std::array<double, 3> radiance = environment_.Radiance(w);
          double value[3];
          for (int k = 0; k < 3; ++k) {
            value[k] = radiance[k] * cosine / q;
            sum[k] += value[k];
          }
          const double y = Luminance(value);
          sum_y += y;
          sum_y2 += y * y;
        }
        for (int k = 0; k < 3; ++k) frame.rgb[3 * pixel + k] = sum[k] / spp;
        const double mean = sum_y / spp;
        frame.variance[pixel] = spp > 1 ? (sum_y2 - spp * mean * mean) / (spp - 1) / spp : 0;
      }
    }
    if (!proposal) return {};
    return {proposal->counters(), proposal->turns()};
  }

  const Environment& environment_;
  const LobeProduct& product_;
  std::shared_ptr<const SequenceSet> set_;
  int degree_, size_, tiles_x_;
  double defensive_;
  uint64_t seed_;  // the samplers': the engine's stream id, the pixels' uniform draws
};

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

struct Row {
  Method method;
  std::string comparison;
  int spp;
  double seconds;  // median of the timed renders
  Errors errors;
  SamplerCounters counters;
  double turns = 0;
};

int Run(const Options& o) {
  const Image image = LoadImage(o.map);
  const Environment environment(image);
  const int map_degree = 2 * o.degree;
  auto start = std::chrono::steady_clock::now();
  const std::vector<double> map =
      ProjectEquirect(Domain::kSphere, map_degree, image.width, image.height,
                      ImageChannel(image, Channel::kLuminance));
  const LobeProduct product(o.degree, map_degree, map);
  // The map's peak luminance over its mean (c_0 / sqrt(4 pi)): how sharp its lights are.
  const std::vector<float> luminance = ImageChannel(image, Channel::kLuminance);
  const double peak =
      *std::max_element(luminance.begin(), luminance.end()) / (map[0] / std::sqrt(4 * kPi));
  const double setup_seconds = Seconds(start);

  start = std::chrono::steady_clock::now();
  BakeOptions bake;
  if (o.pool_bits > 0) {
    bake.degree = o.degree;
    bake.candidates = uint64_t{1} << o.pool_bits;
  } else {
    // Tiles take partitions: each lobe holds its busiest tile's draws at pool_spp, per tile.
    bake = PlanTilePools(product, o.degree, o.size, kTile, o.pool_spp * (1 - o.defensive));
  }
  bake.seed = 1 + o.seed;  // independent renders draw from independent pools
  bake.threads = o.threads;
  const std::shared_ptr<const SequenceSet> set = SequenceSet::Bake(bake);
  const double bake_seconds = Seconds(start);

  // Reference, a row of pixels per task.
  const int size = o.size;
  std::vector<double> reference(3 * static_cast<size_t>(size) * size, 0.0);
  start = std::chrono::steady_clock::now();
  detail::ParallelFor(0, size, [&](int py) {
    std::vector<double> normals;
    std::vector<int> columns;
    for (int px = 0; px < size; ++px) {
      if (const std::optional<Vector3d> n = Normal(px, py, size)) {
        normals.insert(normals.end(), {n->x, n->y, n->z});
        columns.push_back(px);
      }
    }
    std::vector<double> rgb(normals.size());
    environment.Reference(normals, rgb);
    for (size_t j = 0; j < columns.size(); ++j) {
      const size_t k = static_cast<size_t>(py) * size + columns[j];
      for (int c = 0; c < 3; ++c) reference[3 * k + c] = rgb[3 * j + c];
    }
  });
  const double reference_seconds = Seconds(start);
  std::printf(
      "map %s (%d x %d, peak %.0f x mean), L = %d (map SH to %d); setup %.2f s, bake %.2f s, "
      "reference %.2f s\n",
      o.map.c_str(), image.width, image.height, peak, o.degree, map_degree, setup_seconds,
      bake_seconds, reference_seconds);

  // How far the reference is from an 8 x 8 supersampled pixel sum, at a few pixels.
  double reference_error = -1;
  if (!o.quick) {
    reference_error = 0;
    for (const auto& [px, py] : std::vector<std::pair<int, int>>{{size / 2, size / 2},
                                                                 {size / 4, size / 2},
                                                                 {size / 2, size / 5},
                                                                 {size / 3, size / 3}}) {
      const std::optional<Vector3d> n = Normal(px, py, size);
      const std::array<double, 3> fine = environment.Supersampled(*n, 8);
      const double* coarse = &reference[3 * (static_cast<size_t>(py) * size + px)];
      reference_error =
          std::max(reference_error,
                   std::abs(Luminance(coarse) - Luminance(fine.data())) / Luminance(fine.data()));
    }
    std::printf("reference against an 8 x 8 supersampled sum: %.2g relative at most\n",
                reference_error);
  }

  std::vector<double> lum;
  for (size_t k = 0; k < reference.size() / 3; ++k) {
    if (const double y = Luminance(&reference[3 * k]); y > 0) lum.push_back(y);
  }
  std::sort(lum.begin(), lum.end());
  const double exposure = 0.9 / lum[lum.size() * 99 / 100];
  std::filesystem::create_directories(o.out_dir);
  SaveFrame(o.out_dir + "/reference.png", reference, size, exposure);

  const Renderer renderer(environment, product, set, o.degree, size, o.defensive, o.seed);
  const auto all = [](int) { return true; };
  std::vector<Row> rows;
  const auto measure = [&](Method method, const std::string& comparison, int spp) {
    std::vector<double> times;
    Frame frame;
    for (int r = 0; r < o.repeat; ++r) {
      frame = renderer.Render(method, spp, all);
      times.push_back(frame.seconds);
    }
    const Row row{method,         comparison, spp, Median(times), Compare(frame, reference, size),
                  frame.counters, frame.turns};
    std::printf("%-10s %-15s %6d spp  %8.3f s  RMSE %.4f  bias %+.2e (%+.1f se)  reused %llu\n",
                comparison.c_str(), MethodName(method), spp, row.seconds, row.errors.rmse,
                row.errors.bias, row.errors.bias_z,
                static_cast<unsigned long long>(row.counters.reused));
    SaveFrame(o.out_dir + "/" + comparison + "_" + MethodName(method) + ".png", frame.rgb, size,
              exposure);
    rows.push_back(row);
  };
  for (Method method : kMethods) measure(method, "equal_count", o.spp);
  // Equal time: the full image's cost A + B spp, its shape fitted on every 4th tile at 1 and
  // `spp` samples and scaled to the full image's equal-count time; then B is refitted from
  // whole renders (the pilot times the cheap methods too briefly) until one takes within 15%
  // of the budget, at most twice.
  const auto pilot = [](int tile) { return tile % 4 == 0; };
  for (size_t m = 0; m < kMethods.size() && !o.equal_count_only; ++m) {
    const Method method = kMethods[m];
    const double t1 = renderer.Render(method, 1, pilot).seconds;
    const double tn = renderer.Render(method, o.spp, pilot).seconds;
    const double b = std::max(1e-12, (tn - t1) / std::max(1, o.spp - 1));
    const double a = std::max(0.0, t1 - b), scale = rows[m].seconds / (a + b * o.spp);
    const double setup = a * scale;
    double per_sample = b * scale;
    const auto spp_for_budget = [&] {
      return static_cast<int>(std::clamp((o.time_budget - setup) / per_sample, 1.0, 1e6));
    };
    int spp = spp_for_budget();
    for (int step = 0; step < 2 && spp > 1; ++step) {
      const double t = renderer.Render(method, spp, all).seconds;
      if (std::abs(t / o.time_budget - 1) < 0.15) break;
      per_sample = std::max(1e-12, (t - setup) / spp);
      spp = spp_for_budget();
    }
    measure(method, "equal_time", spp);
  }

  // The table and the figures.
  {
    AtomicFile file(o.out_dir + "/errors.md");
    std::FILE* out = file.stream();
    std::fprintf(out,
                 "Irradiance of a sphere under %s, %d x %d pixels, L = %d, %d threads; "
                 "relative RMSE over RGB against the reference; seconds: median of %d renders\n\n",
                 std::filesystem::path(o.map).filename().c_str(), size, size, o.degree,
                 o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()),
                 o.repeat);
    std::fprintf(
        out, "| method | equal count: spp | RMSE | seconds | equal time: spp | RMSE | seconds |\n");
    std::fprintf(out, "|---|---|---|---|---|---|---|\n");
    const size_t n = kMethods.size();
    for (size_t m = 0; m < n; ++m) {
      const Row& c = rows[m];
      std::fprintf(out, "| %s | %d | %.4f | %.3f ", MethodName(c.method), c.spp, c.errors.rmse,
                   c.seconds);
      if (rows.size() > n) {
        const Row& t = rows[n + m];
        std::fprintf(out, "| %d | %.4f | %.3f |\n", t.spp, t.errors.rmse, t.seconds);
      } else {
        std::fprintf(out, "| - | - | - |\n");
      }
    }
    file.Commit();
  }
  {
    AtomicFile file(o.out_dir + "/render.json");
    bench::Json json(file.stream());
    std::fputc('{', file.stream());
    json.Open("machine", '{');
    json.String("cpu", bench::CpuName());
    json.Number("hardware_threads", std::thread::hardware_concurrency());
    json.String("simd", SimdTargetName());
    json.Close('}');
    json.Open("settings", '{');
    json.String("map", o.map);
    json.Number("degree", o.degree);
    json.Number("map_degree", map_degree);
    json.Number("size", size);
    json.Number("threads", o.threads);
    json.Number("time_budget", o.time_budget);
    json.Number("defensive", o.defensive);
    if (o.pool_bits > 0) {
      json.Number("pool", static_cast<double>(bake.candidates));
    } else {
      json.Number("pool_spp", o.pool_spp);
    }
    json.Number("stored_samples", static_cast<double>(set->total_samples()));
    json.Number("repeat", o.repeat);
    json.Number("seed", static_cast<double>(o.seed));
    json.Close('}');
    json.Number("map_peak_over_mean", peak);
    json.Number("setup_seconds", setup_seconds);
    json.Number("bake_seconds", bake_seconds);
    json.Number("reference_seconds", reference_seconds);
    json.Number("reference_error", reference_error);
    json.Open("rows", '[');
    for (const Row& r : rows) {
      json.Open(nullptr, '{');
      json.String("method", MethodName(r.method));
      json.String("comparison", r.comparison);
      json.Number("spp", r.spp);
      json.Number("seconds", r.seconds);
      json.Number("rmse", r.errors.rmse);
      json.Number("bias", r.errors.bias);
      json.Number("bias_z", r.errors.bias_z);
      json.Number("draws_per_sample", r.counters.samples
                                          ? static_cast<double>(r.counters.draws) /
                                                static_cast<double>(r.counters.samples)
                                          : 0.0);
      json.Number("wraps", static_cast<double>(r.counters.wraps));
      json.Number("reused", static_cast<double>(r.counters.reused));
      json.Number("busiest_pool_turns", r.turns);
      json.Close('}');
    }
    json.Close(']');
    std::fputs("}\n", file.stream());
    file.Commit();
  }
  std::printf("wrote %s/errors.md, render.json and %zu images\n", o.out_dir.c_str(),
              rows.size() + 1);

  if (!o.check) return 0;
  // What a wrong sampler or pdf would break: every estimate within 5 standard errors of the
  // reference (unbiased), and exact mode's error at equal count well below uniform's.
  int failures = 0;
  for (const Row& r : rows) {
    if (r.spp > 1 && !(std::abs(r.errors.bias_z) < 5)) {  // one sample has no variance
      std::fprintf(stderr, "render: check failed: %s %s is biased by %.1f standard errors\n",
                   r.comparison.c_str(), MethodName(r.method), r.errors.bias_z);
      ++failures;
    }
  }
  const double gain = rows[0].errors.rmse / rows[2].errors.rmse;
  if (!(gain > 2)) {
    std::fprintf(stderr,
                 "render: check failed: at equal count, engine_exact's RMSE is only %.2fx "
                 "below uniform's (want > 2)\n",
                 gain);
    ++failures;
  }
  if (failures == 0) std::printf("checks passed (exact %.1fx below uniform)\n", gain);
  return failures == 0 ? 0 : 1;
}

int Main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines as they come, into a log too
  Options o;
  CLI::App app("Renders a sphere's irradiance under an environment map with each sampler");
  app.add_option("--map", o.map, "Equirectangular EXR / HDR map: z up, row 0 at the zenith")
      ->check(CLI::ExistingFile);
  app.add_option("--degree", o.degree, "SH degree L of the per-pixel density")
      ->check(CLI::Range(1, 16));
  app.add_option("--size", o.size, "Image width and height in pixels")->check(CLI::Range(8, 1024));
  app.add_option("--spp", o.spp, "Samples per pixel at equal count")->check(CLI::Range(2, 1 << 20));
  app.add_option("--time-budget", o.time_budget, "Seconds per image at equal time")
      ->check(CLI::PositiveNumber);
  app.add_option("--defensive", o.defensive, "Share of uniform samples in every SH method")
      ->check(CLI::Range(0.0, 0.99));
  app.add_option("--pool-spp", o.pool_spp,
                 "Pools planned so that every tile's share holds the draws of this many samples "
                 "per pixel")
      ->check(CLI::Range(1.0, 1e7));
  app.add_option("--pool-bits", o.pool_bits, "Instead: 2^bits candidates for every lobe")
      ->check(CLI::Range(8, 26));
  app.add_option("--repeat", o.repeat, "Timed renders per image (median reported)")
      ->check(CLI::Range(1, 100));
  app.add_option("--threads", o.threads, "Worker threads (0: all)")->check(CLI::Range(0, 1024));
  app.add_option("--out-dir", o.out_dir, "Where the images, errors.md and render.json go");
  app.add_option("--seed", o.seed,
                 "Seed of the bake and of every sampler (the engine's stream id, the pixels' "
                 "uniform draws): renders of two seeds are independent");
  app.add_flag("--equal-count-only", o.equal_count_only,
               "Render at equal count only (for the bias of each method at --spp)");
  app.add_flag("--quick", o.quick, "A smoke-test size: 32 x 32, L = 4, 64 spp, small pools");
  app.add_flag("--check", o.check,
               "Exit 1 unless every estimate is unbiased and exact beats uniform");
  CLI11_PARSE(app, argc, argv);
  if (o.quick) {
    o.size = std::min(o.size, 32);
    o.degree = std::min(o.degree, 4);
    o.spp = 64;
    o.pool_spp = std::min(o.pool_spp, 1024.0);
    o.repeat = 1;
    o.time_budget = std::min(o.time_budget, 0.05);
  }
  int rc = 0;
  detail::WithThreads(o.threads, [&] { rc = Run(o); });
  return rc;
}

}  // namespace
}  // namespace shs::render

int main(int argc, char** argv) {
  try {
    return shs::render::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "render: error: %s\n", e.what());
    return 1;
  }
}
