// Pieces the piecewise-constant peers share: their cells (shs::DirectionGrid, equal-area in
// (cos theta, phi)) and those cells' exact overlap with a chi-square grid, and the factories
// the Method registry calls. Alias tables are the engine's (proposal/alias_table.h).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <span>
#include <type_traits>
#include <vector>

#include "peers/method.h"
#include "shs/basis.h"
#include "shs/sampler.h"
#include "shs/stats.h"
#include "simd/directions.h"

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

// A draw in the unit square and its pdf: the direction at (u, v) as the engine maps its
// candidates (z = 1 - 2u on the sphere, 1 - u on the hemisphere; phi = 2 pi v).
struct UnitSquareDraw {
  double u, v, pdf;
};

// The Method outputs of the grid peers: draw() gives a UnitSquareDraw, and the directions of a
// block of them are mapped at once in SIMD lanes (simd::MapDirections, the engine's own
// mapping), as a renderer that batches its draws would: a libm sine and cosine per sample had
// been most of a grid peer's cost per sample.
// Out: DirectionSample<float> or Vector3f.
template <class Out, class Draw>
void FillMapped(bool hemisphere, std::span<Out> out, Draw&& draw) {
  constexpr size_t kBlock = 256;
  double u[kBlock], v[kBlock], pdf[kBlock];
  float x[kBlock], y[kBlock], z[kBlock];
  for (size_t begin = 0; begin < out.size(); begin += kBlock) {
    const size_t n = std::min(kBlock, out.size() - begin);
    for (size_t k = 0; k < n; ++k) {
      const UnitSquareDraw d = draw();
      u[k] = d.u;
      v[k] = d.v;
      pdf[k] = d.pdf;
    }
    simd::MapDirections<float>(hemisphere, n, u, v, x, y, z);
    for (size_t k = 0; k < n; ++k) {
      if constexpr (std::is_same_v<Out, Vector3f>) {
        out[begin + k] = {x[k], y[k], z[k]};
      } else {
        out[begin + k] = {x[k], y[k], z[k], static_cast<float>(pdf[k])};
      }
    }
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
