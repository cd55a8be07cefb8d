#include "recurrence.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "simd/basis.h"

namespace shs::simd {
namespace {

template <typename T>
struct Table {
  std::vector<T> a, ab, pole, ua, kappa;

  explicit Table(int degree) {
    // Zeros past the end: EvalDensityOne reads a vector from the start of the last row.
    const size_t size = TriangleIndex(degree, degree) + 1;
    a.resize(size + kOneDirectionPadding);
    ab.resize(size + kOneDirectionPadding);
    ua.resize(size);
    kappa.resize(size);
    pole.resize(static_cast<size_t>(degree) + 1);
    for (int l = 0; l <= degree; ++l) {
      pole[l] = static_cast<T>(std::sqrt((2.0L * l + 1) / (4 * std::numbers::pi_v<long double>)));
    }
    // Long double keeps the start product's rounding below double's ulp even at m = 1000.
    long double qmm = 1.0L / std::sqrt(4.0L * std::numbers::pi_v<long double>);
    for (int m = 0; m <= degree; ++m) {
      if (m > 0) qmm *= std::sqrt((2.0L * m + 1.0L) / (2.0L * m));
      const long double sqrt2 = m > 0 ? std::numbers::sqrt2_v<long double> : 1.0L;
      a[TriangleIndex(m, m)] = static_cast<T>(qmm * sqrt2);
      ab[TriangleIndex(m, m)] = 0;
      ua[TriangleIndex(m, m)] = a[TriangleIndex(m, m)];
      kappa[TriangleIndex(m, m)] = 1;
      long double k2 = 1, k1 = 1;  // the unit-lag scales kappa_{l-2}, kappa_{l-1}
      for (int l = m + 1; l <= degree; ++l) {
        const long double l2 = static_cast<long double>(l) * l,
                          m2 = static_cast<long double>(m) * m;
        const long double alm = std::sqrt((4.0L * l2 - 1.0L) / (l2 - m2));
        const long double lm1 = l - 1.0L;
        const long double blm =
            l == m + 1 ? 0.0L : std::sqrt((lm1 * lm1 - m2) / (4.0L * lm1 * lm1 - 1.0L));
        a[TriangleIndex(l, m)] = static_cast<T>(alm);
        ab[TriangleIndex(l, m)] = static_cast<T>(alm * blm);
        // The unit-lag form (recurrence.h), in long double from the exact ratios.
        const long double k = l == m + 1 ? 1.0L : alm * blm * k2;
        ua[TriangleIndex(l, m)] = static_cast<T>(alm * k1 / k);
        kappa[TriangleIndex(l, m)] = static_cast<T>(k);
        k2 = k1;
        k1 = k;
      }
    }
  }
};

// Two tiers, so that a process working at low degree never builds the 8 MB table of L = 1000.
constexpr int kSmallDegree = 128;

}  // namespace

template <typename T>
Recurrence<T> RecurrenceFor(int degree) {
  if (degree <= kSmallDegree) {
    static const Table<T> small(kSmallDegree);
    return {small.a.data(), small.ab.data(), small.pole.data(), small.ua.data(),
            small.kappa.data()};
  }
  static const Table<T> large(kMaxDegree<T>);
  return {large.a.data(), large.ab.data(), large.pole.data(), large.ua.data(), large.kappa.data()};
}

template <typename T>
void MakeDensityColumns(int degree, const double* coeffs, T* columns) {
  const Recurrence<double> rec = RecurrenceFor<double>(degree);
  T* cos = columns;
  T* sin = columns + DensityColumnsSize(degree) / 2;
  for (int l = 0; l <= degree; ++l) {
    const size_t center = static_cast<size_t>(l) * static_cast<size_t>(l + 1);
    cos[TriangleIndex(l, 0)] = static_cast<T>(coeffs[center]);
    sin[TriangleIndex(l, 0)] = 0;
    for (int m = 1; m <= l; ++m) {
      const size_t tri = TriangleIndex(l, m), um = static_cast<size_t>(m);
      cos[tri] = static_cast<T>(coeffs[center + um] * rec.kappa[tri]);
      sin[tri] = static_cast<T>(coeffs[center - um] * rec.kappa[tri]);
    }
  }
}

template void MakeDensityColumns<float>(int, const double*, float*);
template void MakeDensityColumns<double>(int, const double*, double*);
template Recurrence<float> RecurrenceFor<float>(int);
template Recurrence<double> RecurrenceFor<double>(int);

}  // namespace shs::simd
