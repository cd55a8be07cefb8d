// The trade, in accuracy: for every method of peers/method.h and every engine knob, how true
// the samples and pdfs are and how well they estimate a known integral, plus the engine's
// memory, its pool-wrap correlation and its exact mode's acceptance. Writes one JSON file;
// bench/trade_report.py turns it and trade_bench's JSON into tables and plots.
//
//   trade_accuracy [--quick] [--out FILE]
//
// Per row (a method and a configuration, on one coefficient vector):
//   chi2_own     Pearson's test of the samples against the method's own pdf (is it true?)
//   chi2_target  against the target f+ / Z+ (does it sample the target?)
//   tv_target    total variation to the target on the chi-square grid, from the histogram;
//                tv_floor is what an exact sampler scores at that count, tv_model the
//                distance of the method's own pdf, free of noise
//   rmse         of the irradiance estimate sum f(w) max(0, n.w) / pdf(w) / N over many runs,
//                relative to the closed form, at equal sample count and at equal time
// Times are this process's sampling time only (steady state, one thread).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <memory>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "json.h"
#include "peers/densities.h"
#include "peers/method.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/file.h"
#include "shs/sequence.h"
#include "shs/stats.h"

namespace shs::peers {
namespace {

using bench::CpuName;
using bench::Json;

struct Settings {
  size_t fit_samples = size_t{1} << 20;  // chi-square and TV
  int runs = 100;                        // independent estimates per RMSE
  size_t run_samples = 1024;             // per estimate, at equal count
  double run_seconds = 200e-6;           // per estimate, at equal time
  size_t wrap_samples = 16384;           // per estimate in the pool-wrap study
  int wrap_runs = 64;
};

const Vector3d kNormal = {0, 0.6, 0.8};  // the irradiance estimate's surface normal

std::shared_ptr<const SequenceSet> Set(int degree, GeneratorKind generator, uint64_t pool) {
  return BakedSet(Domain::kSphere, degree, generator, pool, 2);
}

// What the engine needs to integrate f+ (lobe masses only): a small set.
std::shared_ptr<const SequenceSet> MassSet(int degree) {
  return Set(degree, GeneratorKind::kCounter, 256);
}

// Candidates per lobe by default: enough that no row's draws wrap a pool (a reused pool
// repeats samples, which chi-square rightly sees; the "pool" rows and PoolWrap show that).
// --quick: small pools, so that a smoke test bakes in a moment (and wraps).
bool quick_pools = false;
uint64_t DefaultPool(int degree) {
  return uint64_t{1} << (quick_pools ? 14 : degree <= 8 ? 21 : 20);
}

struct Config {
  std::string method;
  std::string knob = "default";  // what this row varies, for the report
  std::string density = "lobe";  // lobe (sharp, oblique, >= 0) or random (negative in part)
  int degree = 8;
  uint64_t pool = 0;  // 0: DefaultPool
  GeneratorKind generator = GeneratorKind::kCounter;
  bool double_precision = false;
  double prune = 0;
  int resolution = 4, depth = 0, tent_rings = 0;
};

std::vector<double> Coefficients(const Config& c) {
  return c.density == "lobe" ? KernelLobe(c.degree, ObliqueAxis())
                             : RandomCoefficients(c.degree, 21);
}

std::unique_ptr<Method> Make(const Config& c, uint64_t stream) {
  MethodOptions o;
  o.degree = c.degree;
  o.stream = stream;
  o.resolution = c.resolution;
  o.depth = c.depth;
  o.tent_rings = c.tent_rings;
  o.double_precision = c.double_precision;
  o.prune = c.prune;
  const uint64_t pool = c.pool ? c.pool : DefaultPool(c.degree);
  if (c.method == "naive") {
    o.set = Set(c.degree, GeneratorKind::kXorshiftStep, pool);
  } else if (c.method == "engine_kernels") {
    // Kernel samples for the 2^20-sample fits at the kernels' acceptance without a wrap.
    o.set = BakedSet(Domain::kSphere, c.degree, c.generator, 1 << 12, 2,
                     KernelCandidates(c.degree, quick_pools ? 1 << 16 : 1 << 22));
  } else if (c.method.starts_with("engine_")) {
    o.set = Set(c.degree, c.generator, pool);
  }
  return MakeMethod(c.method, o);
}

double Seconds(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Vector3d Unit(const DirectionSample<float>& s) {
  const double x = s.x, y = s.y, z = s.z, n = std::sqrt(x * x + y * y + z * z);
  return {x / n, y / n, z / n};
}

// f at w from the coefficients, in double.
class Evaluator {
 public:
  Evaluator(int degree, std::vector<double> coeffs)
      : degree_(degree), coeffs_(std::move(coeffs)), y_(coeffs_.size()) {}
  double operator()(const Vector3d& w) {
    EvalBasis<double>(Domain::kSphere, degree_, w, y_);
    double f = 0;
    for (size_t i = 0; i < y_.size(); ++i) f += coeffs_[i] * y_[i];
    return f;
  }

 private:
  int degree_;
  std::vector<double> coeffs_, y_;
};

// Fills `out` in chunks (so that no method's scratch grows with it) and returns the seconds
// spent sampling.
double Draw(Method& method, std::span<DirectionSample<float>> out) {
  constexpr size_t kChunk = 65536;
  const auto start = std::chrono::steady_clock::now();
  for (size_t k = 0; k < out.size(); k += kChunk) {
    method.Sample(out.subspan(k, std::min(kChunk, out.size() - k)));
  }
  return Seconds(start);
}

struct Estimates {
  size_t samples = 0;
  double rmse = 0, bias = 0, bias_error = 0;  // relative to the truth
};

// `runs` consecutive estimates of `count` samples each from one method.
Estimates Estimate(Method& method, Evaluator& f, double truth, int runs, size_t count,
                   double* seconds = nullptr) {
  std::vector<DirectionSample<float>> samples(count);
  double sum = 0, sum2 = 0, time = 0;
  for (int r = 0; r < runs; ++r) {
    time += Draw(method, samples);
    double e = 0;
    for (const auto& s : samples) {
      const Vector3d w = Unit(s);
      const double cosine = std::max(0.0, w.x * kNormal.x + w.y * kNormal.y + w.z * kNormal.z);
      if (s.pdf > 0) e += f(w) * cosine / s.pdf;
    }
    const double error = e / static_cast<double>(count) / truth - 1;
    sum += error;
    sum2 += error * error;
  }
  if (seconds) *seconds = time;
  Estimates out;
  out.samples = count;
  out.rmse = std::sqrt(sum2 / runs);
  out.bias = sum / runs;
  const double variance = std::max(0.0, sum2 / runs - out.bias * out.bias);
  out.bias_error = std::sqrt(variance / std::max(1, runs - 1));
  return out;
}

void Chi(Json& json, const char* key, const ChiSquareResult& r) {
  json.Open(key, '{');
  json.Number("statistic", r.statistic);
  json.Number("dof", r.dof);
  json.Number("p", r.p_value);
  json.Close('}');
}

void EstimatesJson(Json& json, const char* key, const Estimates& e) {
  json.Open(key, '{');
  json.Number("samples", static_cast<double>(e.samples));
  json.Number("rmse", e.rmse);
  json.Number("bias", e.bias);
  json.Number("bias_error", e.bias_error);
  json.Close('}');
}

// Setup per vector, median of 15 (the vector itself, so that nothing else changes).
double SetupSeconds(Method& method, const std::vector<double>& coeffs) {
  std::vector<double> setup;
  for (int k = 0; k < 15; ++k) {
    const auto start = std::chrono::steady_clock::now();
    method.SetCoefficients(coeffs);
    setup.push_back(Seconds(start));
  }
  std::sort(setup.begin(), setup.end());
  return setup[setup.size() / 2];
}

// A row's fit: the samples' histogram on the chi-square grid against the target's expected
// counts and the method's own (empty without a pdf), their total variations (times 2 n), and
// the returned pdfs' relative errors (sorted; empty without a pdf).
struct Fit {
  double rate = 0;  // samples per second
  std::vector<double> histogram, expected, own;
  double tv = 0, floor = 0, model = 0;
  std::vector<double> pdf_error;
};

// Draws `count` samples of the row's method and measures their fit. A first chunk warms the
// method's buffers and tables up; it is not counted.
Fit MeasureFit(Method& method, const Config& c, const std::vector<double>& coeffs, size_t count) {
  const DirectionGrid grid{Domain::kSphere, 16, 32};
  const double n = static_cast<double>(count);
  Fit fit;
  std::vector<DirectionSample<float>> samples(count);
  Draw(method, std::span(samples).first(std::min<size_t>(65536, count)));
  method.SetCoefficients(coeffs);
  fit.rate = n / Draw(method, samples);
  std::vector<Vector3d> w(samples.size());
  for (size_t k = 0; k < samples.size(); ++k) w[k] = Unit(samples[k]);
  fit.histogram = Histogram(grid, w);
  const Density target(MassSet(c.degree), coeffs, SampleMode::kExact);
  fit.expected = ExpectedCounts(
      grid,
      [&](size_t m, const double* x, const double* y, const double* z, double* out) {
        target.TargetPDF({x, m}, {y, m}, {z, m}, {out, m});
      },
      n);
  if (method.HasPDF()) fit.own = method.Expected(grid, n);
  for (size_t k = 0; k < fit.expected.size(); ++k) {
    const double p = fit.expected[k] / n;
    fit.tv += std::fabs(fit.histogram[k] - fit.expected[k]);
    fit.floor += std::sqrt(2 * n * p * (1 - p) / std::numbers::pi);
    if (!fit.own.empty()) fit.model += std::fabs(fit.own[k] - fit.expected[k]);
  }
  // The returned pdf against the method's own density at the returned direction.
  if (method.HasPDF()) {
    for (size_t k = 0; k < std::min<size_t>(4096, samples.size()); ++k) {
      const double truth = method.PDF(w[k]);
      fit.pdf_error.push_back(std::fabs(samples[k].pdf - truth) / truth);
    }
    std::sort(fit.pdf_error.begin(), fit.pdf_error.end());
  }
  return fit;
}

// The row's configuration.
void ConfigJson(Json& json, const Config& c) {
  json.String("method", c.method);
  json.String("knob", c.knob);
  json.String("density", c.density);
  json.Number("degree", c.degree);
  json.Number("pool", static_cast<double>(c.pool ? c.pool : DefaultPool(c.degree)));
  json.String("generator", GeneratorKindName(c.generator));
  json.String("precision", c.double_precision ? "double" : "float");
  json.Number("resolution", c.resolution);
  json.Number("depth", c.depth);
  json.Number("tent_rings", c.tent_rings);
  json.Number("prune", c.prune);
}

// The fit of `n` samples: chi-square tests, total variations, pdf errors.
void FitJson(Json& json, const Fit& fit, double n) {
  Chi(json, "chi2_target", PearsonChiSquare(fit.histogram, fit.expected));
  if (!fit.own.empty()) Chi(json, "chi2_own", PearsonChiSquare(fit.histogram, fit.own));
  json.Number("tv_target", fit.tv / (2 * n));
  json.Number("tv_floor", fit.floor / (2 * n));
  if (!fit.own.empty()) json.Number("tv_model", fit.model / (2 * n));
  if (!fit.pdf_error.empty()) {
    json.Number("pdf_error_median", fit.pdf_error[fit.pdf_error.size() / 2]);
    json.Number("pdf_error_p99", fit.pdf_error[fit.pdf_error.size() * 99 / 100]);
  }
}

// The irradiance estimates of a nonnegative density: at equal count, at equal time, and at
// equal time for a fresh vector (setup included), `rate` the fit's samples per second.
void IrradianceEstimates(Json& json, Method& method, const Config& c,
                         const std::vector<double>& coeffs, const Settings& settings, double rate,
                         double setup_seconds) {
  Evaluator f(c.degree, coeffs);
  const double truth = Irradiance(c.degree, coeffs, kNormal);
  double seconds = 0;
  const Estimates count = Estimate(method, f, truth, settings.runs, settings.run_samples, &seconds);
  const double run_rate = static_cast<double>(settings.runs * settings.run_samples) / seconds;
  const auto equal_time = static_cast<size_t>(
      std::max(1.0, std::round(settings.run_seconds * std::max(rate, run_rate))));
  EstimatesJson(json, "equal_count", count);
  EstimatesJson(json, "equal_time", Estimate(method, f, truth, settings.runs, equal_time));
  // The same time budget for a fresh vector: setup first, then what time is left.
  const double left = settings.run_seconds - setup_seconds;
  const double fresh = std::floor(left * std::max(rate, run_rate));
  if (fresh >= 1) {
    EstimatesJson(json, "equal_time_fresh",
                  Estimate(method, f, truth, settings.runs, static_cast<size_t>(fresh)));
  }
}

void MeasureRow(Json& json, const Config& c, const Settings& settings) {
  const std::vector<double> coeffs = Coefficients(c);
  const auto method = Make(c, 3);
  const size_t fit_samples = c.degree >= 16 ? settings.fit_samples / 4 : settings.fit_samples;
  const double n = static_cast<double>(fit_samples);
  const double setup_seconds = SetupSeconds(*method, coeffs);
  const Fit fit = MeasureFit(*method, c, coeffs, fit_samples);

  json.Open(nullptr, '{');
  ConfigJson(json, c);
  json.Number("samples", n);
  json.Number("rate", fit.rate);
  json.Number("setup_seconds", setup_seconds);
  json.Number("memory_bytes", static_cast<double>(method->memory_bytes()));
  json.Bool("has_pdf", method->HasPDF());
  FitJson(json, fit, n);
  const bool nonnegative = c.density == "lobe";
  if (nonnegative) IrradianceEstimates(json, *method, c, coeffs, settings, fit.rate, setup_seconds);
  json.Number("reuses", static_cast<double>(method->reuses()));
  json.Number("anomalies", static_cast<double>(method->anomalies()));
  json.Close('}');
  std::fprintf(stderr, "  %-15s %-10s L=%-2d %-6s %.3g samples/s\n", c.method.c_str(),
               c.knob.c_str(), c.degree, c.density.c_str(), fit.rate);
}

std::vector<Config> Rows(bool quick) {
  std::vector<Config> rows;
  const auto add = [&](Config c) { rows.push_back(std::move(c)); };
  for (int degree : quick ? std::vector<int>{4} : std::vector<int>{2, 8, 16}) {
    for (const char* name : MethodNames()) {
      Config c;
      c.method = name;
      c.degree = degree;
      c.knob = degree == 8 ? "default" : "degree";
      add(c);
    }
  }
  if (quick) return rows;
  for (const char* name : MethodNames()) {
    Config c;
    c.method = name;
    c.density = "random";
    add(c);
  }
  for (const char* name : {"engine_mixture", "engine_exact"}) {
    Config c;
    c.method = name;
    c.knob = "precision";
    c.double_precision = true;
    add(c);
    c = Config{};
    c.method = name;
    c.knob = "generator";
    c.generator = GeneratorKind::kXorshiftJump;
    add(c);
    for (double prune : {0.01, 0.03}) {
      c = Config{};
      c.method = name;
      c.knob = "prune";
      c.prune = prune;
      add(c);
    }
    for (uint64_t pool : {uint64_t{1} << 10, uint64_t{1} << 13}) {
      c = Config{};
      c.method = name;
      c.knob = "pool";
      c.pool = pool;
      add(c);
    }
  }
  for (const char* name : {"tabulated", "alias"}) {
    for (int resolution : {1, 2, 8, 16}) {
      Config c;
      c.method = name;
      c.knob = "resolution";
      c.resolution = resolution;
      add(c);
    }
  }
  // The tent's R at L = 8: L + 1, 1.25 (L + 1) (the default rule's 12), 2 (L + 1), 4 (L + 1).
  for (int rings : {9, 12, 18, 36}) {
    Config c;
    c.method = "engine_tent";
    c.knob = "rings";
    c.tent_rings = rings;
    add(c);
  }
  for (int depth : {4, 5, 7, 8}) {
    Config c;
    c.method = "hierarchical";
    c.knob = "depth";
    c.depth = depth;
    add(c);
  }
  return rows;
}

// RMSE at a fixed budget as the pool shrinks: consecutive estimates of one stream reuse a
// small pool's samples, so their errors stop averaging out.
void PoolWrap(Json& json, const Settings& settings, bool quick) {
  json.Open("pool_wrap", '[');
  for (int bits : quick ? std::vector<int>{8, 12} : std::vector<int>{8, 10, 12, 14, 16, 18}) {
    Config c;
    c.method = "engine_mixture";
    c.pool = uint64_t{1} << bits;
    const std::vector<double> coeffs = Coefficients(c);
    const auto method = Make(c, 4);
    method->SetCoefficients(coeffs);
    Evaluator f(c.degree, coeffs);
    const Estimates e = Estimate(*method, f, Irradiance(c.degree, coeffs, kNormal),
                                 settings.wrap_runs, settings.wrap_samples);
    const auto set = Set(c.degree, c.generator, c.pool);
    json.Open(nullptr, '{');
    json.Number("degree", c.degree);
    json.Number("pool", static_cast<double>(c.pool));
    json.Number("stored_samples", static_cast<double>(set->total_samples()));
    json.Number("lobes", static_cast<double>(set->lobe_count()));
    EstimatesJson(json, "estimates", e);
    json.Number("reuses", static_cast<double>(method->reuses()));
    json.Close('}');
  }
  json.Close(']');
}

// Z+ / W of the exact mode for sharp lobes about z and about an oblique axis.
void Acceptance(Json& json, bool quick) {
  json.Open("acceptance", '[');
  for (int degree : quick ? std::vector<int>{2, 8} : std::vector<int>{1, 2, 4, 8, 12, 16, 24, 32}) {
    for (const char* lobe : {"heat", "kernel"}) {
      for (bool oblique : {false, true}) {
        const Vector3d axis = oblique ? ObliqueAxis() : Vector3d{0, 0, 1};
        const double kappa = 2.5 * degree;
        const std::vector<double> c = std::strcmp(lobe, "heat") == 0 ? HeatLobe(degree, kappa, axis)
                                                                     : KernelLobe(degree, axis);
        const Density density(MassSet(degree), c, SampleMode::kExact);
        json.Open(nullptr, '{');
        json.Number("degree", degree);
        json.String("lobe", lobe);
        if (std::strcmp(lobe, "heat") == 0) json.Number("kappa", kappa);
        json.String("axis", oblique ? "oblique" : "z");
        json.Number("acceptance", density.Acceptance());
        json.Close('}');
      }
    }
  }
  json.Close(']');
}

// Bytes a baked set holds, against degree and pool size (candidates per lobe).
void Memory(Json& json, bool quick) {
  std::vector<std::pair<int, int>> cases;  // degree, log2 pool
  if (quick) {
    cases = {{2, 10}, {4, 12}};
  } else {
    for (int degree : {1, 2, 4, 8, 16, 32}) cases.push_back({degree, 16});
    for (int bits : {10, 12, 14, 18, 20}) cases.push_back({8, bits});
  }
  json.Open("memory", '[');
  for (const auto& [degree, bits] : cases) {
    BakeOptions o;
    o.domain = Domain::kSphere;
    o.degree = degree;
    o.candidates = uint64_t{1} << bits;
    const auto set = SequenceSet::Bake(o);
    json.Open(nullptr, '{');
    json.Number("degree", degree);
    json.Number("pool", static_cast<double>(o.candidates));
    json.Number("lobes", static_cast<double>(set->lobe_count()));
    json.Number("bytes", static_cast<double>(set->memory_bytes()));
    json.Number("samples", static_cast<double>(set->total_samples()));
    uint64_t skip_bytes = 0;
    for (size_t k = 0; k < set->lobe_count(); ++k) skip_bytes += set->lobe(k).bytes;
    json.Number("skip_bytes", static_cast<double>(skip_bytes));
    json.Close('}');
  }
  json.Close(']');
}

int Main(int argc, char** argv) {
  bool quick = false;
  std::string path = "trade_accuracy.json";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0) {
      quick = true;
    } else if (std::strcmp(argv[i], "--out") == 0 && i + 1 < argc) {
      path = argv[++i];
    } else {
      std::fprintf(
          stderr,
          "trade_accuracy: error: unknown argument '%s'\nusage: %s [--quick] [--out FILE]\n",
          argv[i], argv[0]);
      return 2;
    }
  }
  Settings settings;
  if (quick) {
    quick_pools = true;
    settings.fit_samples = 1 << 14;
    settings.runs = 8;
    settings.wrap_runs = 4;
    settings.wrap_samples = 1024;
  }
  AtomicFile file(path);
  Json json(file.stream());
  std::fputc('{', file.stream());
  json.Open("machine", '{');
  json.String("cpu", CpuName());
  json.Number("threads", std::thread::hardware_concurrency());
  json.String("simd", SimdTargetName());
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%d", std::gmtime(&now));
  json.String("date", date);
  json.Close('}');
  json.Open("settings", '{');
  json.Bool("quick", quick);
  json.Number("fit_samples", static_cast<double>(settings.fit_samples));
  json.Number("runs", settings.runs);
  json.Number("run_samples", static_cast<double>(settings.run_samples));
  json.Number("run_seconds", settings.run_seconds);
  json.Number("wrap_samples", static_cast<double>(settings.wrap_samples));
  json.Number("wrap_runs", settings.wrap_runs);
  json.Close('}');
  std::fprintf(stderr, "rows:\n");
  json.Open("rows", '[');
  for (const Config& c : Rows(quick)) MeasureRow(json, c, settings);
  json.Close(']');
  std::fprintf(stderr, "pool wrap, acceptance, memory\n");
  PoolWrap(json, settings, quick);
  Acceptance(json, quick);
  Memory(json, quick);
  std::fputs("}\n", file.stream());
  file.Commit();
  std::fprintf(stderr, "wrote %s\n", path.c_str());
  return 0;
}

}  // namespace
}  // namespace shs::peers

int main(int argc, char** argv) {
  try {
    return shs::peers::Main(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "trade_accuracy: error: %s\n", e.what());
    return 1;
  }
}
