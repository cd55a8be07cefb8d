// Pieces the piecewise-constant peers share: their cells (shs::DirectionGrid, equal-area in
// (cos theta, phi)) and those cells' exact overlap with a chi-square grid, and the factories
// the Method registry calls. Alias tables are the engine's (proposal/alias_table.h).
#pragma once

#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <span>
#include <vector>

#include "peers/method.h"
#include "shs/basis.h"
#include "shs/sampler.h"
#include "shs/stats.h"

namespace shs::peers {

// The direction at height z and azimuth phi.
inline Vector3d Direction(double z, double phi) {
  const double s = std::sqrt(std::max(0.0, 1 - z * z));
  return {s * std::cos(phi), s * std::sin(phi), z};
}

// total times the probability of each cell of `target` for a distribution that puts
// probability[k] on cell k of `source` (an equal-area grid too), uniformly within it: exact,
// by the overlap of bands and of azimuth intervals.
std::vector<double> OverlapCounts(const DirectionGrid& source, std::span<const double> probability,
                                  const DirectionGrid& target, double total);

// A double sample as the float one the Method interface returns.
inline DirectionSample<float> ToFloat(const DirectionSample<double>& d) {
  return {static_cast<float>(d.x), static_cast<float>(d.y), static_cast<float>(d.z),
          static_cast<float>(d.pdf)};
}

// The Method outputs of peers that draw one sample at a time: draw() returns a
// DirectionSample<double> (a template, not a virtual call, on the per-sample path).
template <class Draw>
void FillSamples(std::span<DirectionSample<float>> out, Draw&& draw) {
  for (DirectionSample<float>& s : out) s = ToFloat(draw());
}
template <class Draw>
void FillDirections(std::span<Vector3f> out, Draw&& draw) {
  for (Vector3f& v : out) {
    const DirectionSample<float> s = ToFloat(draw());
    v = {s.x, s.y, s.z};
  }
}

std::unique_ptr<Method> MakeEngine(const MethodOptions& options, bool exact, Proposal proposal);
std::unique_ptr<Method> MakeNaive(const MethodOptions& options);
std::unique_ptr<Method> MakeTabulated(const MethodOptions& options, bool alias);
std::unique_ptr<Method> MakeBilinear(const MethodOptions& options);
std::unique_ptr<Method> MakeHierarchical(const MethodOptions& options);
std::unique_ptr<Method> MakeRejection(const MethodOptions& options);

// Checks a coefficient vector's size and values for `where`, throwing shs::Error.
void CheckCoefficients(const char* where, int degree, std::span<const double> coeffs);

}  // namespace shs::peers
