// `shs report`: accuracy and speed of SH/HSH evaluation on this machine, the default job.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "shs/basis.h"
#include "shs/rng.h"
#include "shs/warp.h"

namespace shs::cli {
namespace {

struct ReportOptions {
  std::vector<int> degrees = {1, 2, 4, 8, 16, 32, 64, 128};
  std::string domain = "both";
  double seconds = 0.03;  // per speed measurement
  int directions = 512;   // for the accuracy columns
};

// Uniform directions from a fixed seed, led by the poles and a rim direction.
std::vector<Vector3d> Directions(Domain domain, int count) {
  std::vector<Vector3d> w = {{0, 0, 1}, {0.6, 0.8, 0}};
  if (domain == Domain::kSphere) w.push_back({0, 0, -1});
  CounterRng rng(2026, 0);
  while (static_cast<int>(w.size()) < count) {
    const Point2d u{UnitDouble(rng.Next()), UnitDouble(rng.Next())};
    w.push_back(SampleUniformDomain(domain, u));
  }
  return w;
}

template <typename T>
struct Batch {
  std::vector<T> x, y, z;
  explicit Batch(const std::vector<Vector3d>& w) {
    for (const Vector3d& v : w) {
      x.push_back(static_cast<T>(v.x));
      y.push_back(static_cast<T>(v.y));
      z.push_back(static_cast<T>(v.z));
    }
  }
  DirectionBatch<T> view() const { return {x, y, z}; }
};

struct Accuracy {
  double error = NAN, unsold = NAN;  // NAN: degree not supported in this precision
};

// Max error / band RMS against the long-double reference, and max relative error of
// Unsold's identity, of the batch evaluator in precision T.
template <typename T>
Accuracy MeasureAccuracy(Domain domain, int degree, const std::vector<Vector3d>& w,
                         const std::vector<long double>& reference) {
  if (degree > kMaxDegree<T>) return {};
  const size_t n = w.size(), count = static_cast<size_t>(BasisCount(degree));
  const Batch<T> batch(w);
  std::vector<T> out(count * n);
  EvalBasisBatch<T>(domain, degree, batch.view(), out);
  Accuracy a{0, 0};
  for (size_t k = 0; k < n; ++k) {
    for (int l = 0; l <= degree; ++l) {
      const double band = (2 * l + 1) / DomainArea(domain);
      double sum = 0;
      for (int m = -l; m <= l; ++m) {
        const size_t i = static_cast<size_t>(BasisIndex(l, m));
        const double v = out[i * n + k];
        a.error =
            std::max(a.error, std::fabs(v - double(reference[k * count + i])) / std::sqrt(band));
        sum += v * v;
      }
      a.unsold = std::max(a.unsold, std::fabs(sum - band) / band);
    }
  }
  return a;
}

// Median over five runs of `work` (which handles `items` directions), each run repeating it
// for a fifth of the budget: millions of directions per second.
template <class Work>
double MeasureRate(double seconds, size_t items, Work&& work) {
  using Clock = std::chrono::steady_clock;
  std::vector<double> rates;
  for (int run = 0; run < 5; ++run) {
    const auto start = Clock::now();
    size_t done = 0;
    double elapsed = 0;
    do {
      work();
      done += items;
      elapsed = std::chrono::duration<double>(Clock::now() - start).count();
    } while (elapsed < seconds / 5);
    rates.push_back(done / elapsed * 1e-6);
  }
  std::nth_element(rates.begin(), rates.begin() + 2, rates.end());
  return rates[2];
}

struct Speed {
  double reference = NAN, scalar = NAN, simd_float = NAN, simd_double = NAN, fused_float = NAN,
         fused_double = NAN;
};

Speed MeasureSpeed(Domain domain, int degree, double seconds) {
  constexpr size_t kBatch = 256, kStride = kBatch + 16;  // padded rows: no cache-set aliasing
  const auto w = Directions(domain, static_cast<int>(kBatch));
  const size_t count = static_cast<size_t>(BasisCount(degree));
  Speed s;
  std::vector<double> one(count);
  size_t next = 0;
  s.reference = MeasureRate(
      seconds, 1, [&] { EvalBasisReference<double>(domain, degree, w[next++ % kBatch], one); });
  const auto run_precision = [&]<typename T>(T, double& simd, double& fused, double* scalar) {
    if (degree > kMaxDegree<T>) return;
    const Batch<T> batch(w);
    std::vector<T> out(count * kStride), coeffs(count, T(0.1)), f(kBatch), g(kBatch), single(count);
    coeffs[0] = 1;
    simd = MeasureRate(seconds, kBatch,
                       [&] { EvalBasisBatch<T>(domain, degree, batch.view(), out, kStride); });
    fused = MeasureRate(seconds, kBatch, [&] {
      EvalDensityProposal<T>(domain, degree, coeffs, batch.view(), f, g);
    });
    if (scalar) {
      *scalar = MeasureRate(seconds, kBatch, [&] {
        for (size_t k = 0; k < kBatch; ++k) {
          EvalBasis<T>(domain, degree, {batch.x[k], batch.y[k], batch.z[k]}, single);
        }
      });
    }
  };
  run_precision(float{}, s.simd_float, s.fused_float, &s.scalar);
  run_precision(double{}, s.simd_double, s.fused_double, nullptr);
  return s;
}

std::string Cell(double value, const char* format) {
  if (std::isnan(value)) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, format, value);
  return buffer;
}

int RunReport(const ReportOptions& o) {
  std::vector<Domain> domains = {Domain::kSphere, Domain::kHemisphere};
  if (o.domain != "both") domains = {o.domain == "sphere" ? Domain::kSphere : Domain::kHemisphere};
  std::printf("shs evaluation report: SIMD target %s, one thread\n\n", SimdTargetName());
  std::printf(
      "Accuracy against a long-double reference, over %d directions (poles, rim, random):\n",
      o.directions);
  std::printf("max |error| / band RMS, and max relative error of Unsold's identity\n");
  std::printf("%-11s %5s %12s %12s %14s %14s\n", "domain", "L", "float", "double", "Unsold float",
              "Unsold double");
  for (Domain domain : domains) {
    for (int degree : o.degrees) {
      const auto w = Directions(domain, degree > 64 ? std::min(o.directions, 64) : o.directions);
      const size_t count = static_cast<size_t>(BasisCount(degree));
      std::vector<long double> reference(count * w.size());
      for (size_t k = 0; k < w.size(); ++k) {
        EvalBasisReference<long double>(
            domain, degree, Vector3<long double>{w[k].x, w[k].y, w[k].z},
            std::span<long double>(reference).subspan(k * count, count));
      }
      const Accuracy f = MeasureAccuracy<float>(domain, degree, w, reference);
      const Accuracy d = MeasureAccuracy<double>(domain, degree, w, reference);
      std::printf("%-11s %5d %12s %12s %14s %14s\n", DomainName(domain), degree,
                  Cell(f.error, "%.1e").c_str(), Cell(d.error, "%.1e").c_str(),
                  Cell(f.unsold, "%.1e").c_str(), Cell(d.unsold, "%.1e").c_str());
    }
  }
  std::printf("\nSpeed in millions of directions per second (median of 5; batches of 256):\n");
  std::printf("%-11s %5s %10s %10s %10s %10s %10s %10s %12s\n", "domain", "L", "reference",
              "scalar f", "SIMD f", "SIMD d", "f/g f", "f/g d", "SIMD/scalar");
  for (Domain domain : domains) {
    for (int degree : o.degrees) {
      const Speed s = MeasureSpeed(domain, degree, o.seconds);
      std::printf("%-11s %5d %10s %10s %10s %10s %10s %10s %12s\n", DomainName(domain), degree,
                  Cell(s.reference, "%.3g").c_str(), Cell(s.scalar, "%.3g").c_str(),
                  Cell(s.simd_float, "%.3g").c_str(), Cell(s.simd_double, "%.3g").c_str(),
                  Cell(s.fused_float, "%.3g").c_str(), Cell(s.fused_double, "%.3g").c_str(),
                  Cell(s.simd_float / s.scalar, "%.1fx").c_str());
    }
  }
  std::printf(
      "\nreference: double, polar recurrence in long double; scalar f: the SIMD kernel's\n"
      "scalar twin in float; SIMD f/d: all (L+1)^2 values stored; f/g: fused density and\n"
      "proposal sums, nothing stored. '-': degree beyond float's range (L > %d).\n",
      kMaxDegree<float>);
  return 0;
}

}  // namespace

Command AddReportCommand(CLI::App& parent) {
  auto options = std::make_shared<ReportOptions>();
  CLI::App* app = parent.add_subcommand(
      "report", "Accuracy and speed of SH/HSH evaluation on this machine (the default job)");
  app->add_option("--degrees", options->degrees, "Degrees to measure")
      ->delimiter(',')
      ->check(Integer())
      ->check(CLI::Range(0, kMaxDegree<double>))
      ->capture_default_str();
  app->add_option("--domain", options->domain, "sphere, hemisphere or both")
      ->check(CLI::IsMember({"sphere", "hemisphere", "both"}))
      ->capture_default_str();
  app->add_option("--seconds", options->seconds, "Time budget per speed measurement")
      ->check(Real())
      ->check(CLI::Range(1e-4, 60.0))
      ->capture_default_str();
  app->add_option("--directions", options->directions, "Directions for the accuracy columns")
      ->check(Integer())
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  return {app, [options] { return RunReport(*options); }};
}

}  // namespace shs::cli
