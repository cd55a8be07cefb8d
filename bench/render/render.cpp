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
// Reference: for each pixel, sum over map pixels p of L_p max(0, n . M_p), M_p = integral of
// w over p in closed form. Exact for the nearest-pixel map on every map pixel wholly above or
// below n's horizon; only those the horizon crosses are approximated (the full run checks it
// against an 8 x 8 supersampled sum).
//
// The renderer, with its defensive sampling and its tiles and streams: render/renderer.h.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "json.h"
#include "parallel.h"
#include "render/frame.h"
#include "render/renderer.h"
#include "render/scene.h"
#include "render/tile_pools.h"
#include "shs/basis.h"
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
  std::vector<Method> methods{kMethods.begin(), kMethods.end()};  // --methods, in kMethods' order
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
  double tent_share = 0;  // engine_auto: the share of pixels that took the tent
};

// What preparing a run took and found, for its report.
struct Preparation {
  int map_degree = 0;
  double peak = 0;  // the map's peak luminance over its mean: how sharp its lights are
  double setup_seconds = 0, bake_seconds = 0, reference_seconds = 0;
  double reference_error = -1;          // against a supersampled sum; -1: not checked (--quick)
  double vector_ns = 0, sample_ns = 0;  // the renderer's own work (Renderer::vector_ns)
};

// What to bake: 2^pool_bits candidates for every lobe, or pools planned for the tiles.
BakeOptions PoolOptions(const Options& o, const LobeProduct& product) {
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
  return bake;
}

// The reference image (RGB per pixel, 0 off the sphere), a row of pixels per task.
std::vector<double> RenderReference(const Environment& environment, int size) {
  std::vector<double> reference(3 * static_cast<size_t>(size) * size, 0.0);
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
  return reference;
}

// How far the reference is from an 8 x 8 supersampled pixel sum, at a few pixels: the largest
// relative luminance difference.
double ReferenceError(const Environment& environment, const std::vector<double>& reference,
                      int size) {
  double error = 0;
  for (const auto& [px, py] : std::vector<std::pair<int, int>>{{size / 2, size / 2},
                                                               {size / 4, size / 2},
                                                               {size / 2, size / 5},
                                                               {size / 3, size / 3}}) {
    const std::optional<Vector3d> n = Normal(px, py, size);
    const std::array<double, 3> fine = environment.Supersampled(*n, 8);
    const double* coarse = &reference[3 * (static_cast<size_t>(py) * size + px)];
    error = std::max(error,
                     std::abs(Luminance(coarse) - Luminance(fine.data())) / Luminance(fine.data()));
  }
  return error;
}

// The exposure that maps the reference's 99th-percentile luminance to 0.9.
double Exposure(const std::vector<double>& reference) {
  std::vector<double> lum;
  for (size_t k = 0; k < reference.size() / 3; ++k) {
    if (const double y = Luminance(&reference[3 * k]); y > 0) lum.push_back(y);
  }
  std::sort(lum.begin(), lum.end());
  return 0.9 / lum[lum.size() * 99 / 100];
}

// The renders of a run: each repeated and timed, compared with the reference, printed, and
// saved as a PNG.
class Study {
 public:
  Study(const Options& o, const Renderer& renderer, const std::vector<double>& reference,
        double exposure)
      : o_(o), renderer_(renderer), reference_(reference), exposure_(exposure) {}

  // Every method at equal count, then (unless --equal-count-only) at equal time.
  std::vector<Row> Rows() const {
    std::vector<Row> rows;
    const std::vector<Method>& methods = o_.methods;
    rows.reserve(2 * methods.size());
    for (Method method : methods) rows.push_back(Measure(method, "equal_count", o_.spp));
    for (size_t m = 0; m < methods.size() && !o_.equal_count_only; ++m) {
      const int spp = EqualTimeSpp(methods[m], rows[m].seconds);
      rows.push_back(Measure(methods[m], "equal_time", spp));
    }
    return rows;
  }

 private:
  Row Measure(Method method, const std::string& comparison, int spp) const {
    std::vector<double> times;
    Frame frame;
    for (int r = 0; r < o_.repeat; ++r) {
      frame = renderer_.Render(method, spp, AllTiles);
      times.push_back(frame.seconds);
    }
    Row row{method,
            comparison,
            spp,
            Median(times),
            Compare(frame, reference_, o_.size),
            frame.counters,
            frame.turns,
            frame.tent_share};
    std::printf("%-10s %-15s %6d spp  %8.3f s  RMSE %.4f  bias %+.2e (%+.1f se)  reused %llu",
                comparison.c_str(), MethodName(method), spp, row.seconds, row.errors.rmse,
                row.errors.bias, row.errors.bias_z,
                static_cast<unsigned long long>(row.counters.reused));
    if (method == Method::kAuto) std::printf("  tent %.0f%%", 100 * row.tent_share);
    std::printf("\n");
    SaveFrame(o_.out_dir + "/" + comparison + "_" + MethodName(method) + ".png", frame.rgb, o_.size,
              exposure_);
    return row;
  }

