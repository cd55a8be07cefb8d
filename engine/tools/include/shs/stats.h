// Goodness of fit of direction samples, as pbrt and Mitsuba test their samplers (engine/DESIGN.md
// section 6): bin on an equal-area grid (cos theta x phi), integrate the target over every
// cell, merge cells expecting fewer than 5, and run Pearson's chi-square test.
#pragma once

#include <cstdint>
#include <functional>
#include <numbers>
#include <span>
#include <vector>

#include "shs/basis.h"
#include "shs/export.h"

namespace shs {

struct SHS_API ChiSquareResult {
  double statistic = 0;
  int dof = 0;
  double p_value = 1;
};

// P(X >= statistic) for X chi-square distributed with dof degrees of freedom: the regularized
// upper incomplete gamma function Q(dof / 2, statistic / 2), to about 1e-14 relative.
SHS_API double ChiSquarePValue(double statistic, int dof);

// Pearson's test of observed against expected counts (same total), after merging cells in
// order until each expects at least 5 (a remainder joins the last merged cell).
SHS_API ChiSquareResult PearsonChiSquare(std::span<const double> observed,
                                         std::span<const double> expected);

// An equal-area grid over the domain: `rows` bands of equal width in cos theta, `columns`
// in phi. Cell index row * columns + column, row 0 at the top (cos theta = 1).
struct SHS_API DirectionGrid {
  Domain domain = Domain::kSphere;
  int rows = 16, columns = 32;

  size_t cells() const { return static_cast<size_t>(rows) * columns; }
  size_t Cell(double x, double y, double z) const;
  // A band's height in cos theta, a column's width in phi, and every cell's solid angle.
  double dz() const { return (domain == Domain::kSphere ? 2.0 : 1.0) / rows; }
  double dphi() const { return 2 * std::numbers::pi / columns; }
  double cell_area() const { return dz() * dphi(); }
};

// Counts of directions per cell.
SHS_API std::vector<double> Histogram(const DirectionGrid& grid, std::span<const Vector3d> w);

// A density over directions, evaluated for a batch (x, y, z all of length n) into out.
using BatchDensity =
    std::function<void(size_t n, const double* x, const double* y, const double* z, double* out)>;

// total times the integral of `density` over each cell, by a q x q Gauss-Legendre rule per
// cell in (cos theta, phi). Targets like max(f, 0) have kinks where f crosses zero, which
// cost such rules their high order: at q = 8 the cells along the kink are off enough to add
// ~25 to a chi-square statistic per million samples; at 16 that falls below 1 per 4 million.
SHS_API std::vector<double> ExpectedCounts(const DirectionGrid& grid, const BatchDensity& density,
                                           double total, int q = 16);

}  // namespace shs
