// Scalar twin of the tent draws: tent-inl.h one draw at a time, in double and libm.
#include <algorithm>
#include <cmath>

#include "shs/rng.h"
#include "simd/directions.h"
#include "simd/tent.h"

namespace shs::simd {
namespace {

double Triangle(double w) { return w < 0.5 ? std::sqrt(2 * w) - 1 : 1 - std::sqrt(2 - 2 * w); }

// g at the draw of node (ring, azimuth) with offsets (tu, tv): the blend of its cell's corners.
double Blend(const TentGrid& grid, int ring, int azimuth, double tu, double tv) {
  int i = tu < 0 ? ring - 1 : ring, j = tv < 0 ? azimuth - 1 : azimuth;
  double s = tu < 0 ? tu + 1 : tu;
  const double t = tv < 0 ? tv + 1 : tv;
  if (i > grid.rings - 1) i = grid.rings - 1, s = 1;
  if (j < 0) j += grid.azimuths;
  const int j1 = j + 1 == grid.azimuths ? 0 : j + 1;
  const double* lower = grid.values + static_cast<size_t>(i) * grid.azimuths;
  const double* upper = lower + grid.azimuths;
  const double low = lower[j] + t * (lower[j1] - lower[j]);
  const double high = upper[j] + t * (upper[j1] - upper[j]);
  return low + s * (high - low);
}

}  // namespace

void TentSamplesScalar(bool hemisphere, bool hashed, const TentGrid& grid, size_t n,
                       const uint32_t* picked, const uint64_t* a, const uint64_t* b, double* x,
                       double* y, double* z, double* g) {
  const int rings = grid.rings, azimuths = grid.azimuths;
  for (size_t k = 0; k < n; ++k) {
    const double wu = UnitDouble(hashed ? Mix64(a[k]) : a[k]);
    const double wv = UnitDouble(hashed ? Mix64(a[k] + kGoldenGamma) : b[k]);
    const auto node = static_cast<int>(picked[k]);
    const int ring = node / azimuths, azimuth = node % azimuths;
    double tu = Triangle(wu);
    if (ring == 0) tu = std::fabs(tu);
    if (ring == rings) tu = -std::fabs(tu);
    const double tv = Triangle(wv);
    const double u = std::clamp((ring + tu) / rings, 0.0, 1.0);
    double v = (azimuth + tv) / azimuths;
    if (v < 0) v += 1;
    if (v >= 1) v -= 1;
    MapDirectionsScalar<double>(hemisphere, 1, &u, &v, x + k, y + k, z + k);
    if (g != nullptr) g[k] = Blend(grid, ring, azimuth, tu, tv);
  }
}

}  // namespace shs::simd