  // The spp whose image takes --time-budget, the equal-count image having taken `seconds`: the
  // full image's cost A + B spp, its shape fitted on every 4th tile at 1 and `spp` samples and
  // scaled to the equal-count time; then B is refitted from whole renders (the pilot times the
  // cheap methods too briefly) until one takes within 10% of the budget, at most three times.
  // Timings are noisy, so A is held to at most half the equal-count time, B to at least half a
  // render's mean cost per sample, and each guess to 8x the spp just timed: a noisy pilot once
  // asked for 10^6 spp.
  int EqualTimeSpp(Method method, double seconds) const {
    const auto pilot = [](int tile) { return tile % 4 == 0; };
    const double t1 = renderer_.Render(method, 1, pilot).seconds;
    const double tn = renderer_.Render(method, o_.spp, pilot).seconds;
    const double b = std::max(0.0, (tn - t1) / std::max(1, o_.spp - 1));
    const double a = std::max(0.0, t1 - b);
    const double setup = std::min(a / std::max(1e-12, a + b * o_.spp), 0.5) * seconds;
    double per_sample = (seconds - setup) / o_.spp;
    int timed = o_.spp;
    const auto spp_for_budget = [&] {
      const double spp = (o_.time_budget - setup) / std::max(per_sample, 1e-12);
      return static_cast<int>(std::clamp(spp, 1.0, 8.0 * timed));
    };
    int spp = spp_for_budget();
    for (int step = 0; step < 3 && spp > 1; ++step) {
      const double t = renderer_.Render(method, spp, AllTiles).seconds;
      if (std::abs(t / o_.time_budget - 1) < 0.10) break;
      per_sample = std::max(t - setup, 0.5 * t) / spp;
      timed = spp;
      spp = spp_for_budget();
    }
    return spp;
  }

  static bool AllTiles(int /*tile*/) { return true; }

  const Options& o_;
  const Renderer& renderer_;
  const std::vector<double>& reference_;
  double exposure_;
};

// An equal-time row's RMSE scaled to the budget exactly, RMSE sqrt(seconds / budget): the
// error of an unbiased estimate goes as 1 / sqrt(spp), and a render's time as its spp (the
// per-pixel setup is small beside thousands of samples), so this takes out the fit's miss of
// the budget. Equal-count rows are left as they are.
double RmseAtBudget(const Row& r, double budget) {
  return r.comparison == "equal_time" ? r.errors.rmse * std::sqrt(r.seconds / budget)
                                      : r.errors.rmse;
}

// errors.md: a table of every method's spp, RMSE and seconds at equal count and equal time.
void WriteTable(const Options& o, const std::vector<Row>& rows) {
  AtomicFile file(o.out_dir + "/errors.md");
  std::FILE* out = file.stream();
  std::fprintf(out,
               "Irradiance of a sphere under %s, %d x %d pixels, L = %d, %d threads; "
               "relative RMSE over RGB against the reference; seconds: median of %d renders\n\n",
               std::filesystem::path(o.map).filename().c_str(), o.size, o.size, o.degree,
               o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency()),
               o.repeat);
  std::fprintf(out,
               "| method | equal count: spp | RMSE | seconds | equal time: spp | RMSE | seconds | "
               "RMSE at %.3g s |\n",
               o.time_budget);
  std::fprintf(out, "|---|---|---|---|---|---|---|---|\n");
  const size_t n = o.methods.size();
  for (size_t m = 0; m < n; ++m) {
    const Row& c = rows[m];
    std::fprintf(out, "| %s | %d | %.4f | %.3f ", MethodName(c.method), c.spp, c.errors.rmse,
                 c.seconds);
    if (rows.size() > n) {
      const Row& t = rows[n + m];
      std::fprintf(out, "| %d | %.4f | %.3f | %.4f |\n", t.spp, t.errors.rmse, t.seconds,
                   RmseAtBudget(t, o.time_budget));
    } else {
      std::fprintf(out, "| - | - | - | - |\n");
    }
  }
  file.Commit();
}

// render.json's settings: the options, the pools and the samples they stored.
void SettingsJson(bench::Json& json, const Options& o, const Preparation& p,
                  const BakeOptions& bake, const SequenceSet& set) {
  json.Open("settings", '{');
  json.String("map", o.map);
  json.Number("degree", o.degree);
  json.Number("map_degree", p.map_degree);
  json.Number("size", o.size);
  json.Number("threads", o.threads);
  json.Number("time_budget", o.time_budget);
  json.Number("defensive", o.defensive);
  if (o.pool_bits > 0) {
    json.Number("pool", static_cast<double>(bake.candidates));
  } else {
    json.Number("pool_spp", o.pool_spp);
  }
  json.Number("stored_samples", static_cast<double>(set.total_samples()));
  json.Number("repeat", o.repeat);
  json.Number("seed", static_cast<double>(o.seed));
  json.Close('}');
}

