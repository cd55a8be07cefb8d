#include "shs/stats.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "numerics/quadrature.h"
#include "shs/error.h"

namespace shs {
namespace {

// Q(a, x) = Gamma(a, x) / Gamma(a): by the series of P for x < a + 1, else by Lentz's
// continued fraction for Q, as in every numerical library since Press et al.
double UpperRegularizedGamma(double a, double x) {
  if (x <= 0) return 1;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1 / a, sum = term;
    for (int n = 1; n < 10000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::fabs(term) < std::fabs(sum) * 1e-16) break;
    }
    return 1 - sum * std::exp(log_prefix);
  }
  constexpr double kTiny =
      std::numeric_limits<double>::min() / std::numeric_limits<double>::epsilon();
  double b = x + 1 - a, c = 1 / kTiny, d = 1 / b, h = d;
  for (int n = 1; n < 10000; ++n) {
    const double an = -n * (n - a);
    b += 2;
    d = an * d + b;
    if (std::fabs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::fabs(c) < kTiny) c = kTiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::fabs(delta - 1) < 1e-16) break;
  }
  return std::exp(log_prefix) * h;
}

}  // namespace

double ChiSquarePValue(double statistic, int dof) {
  if (dof <= 0) return 1;
  if (!(statistic >= 0)) return statistic < 0 ? 1 : 0;
  return std::clamp(UpperRegularizedGamma(0.5 * dof, 0.5 * statistic), 0.0, 1.0);
}

ChiSquareResult PearsonChiSquare(std::span<const double> observed,
                                 std::span<const double> expected) {
  if (observed.size() != expected.size()) {
    throw Error(ErrorCode::kInvalidArgument,
                "PearsonChiSquare: " + std::to_string(observed.size()) + " observed cells but " +
                    std::to_string(expected.size()) + " expected");
  }
  std::vector<double> merged_observed, merged_expected;
  double o = 0, e = 0;
  for (size_t i = 0; i < observed.size(); ++i) {
    o += observed[i];
    e += expected[i];
    if (e >= 5) {
      merged_observed.push_back(o);
      merged_expected.push_back(e);
      o = e = 0;
    }
  }
  if (merged_expected.empty()) {
    merged_observed.push_back(o);
    merged_expected.push_back(e);
  } else {
    merged_observed.back() += o;
    merged_expected.back() += e;
  }
  ChiSquareResult result;
  for (size_t i = 0; i < merged_expected.size(); ++i) {
    const double d = merged_observed[i] - merged_expected[i];
    result.statistic +=
        merged_expected[i] > 0 ? d * d / merged_expected[i] : (d != 0 ? HUGE_VAL : 0.0);
  }
  result.dof = static_cast<int>(merged_expected.size()) - 1;
  result.p_value = ChiSquarePValue(result.statistic, result.dof);
  return result;
}

size_t DirectionGrid::Cell(double x, double y, double z) const {
  const double z_lo = domain == Domain::kSphere ? -1.0 : 0.0;
  const double row_f = (1 - std::clamp(z, z_lo, 1.0)) / (1 - z_lo) * rows;
  double phi = std::atan2(y, x);
  if (phi < 0) phi += 2 * std::numbers::pi;
  const double column_f = phi / (2 * std::numbers::pi) * columns;
  const int row = std::min(rows - 1, static_cast<int>(row_f));
  const int column = std::min(columns - 1, static_cast<int>(column_f));
  return static_cast<size_t>(row) * columns + column;
}

std::vector<double> Histogram(const DirectionGrid& grid, std::span<const Vector3d> w) {
  std::vector<double> counts(grid.cells(), 0);
  for (const Vector3d& v : w) counts[grid.Cell(v.x, v.y, v.z)] += 1;
  return counts;
}

std::vector<double> ExpectedCounts(const DirectionGrid& grid, const BatchDensity& density,
                                   double total, int q) {
  const auto rule = detail::GaussLegendre(q);
  const double z_lo = grid.domain == Domain::kSphere ? -1.0 : 0.0;
  const double dz = (1 - z_lo) / grid.rows, dphi = 2 * std::numbers::pi / grid.columns;
  const size_t per_cell = static_cast<size_t>(q) * q;
  std::vector<double> x(per_cell * grid.columns), y(x.size()), z(x.size()), value(x.size());
  std::vector<double> counts(grid.cells(), 0);
  for (int row = 0; row < grid.rows; ++row) {
    // One batch per row of cells.
    size_t k = 0;
    for (int column = 0; column < grid.columns; ++column) {
      for (int a = 0; a < q; ++a) {
        const double zz = 1 - dz * (row + 0.5 * (1 - rule.nodes[a]));
        const double r = std::sqrt(std::max(0.0, 1 - zz * zz));
        for (int b = 0; b < q; ++b, ++k) {
          const double phi = dphi * (column + 0.5 * (1 + rule.nodes[b]));
          x[k] = r * std::cos(phi);
          y[k] = r * std::sin(phi);
          z[k] = zz;
        }
      }
    }
    density(x.size(), x.data(), y.data(), z.data(), value.data());
    k = 0;
    for (int column = 0; column < grid.columns; ++column) {
      double sum = 0;
      for (int a = 0; a < q; ++a) {
        for (int b = 0; b < q; ++b, ++k) sum += rule.weights[a] * rule.weights[b] * value[k];
      }
      counts[static_cast<size_t>(row) * grid.columns + column] = total * sum * 0.25 * dz * dphi;
    }
  }
  return counts;
}

}  // namespace shs
