// Basis evaluation: the scalar twin (one direction at a time), the SIMD batch kernels (all
// values stored), the fused f/g kernels, and the polar reference. items_per_second counts
// directions; each family runs at L = 1, 2, 4, 8, 16, 32.
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include "shs/basis.h"
#include "simd/basis.h"
#include "simd/series.h"

namespace shs {
namespace {

constexpr size_t kBatch = 256;
constexpr size_t kStride = kBatch + 16;  // padded rows: a 1 KiB stride aliases cache sets

template <typename T>
struct Directions {
  std::vector<T> x, y, z;
  Directions() {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (size_t k = 0; k < kBatch; ++k) {
      const double zz = 1 - 2 * u(rng), phi = 2 * std::numbers::pi * u(rng);
      const double r = std::sqrt(1 - zz * zz);
      x.push_back(static_cast<T>(r * std::cos(phi)));
      y.push_back(static_cast<T>(r * std::sin(phi)));
      z.push_back(static_cast<T>(zz));
    }
  }
};

void SetCounters(benchmark::State& state, int degree, size_t directions_per_iteration) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * directions_per_iteration));
  state.counters["values"] = BasisCount(degree);
}

template <typename T>
void BM_BasisScalar(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<T> w;
  std::vector<T> out(static_cast<size_t>(BasisCount(degree)) * kBatch);
  for (auto _ : state) {
    for (size_t k = 0; k < kBatch; ++k) {
      simd::EvalBasisScalar<T>(false, degree, w.x[k], w.y[k], w.z[k],
                               out.data() + k * BasisCount(degree));
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, degree, kBatch);
}

template <typename T>
void BM_BasisSimd(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<T> w;
  std::vector<T> out(static_cast<size_t>(BasisCount(degree)) * kStride);
  for (auto _ : state) {
    EvalBasisBatch<T>(Domain::kSphere, degree, {w.x, w.y, w.z}, out, kStride);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, degree, kBatch);
}

// The same with rows exactly 1 KiB apart (float, 256 directions): what padding avoids.
void BM_BasisSimdAliasedRows(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<float> w;
  std::vector<float> out(static_cast<size_t>(BasisCount(degree)) * kBatch);
  for (auto _ : state) {
    EvalBasisBatch<float>(Domain::kSphere, degree, {w.x, w.y, w.z}, out, kBatch);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  SetCounters(state, degree, kBatch);
}

template <typename T>
void BM_DensityProposalSimd(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<T> w;
  std::vector<T> coeffs(static_cast<size_t>(BasisCount(degree)), T(0.1)), f(kBatch), g(kBatch);
  coeffs[0] = 1;
  for (auto _ : state) {
    EvalDensityProposal<T>(Domain::kSphere, degree, coeffs, {w.x, w.y, w.z}, f, g);
    benchmark::DoNotOptimize(f.data());
    benchmark::DoNotOptimize(g.data());
  }
  SetCounters(state, degree, kBatch);
}

// f alone (the bound proposal's kernel), from its prepared columns.
template <typename T>
void BM_DensitySimd(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<T> w;
  std::vector<double> coeffs(static_cast<size_t>(BasisCount(degree)), 0.1);
  coeffs[0] = 1;
  std::vector<T> columns(simd::DensityColumnsSize(degree)), f(kBatch);
  simd::MakeDensityColumns<T>(degree, coeffs.data(), columns.data());
  for (auto _ : state) {
    simd::EvalDensity<T>(false, degree, columns.data(), kBatch, w.x.data(), w.y.data(), w.z.data(),
                         f.data());
    benchmark::DoNotOptimize(f.data());
  }
  SetCounters(state, degree, kBatch);
}

template <typename T>
void BM_DensityProposalScalar(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<T> w;
  std::vector<T> coeffs(static_cast<size_t>(BasisCount(degree)), T(0.1));
  coeffs[0] = 1;
  T f = 0, g = 0;
  for (auto _ : state) {
    for (size_t k = 0; k < kBatch; ++k) {
      simd::EvalDensityProposalScalar<T>(false, degree, coeffs.data(), w.x[k], w.y[k], w.z[k], &f,
                                         &g);
      benchmark::DoNotOptimize(f);
      benchmark::DoNotOptimize(g);
    }
  }
  SetCounters(state, degree, kBatch);
}

void BM_BasisReference(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<double> w;
  std::vector<double> out(static_cast<size_t>(BasisCount(degree)));
  size_t k = 0;
  for (auto _ : state) {
    EvalBasisReference<double>(Domain::kSphere, degree, Vector3d{w.x[k], w.y[k], w.z[k]}, out);
    benchmark::DoNotOptimize(out.data());
    k = (k + 1) % kBatch;
  }
  SetCounters(state, degree, 1);
}

// simd::EvalDensityOne alone, without Density::PDF's checks and calls: <degree>/<what>, what
// 0 f alone, 1 f and the lobes' g, 2 f and a mixture's g.
void BM_DensityOne(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const int what = static_cast<int>(state.range(1));
  const Directions<double> w;
  const size_t pad = simd::kOneDirectionPadding, count = static_cast<size_t>(BasisCount(degree));
  std::vector<double> c(count + 2 * pad, 0.0), b(count + 2 * pad, 0.0);
  for (size_t i = 0; i < count; ++i) {
    c[pad + i] = i == 0 ? 1.0 : 0.3 * std::sin(static_cast<double>(i));
    b[pad + i] = std::fabs(c[pad + i]);
  }
  size_t k = 0;
  double f = 0, g = 0;
  for (auto _ : state) {
    simd::EvalDensityOne(false, degree, c.data() + pad, what == 2 ? b.data() + pad : nullptr,
                         w.x[k], w.y[k], w.z[k], &f, what == 0 ? nullptr : &g);
    benchmark::DoNotOptimize(f);
    benchmark::DoNotOptimize(g);
    k = (k + 1) % kBatch;
  }
  SetCounters(state, degree, 1);
}

// simd::EvalOrderSeries alone through the entry a density keeps, f only, from the series of
// BM_DensityOne's coefficients.
void BM_OrderSeries(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<double> w;
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)));
  for (size_t i = 0; i < c.size(); ++i)
    c[i] = i == 0 ? 1.0 : 0.3 * std::sin(static_cast<double>(i));
  std::vector<double> series(simd::OrderSeriesSize(degree));
  simd::MakeOrderSeries(false, degree, c.data(), series.data());
  const simd::OrderSeriesFunction eval = simd::DispatchedOrderSeries(degree);
  size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(eval(false, degree, series.data(), w.x[k], w.y[k], w.z[k]));
    k = (k + 1) % kBatch;
  }
  SetCounters(state, degree, 1);
}