// One row of render.json: a method's figures in one comparison.
void RowJson(bench::Json& json, const Options& o, const Row& r) {
  json.Open(nullptr, '{');
  json.String("method", MethodName(r.method));
  json.String("comparison", r.comparison);
  json.Number("spp", r.spp);
  json.Number("seconds", r.seconds);
  json.Number("rmse", r.errors.rmse);
  json.Number("rmse_at_budget", RmseAtBudget(r, o.time_budget));
  json.Number("bias", r.errors.bias);
  json.Number("bias_z", r.errors.bias_z);
  json.Number("draws_per_sample", r.counters.samples ? static_cast<double>(r.counters.draws) /
                                                           static_cast<double>(r.counters.samples)
                                                     : 0.0);
  json.Number("wraps", static_cast<double>(r.counters.wraps));
  json.Number("reused", static_cast<double>(r.counters.reused));
  json.Number("busiest_pool_turns", r.turns);
  json.Number("tent_share", r.tent_share);
  json.Close('}');
}

// render.json: the machine, the settings, the preparation's figures and every row.
void WriteJson(const Options& o, const Preparation& p, const BakeOptions& bake,
               const SequenceSet& set, const std::vector<Row>& rows) {
  AtomicFile file(o.out_dir + "/render.json");
  bench::Json json(file.stream());
  std::fputc('{', file.stream());
  json.Open("machine", '{');
  json.String("cpu", bench::CpuName());
  json.Number("hardware_threads", std::thread::hardware_concurrency());
  json.String("simd", SimdTargetName());
  json.Close('}');
  SettingsJson(json, o, p, bake, set);
  json.Number("map_peak_over_mean", p.peak);
  json.Number("setup_seconds", p.setup_seconds);
  json.Number("bake_seconds", p.bake_seconds);
  json.Number("reference_seconds", p.reference_seconds);
  json.Number("reference_error", p.reference_error);
  json.Number("caller_vector_ns", p.vector_ns);
  json.Number("caller_sample_ns", p.sample_ns);
  json.Open("rows", '[');
  for (const Row& r : rows) RowJson(json, o, r);
  json.Close(']');
  std::fputs("}\n", file.stream());
  file.Commit();
}

// The lookup's pixel (Environment::Row and Column) against acos and atan2 in double, at
// `count` random directions and at directions a hair either side of every row and column edge:
// how many disagree where libm's answer is more than 1e-9 of a pixel from an edge.
int LookupMismatches(const Environment& environment, int width, int height, int count) {
  int mismatches = 0;
  const auto check = [&](const Vector3d& w) {
    double phi = std::atan2(w.y, w.x);
    if (phi < 0) phi += 2 * kPi;
    const double u = phi / (2 * kPi) * width,
                 v = std::acos(std::clamp(w.z, -1.0, 1.0)) / kPi * height;
    const bool near_edge = std::abs(u - std::round(u)) < 1e-9 || std::abs(v - std::round(v)) < 1e-9;
    const int x = std::min(width - 1, static_cast<int>(u)),
              y = std::min(height - 1, static_cast<int>(v));
    if (!near_edge && (environment.Column(w.x, w.y) != x || environment.Row(w.z) != y)) {
      if (mismatches++ < 5) {
        std::fprintf(stderr,
                     "render: lookup of (%.17g, %.17g, %.17g): row %d column %d, want %d %d\n", w.x,
                     w.y, w.z, environment.Row(w.z), environment.Column(w.x, w.y), y, x);
      }
    }
  };
  const auto direction = [](double theta, double phi) {
    return Vector3d{std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi),
                    std::cos(theta)};
  };
  CounterRng rng(5, 0);
  for (int k = 0; k < count; ++k) check(UniformDirection(rng));
  for (int y = 0; y <= height; ++y) {
    for (const double e : {-1e-7, 1e-7}) check(direction(kPi * (y + e) / height, 1.0));
  }
  for (int x = 0; x <= width; ++x) {
    for (const double e : {-1e-7, 1e-7}) check(direction(1.0, 2 * kPi * (x + e) / width));
  }
  for (const double z : {1.0, -1.0}) check({0, 0, z});
  return mismatches;
}

