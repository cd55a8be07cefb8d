#include "recurrence.h"

#include <cmath>
#include <numbers>
#include <vector>

#include "simd/basis.h"

namespace shs::simd {
namespace {

template <typename T>
struct Table {
  std::vector<T> a, ab, pole;

  explicit Table(int degree) {
    // Zeros past the end: EvalDensityOne reads a vector from the start of the last row.
    const size_t size = TriangleIndex(degree, degree) + 1;
    a.resize(size + kOneDirectionPadding);
    ab.resize(size + kOneDirectionPadding);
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
      for (int l = m + 1; l <= degree; ++l) {
        const long double l2 = static_cast<long double>(l) * l,
                          m2 = static_cast<long double>(m) * m;
        const long double alm = std::sqrt((4.0L * l2 - 1.0L) / (l2 - m2));
        const long double lm1 = l - 1.0L;
        const long double blm =
            l == m + 1 ? 0.0L : std::sqrt((lm1 * lm1 - m2) / (4.0L * lm1 * lm1 - 1.0L));
        a[TriangleIndex(l, m)] = static_cast<T>(alm);
        ab[TriangleIndex(l, m)] = static_cast<T>(alm * blm);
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
    return {small.a.data(), small.ab.data(), small.pole.data()};
  }
  static const Table<T> large(kMaxDegree<T>);
  return {large.a.data(), large.ab.data(), large.pole.data()};
}

template Recurrence<float> RecurrenceFor<float>(int);
template Recurrence<double> RecurrenceFor<double>(int);

}  // namespace shs::simd