// simd::EvalOrderLobes alone, the same way: the signed lobes' f and g.
void BM_OrderLobes(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  const Directions<double> w;
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)));
  for (size_t i = 0; i < c.size(); ++i)
    c[i] = i == 0 ? 1.0 : 0.3 * std::sin(static_cast<double>(i));
  std::vector<double> lobes(simd::OrderLobesSize(degree));
  simd::MakeOrderLobes(false, degree, c.data(), lobes.data());
  const simd::OrderLobesFunction eval = simd::DispatchedOrderLobes(degree);
  size_t k = 0;
  for (auto _ : state) {
    const simd::LobesFG fg = eval(false, degree, lobes.data(), w.x[k], w.y[k], w.z[k]);
    benchmark::DoNotOptimize(fg.f);
    benchmark::DoNotOptimize(fg.g);
    k = (k + 1) % kBatch;
  }
  SetCounters(state, degree, 1);
}

// The series' setup, once per coefficient vector.
void BM_OrderSeriesSetup(benchmark::State& state) {
  const int degree = static_cast<int>(state.range(0));
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)), 0.25);
  std::vector<double> series(simd::OrderSeriesSize(degree));
  for (auto _ : state) {
    simd::MakeOrderSeries(false, degree, c.data(), series.data());
    benchmark::DoNotOptimize(series.data());
  }
}

void Degrees(benchmark::internal::Benchmark* b) {
  for (int degree : {1, 2, 4, 8, 16, 32}) b->Arg(degree);
}

BENCHMARK(BM_BasisScalar<float>)->Apply(Degrees);
BENCHMARK(BM_BasisScalar<double>)->Apply(Degrees);
BENCHMARK(BM_BasisSimd<float>)->Apply(Degrees);
BENCHMARK(BM_BasisSimd<double>)->Apply(Degrees);
BENCHMARK(BM_BasisSimdAliasedRows)->Apply(Degrees);
BENCHMARK(BM_DensityProposalScalar<float>)->Apply(Degrees);
BENCHMARK(BM_DensityProposalScalar<double>)->Apply(Degrees);
BENCHMARK(BM_DensityProposalSimd<float>)->Apply(Degrees);
BENCHMARK(BM_DensityProposalSimd<double>)->Apply(Degrees);
BENCHMARK(BM_DensitySimd<float>)->Apply(Degrees);
BENCHMARK(BM_DensitySimd<double>)->Apply(Degrees);
BENCHMARK(BM_BasisReference)->Apply(Degrees);
BENCHMARK(BM_DensityOne)->ArgsProduct({{0, 1, 2, 4, 8, 16}, {0, 1, 2}});
BENCHMARK(BM_OrderSeries)->DenseRange(0, 16, 1);
BENCHMARK(BM_OrderLobes)->DenseRange(0, 16, 1);
BENCHMARK(BM_OrderSeriesSetup)->Arg(2)->Arg(4)->Arg(8)->Arg(16);

}  // namespace
}  // namespace shs

BENCHMARK_MAIN();