// What a wrong sampler or pdf would break: every estimate within 5 standard errors of the
// reference (unbiased), and exact mode's error at equal count well below uniform's. Returns
// the exit code.
int CheckRows(const std::vector<Row>& rows) {
  int failures = 0;
  for (const Row& r : rows) {
    if (r.spp > 1 && !(std::abs(r.errors.bias_z) < 5)) {  // one sample has no variance
      std::fprintf(stderr, "render: check failed: %s %s is biased by %.1f standard errors\n",
                   r.comparison.c_str(), MethodName(r.method), r.errors.bias_z);
      ++failures;
    }
  }
  const auto equal_count = [&](Method method) {
    return std::find_if(rows.begin(), rows.end(), [&](const Row& r) {
      return r.method == method && r.comparison == "equal_count";
    });
  };
  const auto uniform = equal_count(Method::kUniform), exact = equal_count(Method::kExact);
  if (uniform == rows.end() || exact == rows.end()) {  // --methods left one out
    if (failures == 0)
      std::printf("checks passed (unbiased; exact against uniform not rendered)\n");
    return failures == 0 ? 0 : 1;
  }
  const double gain = uniform->errors.rmse / exact->errors.rmse;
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

int Run(const Options& o) {
  const Image image = LoadImage(o.map);
  const Environment environment(image);
  Preparation p;
  p.map_degree = 2 * o.degree;
  auto start = std::chrono::steady_clock::now();
  const std::vector<double> map =
      ProjectEquirect(Domain::kSphere, p.map_degree, image.width, image.height,
                      ImageChannel(image, Channel::kLuminance));
  const LobeProduct product(o.degree, p.map_degree, map);
  // The map's peak luminance over its mean (c_0 / sqrt(4 pi)).
  const std::vector<float> luminance = ImageChannel(image, Channel::kLuminance);
  p.peak = *std::max_element(luminance.begin(), luminance.end()) / (map[0] / std::sqrt(4 * kPi));
  p.setup_seconds = Seconds(start);

  start = std::chrono::steady_clock::now();
  const BakeOptions bake = PoolOptions(o, product);
  const std::shared_ptr<const SequenceSet> set = SequenceSet::Bake(bake);
  p.bake_seconds = Seconds(start);

  start = std::chrono::steady_clock::now();
  const std::vector<double> reference = RenderReference(environment, o.size);
  p.reference_seconds = Seconds(start);
  std::printf(
      "map %s (%d x %d, peak %.0f x mean), L = %d (map SH to %d); setup %.2f s, bake %.2f s, "
      "reference %.2f s\n",
      o.map.c_str(), image.width, image.height, p.peak, o.degree, p.map_degree, p.setup_seconds,
      p.bake_seconds, p.reference_seconds);
  if (!o.quick) {
    p.reference_error = ReferenceError(environment, reference, o.size);
    std::printf("reference against an 8 x 8 supersampled sum: %.2g relative at most\n",
                p.reference_error);
  }

  const double exposure = Exposure(reference);
  std::filesystem::create_directories(o.out_dir);
  SaveFrame(o.out_dir + "/reference.png", reference, o.size, exposure);
  if (o.check) {
    if (const int bad = LookupMismatches(environment, image.width, image.height, 1 << 20)) {
      std::fprintf(stderr, "render: check failed: the map lookup missed %d pixels\n", bad);
      return 1;
    }
    std::printf("map lookup: the pixel of acos and atan2 at 2^20 directions and every edge\n");
  }
  const Renderer renderer(environment, product, set, o.degree, o.size, o.defensive, o.seed);
  std::printf(
      "renderer's own work (engine_auto's caller cost): %.3g us per pixel's coefficients, "
      "%.3g ns per sample\n",
      1e-3 * renderer.vector_ns(), renderer.sample_ns());
  p.vector_ns = renderer.vector_ns();
  p.sample_ns = renderer.sample_ns();
  const std::vector<Row> rows = Study(o, renderer, reference, exposure).Rows();

  WriteTable(o, rows);
  WriteJson(o, p, bake, *set, rows);
  std::printf("wrote %s/errors.md, render.json and %zu images\n", o.out_dir.c_str(),
              rows.size() + 1);
  return o.check ? CheckRows(rows) : 0;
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
  std::vector<std::string> methods;
  app.add_option("--methods", methods, "Methods to render, comma-separated (default: all)")
      ->delimiter(',')
      ->check(CLI::IsMember(MethodNames()));
  app.add_flag("--equal-count-only", o.equal_count_only,
               "Render at equal count only (for the bias of each method at --spp)");
  app.add_flag("--quick", o.quick, "A smoke-test size: 32 x 32, L = 4, 64 spp, small pools");
  app.add_flag("--check", o.check,
               "Exit 1 unless every estimate is unbiased and exact beats uniform");
  CLI11_PARSE(app, argc, argv);
  if (!methods.empty()) {
    o.methods.clear();
    for (Method method : kMethods) {
      if (std::find(methods.begin(), methods.end(), MethodName(method)) != methods.end()) {
        o.methods.push_back(method);
      }
    }
  }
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
