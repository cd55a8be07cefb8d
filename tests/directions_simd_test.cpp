// The candidate directions of simd/directions.h on every compiled target, plain and hashed,
// split and interleaved, against rng.h's conversions and the scalar map.
#include <gtest/gtest.h>

#include <vector>

#include "hwy/tests/hwy_gtest.h"
#include "shs/rng.h"
#include "simd/directions.h"

namespace shs {
namespace {

class DirectionsTarget : public hwy::TestWithParamTarget {};
HWY_TARGET_INSTANTIATE_TEST_SUITE_P(DirectionsTarget);

// The SIMD directions against the scalar map's, within the lane type's tolerance.
template <typename T>
void ExpectTheScalarMap(const std::vector<T>& x, const std::vector<T>& y, const std::vector<T>& z,
                        const std::vector<double>& ex, const std::vector<double>& ey,
                        const std::vector<double>& ez) {
  const double tol = sizeof(T) == 4 ? 1e-6 : 1e-14;
  for (size_t k = 0; k < ex.size(); ++k) {
    ASSERT_NEAR(x[k], ex[k], tol) << k;
    ASSERT_NEAR(y[k], ey[k], tol) << k;
    ASSERT_NEAR(z[k], ez[k], tol) << k;
  }
}

template <typename T>
void CheckDirections(bool hemisphere, bool hashed) {
  const size_t n = 101;
  CounterRng rng(9, 1);
  std::vector<uint64_t> a(n), b(n);
  for (size_t k = 0; k < n; ++k) a[k] = rng.Next(), b[k] = rng.Next();
  std::vector<T> x(n), y(n), z(n), xyz(3 * n);
  simd::CandidateDirections<T>(hemisphere, hashed, n, a.data(), b.data(), x.data(), y.data(),
                               z.data());
  simd::CandidateDirectionsInterleaved<T>(hemisphere, hashed, n, a.data(), b.data(), xyz.data());
  // The scalar path: rng.h's hash and unit conversion, then the scalar map in double.
  std::vector<double> u(n), v(n), ex(n), ey(n), ez(n);
  for (size_t k = 0; k < n; ++k) {
    u[k] = UnitDouble(hashed ? Mix64(a[k]) : a[k]);
    v[k] = UnitDouble(hashed ? Mix64(a[k] + kGoldenGamma) : b[k]);
  }
  simd::MapDirectionsScalar<double>(hemisphere, n, u.data(), v.data(), ex.data(), ey.data(),
                                    ez.data());
  ExpectTheScalarMap(x, y, z, ex, ey, ez);
  const double tol = sizeof(T) == 4 ? 1e-6 : 1e-14;
  for (size_t k = 0; k < n; ++k) {
    ASSERT_EQ(xyz[3 * k], x[k]);
    ASSERT_EQ(xyz[3 * k + 1], y[k]);
    ASSERT_EQ(xyz[3 * k + 2], z[k]);
    const double norm2 = double(x[k]) * x[k] + double(y[k]) * y[k] + double(z[k]) * z[k];
    ASSERT_NEAR(norm2, 1.0, 4 * tol);
    if (hemisphere) {
      ASSERT_GE(z[k], 0);
    }
  }
}

TEST_P(DirectionsTarget, CandidateDirectionsMatchTheScalarMap) {
  for (bool hemisphere : {false, true}) {
    for (bool hashed : {false, true}) {
      CheckDirections<float>(hemisphere, hashed);
      CheckDirections<double>(hemisphere, hashed);
    }
  }
}

// MapDirections at given uniforms, the ends of [0, 1] included (a pole, the other pole or the
// rim), against the scalar map.
template <typename T>
void CheckMap(bool hemisphere) {
  const size_t n = 37;  // several vectors and a tail
  std::vector<double> u(n), v(n), ex(n), ey(n), ez(n);
  CounterRng rng(4, 2);
  for (size_t k = 0; k < n; ++k) u[k] = UnitDouble(rng.Next()), v[k] = UnitDouble(rng.Next());
  u[0] = 0, u[1] = 1, v[2] = 0;
  std::vector<T> x(n + 1, T(7)), y(n + 1, T(7)), z(n + 1, T(7));
  simd::MapDirections<T>(hemisphere, n, u.data(), v.data(), x.data(), y.data(), z.data());
  simd::MapDirectionsScalar<double>(hemisphere, n, u.data(), v.data(), ex.data(), ey.data(),
                                    ez.data());
  ExpectTheScalarMap(x, y, z, ex, ey, ez);
  EXPECT_EQ(x[n], T(7));  // nothing written past n
  EXPECT_EQ(z[n], T(7));
}

TEST_P(DirectionsTarget, MapDirectionsMatchesTheScalarMap) {
  for (bool hemisphere : {false, true}) {
    CheckMap<float>(hemisphere);
    CheckMap<double>(hemisphere);
  }
}

// Interleaving equals its scalar twin value for value at every length around the vector width
// (full vectors and tails), and writes nothing past 3n.
template <typename T>
void CheckInterleave() {
  for (size_t n : {0, 1, 2, 3, 7, 8, 9, 15, 16, 17, 31, 33, 64, 100}) {
    std::vector<T> x(n), y(n), z(n);
    CounterRng rng(5, n);
    for (size_t k = 0; k < n; ++k) {
      x[k] = T(UnitDouble(rng.Next())), y[k] = T(-UnitDouble(rng.Next())), z[k] = T(k);
    }
    std::vector<T> got(3 * n + 1, T(7)), want(3 * n + 1, T(7));
    simd::InterleaveDirections<T>(n, x.data(), y.data(), z.data(), got.data());
    simd::InterleaveDirectionsScalar<T>(n, x.data(), y.data(), z.data(), want.data());
    ASSERT_EQ(got, want) << n << " directions";
    ASSERT_EQ(got[3 * n], T(7));
  }
}

TEST_P(DirectionsTarget, InterleaveDirectionsMatchesItsScalarTwin) {
  CheckInterleave<float>();
  CheckInterleave<double>();
}

}  // namespace
}  // namespace shs