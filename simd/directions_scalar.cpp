// The scalar twin of directions-inl.h's mapping, in plain arithmetic and libm.
#include <cmath>
#include <numbers>

#include "simd/directions.h"

namespace shs::simd {

template <typename T>
void MapDirectionsScalar(bool hemisphere, size_t n, const T* u, const T* v, T* x, T* y, T* z) {
  for (size_t k = 0; k < n; ++k) {
    T r;
    if (hemisphere) {
      z[k] = 1 - u[k];
      r = std::sqrt(u[k] * (2 - u[k]));
    } else {
      z[k] = 1 - 2 * u[k];
      r = 2 * std::sqrt(u[k] * (1 - u[k]));
    }
    const T phi = static_cast<T>(2 * std::numbers::pi) * v[k];
    x[k] = r * std::cos(phi);
    y[k] = r * std::sin(phi);
  }
}

template <typename T>
void InterleaveDirectionsScalar(size_t n, const T* x, const T* y, const T* z, T* xyz) {
  for (size_t k = 0; k < n; ++k) {
    xyz[3 * k] = x[k];
    xyz[3 * k + 1] = y[k];
    xyz[3 * k + 2] = z[k];
  }
}

template void InterleaveDirectionsScalar<float>(size_t, const float*, const float*, const float*,
                                                float*);
template void InterleaveDirectionsScalar<double>(size_t, const double*, const double*,
                                                 const double*, double*);
template void MapDirectionsScalar<float>(bool, size_t, const float*, const float*, float*, float*,
                                         float*);
template void MapDirectionsScalar<double>(bool, size_t, const double*, const double*, double*,
                                          double*, double*);

}  // namespace shs::simd
