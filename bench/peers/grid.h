// Pieces the piecewise-constant peers share: a regular grid over (cos theta, phi), which is
// equal-area, its cells' exact overlap with a chi-square grid, Vose's alias table, and the
// factories the Method registry calls.
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <span>
#include <vector>

#include "peers/method.h"
#include "shs/basis.h"
#include "shs/stats.h"

namespace shs::peers {

// rows bands of equal width in z from z_top = 1 down to z_bottom (-1 or 0), columns in phi;
// cell (r, c) is index r * columns + c, like shs::DirectionGrid.
struct RegularGrid {
  Domain domain = Domain::kSphere;
  int rows = 1, columns = 1;

  double z_bottom() const { return domain == Domain::kSphere ? -1.0 : 0.0; }
  double dz() const { return (1 - z_bottom()) / rows; }
  double dphi() const { return 2 * std::numbers::pi / columns; }
  size_t cells() const { return static_cast<size_t>(rows) * columns; }
  double cell_area() const { return dz() * dphi(); }
  // The cell holding w, clamped onto the grid.
  size_t Cell(const Vector3d& w) const;
};

// The direction at height z and azimuth phi.
inline Vector3d Direction(double z, double phi) {
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// total times the probability of each cell of `target` for a distribution that puts
// probability[k] on cell k of `source`, uniformly within it: exact, by the overlap of bands
// and of azimuth intervals.
std::vector<double> OverlapCounts(const RegularGrid& source, std::span<const double> probability,
                                  const DirectionGrid& target, double total);

// Vose's alias table over non-negative weights (not all zero): slot j keeps j when the low
// 32 bits of a uniform word fall below threshold[j], else takes alias[j].
struct AliasTable {
  std::vector<uint64_t> threshold;
  std::vector<uint32_t> alias;

  void Build(std::span<const double> weights);
  // One uniform 64-bit word: the high half picks the slot, the low half decides.
  uint32_t Pick(uint64_t bits) const {
    const auto slot =
        static_cast<uint32_t>(((bits >> 32) * static_cast<uint64_t>(alias.size())) >> 32);
    return (bits & 0xFFFFFFFFull) < threshold[slot] ? slot : alias[slot];
  }
};

std::unique_ptr<Method> MakeEngine(const MethodOptions& options, bool exact);
std::unique_ptr<Method> MakeNaive(const MethodOptions& options);
std::unique_ptr<Method> MakeTabulated(const MethodOptions& options, bool alias);
std::unique_ptr<Method> MakeHierarchical(const MethodOptions& options);
std::unique_ptr<Method> MakeRejection(const MethodOptions& options);

// Checks a coefficient vector's size and values for `where`, throwing shs::Error.
void CheckCoefficients(const char* where, int degree, std::span<const double> coeffs);

}  // namespace shs::peers
