#include "proposal/bound_grid.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <string>
#include <tuple>

#include "proposal/ring_synthesis.h"
#include "shs/error.h"
#include "validate.h"

namespace shs::detail {
namespace {

struct Syntheses {
  std::vector<double> u;
  RingSynthesis values, polar;
};

// Rounded to float up (B) or down (S), so that the bounds stay bounds: nudged by 2^-22 of their
// size (twice float's rounding) and by float's least normal, then rounded to nearest.
float Up(double x) { return static_cast<float>(x + std::fabs(x) * 0x1p-22 + 0x1p-126); }
float Down(double x) { return static_cast<float>(x - std::fabs(x) * 0x1p-22 - 0x1p-126); }

std::vector<double> RingUniforms(int rings) {
  std::vector<double> u(static_cast<size_t>(rings) + 1);
  for (size_t i = 0; i < u.size(); ++i) {
    u[i] = 0.5 * (1 - std::cos(std::numbers::pi * static_cast<double>(i) / rings));
  }
  u.back() = 1;
  return u;
}

// The nodes' syntheses, per domain, degree and ring count, made once and kept.
const Syntheses& NodeSyntheses(Domain domain, int degree, int rings) {
  static std::mutex mutex;
  static std::map<std::tuple<Domain, int, int>, std::unique_ptr<const Syntheses>> cache;
  const std::lock_guard<std::mutex> lock(mutex);
  auto& entry = cache[{domain, degree, rings}];
  if (!entry) {
    std::vector<double> u = RingUniforms(rings), phi(2 * static_cast<size_t>(rings));
    for (size_t j = 0; j < phi.size(); ++j) {
      phi[j] = std::numbers::pi * static_cast<double>(j) / rings;
    }
    entry = std::make_unique<const Syntheses>(
        Syntheses{u, RingSynthesis(domain, degree, u, phi),
                  RingSynthesis(domain, degree, u, phi, RingRows::kPolarSecondDerivative)});
  }
  return *entry;
}

}  // namespace

int MinBoundRings(int degree) {
  return std::max(2, static_cast<int>(std::ceil(std::numbers::pi * degree)));
}

int DefaultBoundRings(int degree) {
  // Above L = 16 a draw's f costs enough that 20% more rings per degree pay for their cells
  // (measured at L = 32: 21.0 against 19.9 M samples/s with pdf, twice in a row; at L = 16 the
  // 3% gain did not pay the 44% more cells' setup).
  const int per_degree = degree > 16 ? 12 : 10;
  static_assert(12 * (kMaxBoundDegree + 1) <= kMostBoundRings);  // within range to degree 64
  return std::max(MinBoundRings(degree), per_degree * (degree + 1));
}

void CheckBoundGrid(int degree, int rings) {
  if (degree > kMaxBoundDegree) {
    Fail(ErrorCode::kUnsupported, "Density",
         "the bound proposal goes up to degree " + std::to_string(kMaxBoundDegree) + ", not " +
             std::to_string(degree));
  }
  if (rings < MinBoundRings(degree) || rings > kMostBoundRings) {
    Fail(ErrorCode::kInvalidArgument, "Density",
         "bound_rings " + std::to_string(rings) + " is outside [" +
             std::to_string(MinBoundRings(degree)) + ", " + std::to_string(kMostBoundRings) +
             "] for degree " + std::to_string(degree) + " (the margin needs pi / R <= 1 / L)");
  }
}

BoundCells MakeBoundCells(Domain domain, int degree, int rings, std::span<const double> coeffs,
                          double margin_scale) {
  CheckBoundGrid(degree, rings);
  const Syntheses& synthesis = NodeSyntheses(domain, degree, rings);
  const auto r = static_cast<size_t>(rings), p = 2 * r, nodes = (r + 1) * p;
  // The nodes' values in the thread's scratch, kept between vectors: fresh pages would cost
  // more than the syntheses at 10^5 nodes.
  thread_local std::vector<double> scratch;
  scratch.resize(3 * nodes);
  const std::span<double> f(scratch.data(), nodes), ftt(scratch.data() + nodes, nodes),
      fpp(scratch.data() + 2 * nodes, nodes);
  std::vector<double> scaled(coeffs.begin(), coeffs.end());
  synthesis.values.Evaluate(coeffs, f);
  synthesis.polar.Evaluate(coeffs, ftt);
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) scaled[BasisIndex(l, m)] *= -static_cast<double>(m) * m;
  }
  synthesis.values.Evaluate(scaled, fpp);
  const double h = std::numbers::pi / rings, hl = h * degree;
  double node_max = 0;
  for (double v : f) node_max = std::max(node_max, std::fabs(v));
  BoundCells cells;
  cells.rings = rings;
  cells.azimuths = static_cast<int>(p);
  cells.u = synthesis.u;
  cells.largest = node_max / (1 - hl * hl / 4);
  const double l4m = std::pow(degree, 4) * cells.largest;  // L^4 M
  const double rounding = (1e-6 + 1e-7 * degree) * cells.largest;
  cells.upper.resize(r * p);
  cells.lower.resize(r * p);
  const double h2 = margin_scale * h * h / 8, fourth = h * h * l4m / 2;
  for (size_t i = 0; i < r; ++i) {
    const double* f0 = f.data() + i * p;
    const double* t0 = ftt.data() + i * p;
    const double* p0 = fpp.data() + i * p;
    float* upper = cells.upper.data() + i * p;
    float* lower = cells.lower.data() + i * p;
    // Cell (i, j) has corners j and j1 on rings i and i + 1; the loop without the wrap (j1 =
    // j + 1) vectorizes.
    const auto cell = [&](size_t j, size_t j1) {
      const double att = std::max(std::max(std::fabs(t0[j]), std::fabs(t0[j1])),
                                  std::max(std::fabs(t0[p + j]), std::fabs(t0[p + j1])));
      const double app = std::max(std::max(std::fabs(p0[j]), std::fabs(p0[j1])),
                                  std::max(std::fabs(p0[p + j]), std::fabs(p0[p + j1])));
      const double eps = h2 * (att + app + fourth) + rounding;
      const double high = std::max(std::max(f0[j], f0[j1]), std::max(f0[p + j], f0[p + j1]));
      const double low = std::min(std::min(f0[j], f0[j1]), std::min(f0[p + j], f0[p + j1]));
      upper[j] = Up(std::max(0.0, high + eps));
      lower[j] = Down(low - eps);
    };
    for (size_t j = 0; j + 1 < p; ++j) cell(j, j + 1);
    cell(p - 1, 0);
  }
  return cells;
}

}  // namespace shs::detail
