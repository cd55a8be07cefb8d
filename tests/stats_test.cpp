// The chi-square machinery itself: p-values against Boost.Math, merging of sparse cells, the
// equal-area grid and expected counts of known densities.
#include "shs/stats.h"

#include <gtest/gtest.h>

#include <boost/math/special_functions/gamma.hpp>
#include <cmath>
#include <numbers>
#include <vector>

namespace shs {
namespace {

TEST(ChiSquare, PValuesAgreeWithBoost) {
  for (int dof : {1, 2, 5, 31, 200, 511, 4000}) {
    for (double ratio : {0.1, 0.5, 0.9, 1.0, 1.1, 1.5, 3.0}) {
      const double x = ratio * dof;
      const double expected = boost::math::gamma_q(dof / 2.0, x / 2);
      EXPECT_NEAR(ChiSquarePValue(x, dof), expected, 1e-12 + 1e-10 * expected)
          << "dof " << dof << " x " << x;
    }
  }
  EXPECT_EQ(ChiSquarePValue(0, 10), 1.0);
  EXPECT_EQ(ChiSquarePValue(5, 0), 1.0);
}

TEST(ChiSquare, MergesCellsExpectingFewerThanFive) {
  const std::vector<double> observed = {1, 2, 3, 10, 0, 1};
  const std::vector<double> expected = {2, 2, 2, 10, 0.5, 0.5};
  const ChiSquareResult r = PearsonChiSquare(observed, expected);
  // Cells {1,2,3} -> (6, 6); {10} -> (10, 10); remainder {0, 1} joins the last: (11, 11).
  EXPECT_EQ(r.dof, 1);
  EXPECT_NEAR(r.statistic, 0.0, 1e-12);
}

TEST(DirectionGrid, CellsHaveEqualArea) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const DirectionGrid grid{domain, 8, 16};
    const auto uniform = [&](size_t n, const double*, const double*, const double*, double* out) {
      for (size_t k = 0; k < n; ++k) out[k] = 1 / DomainArea(domain);
    };
    for (double c : ExpectedCounts(grid, uniform, 128.0)) EXPECT_NEAR(c, 1.0, 1e-12);
    EXPECT_EQ(grid.Cell(0, 0, 1), 0u);
    EXPECT_EQ(grid.Cell(1, -1e-12, domain == Domain::kSphere ? -1 : 0), grid.cells() - 1);
  }
}

TEST(DirectionGrid, ExpectedCountsIntegrateASmoothDensity) {
  // p = 3 z^2 / 4pi integrates to 1 over the sphere, and 3 z^2 / 2pi over the hemisphere.
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const DirectionGrid grid{domain, 8, 4};
    const double norm = domain == Domain::kSphere ? 4 * std::numbers::pi : 2 * std::numbers::pi;
    const auto p = [&](size_t n, const double*, const double*, const double* z, double* out) {
      for (size_t k = 0; k < n; ++k) out[k] = 3 * z[k] * z[k] / norm;
    };
    double total = 0;
    for (double c : ExpectedCounts(grid, p, 1.0)) total += c;
    EXPECT_NEAR(total, 1.0, 1e-13);
  }
}

}  // namespace
}  // namespace shs
