// The order series' setup (series.h) and the scalar twin of series-inl.h.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <vector>

#include "simd/recurrence.h"
#include "simd/series.h"

namespace shs::simd {
namespace {

// Coefficients of every Q_l^m, l <= max_degree, by the recurrence of recurrence.h in long
// double from the recurrence's own constants, in a basis where times_t multiplies by t. Q_l^m
// has the parity of l - m: only its coefficients k = l - m, l - m - 2, ... down to 0 or 1 are
// kept, in that order or (ascending) the reverse.
struct QTable {
  std::vector<double> values;
  std::vector<size_t> start;  // by TriangleIndex(l, m)

  template <class Multiply>
  QTable(int max_degree, Multiply times_t, bool ascending) {
    const Recurrence<double> rec = RecurrenceFor<double>(max_degree);
    start.resize(TriangleIndex(max_degree, max_degree) + 1);
    for (int m = 0; m <= max_degree; ++m) {
      std::vector<long double> q2, q1(1, rec.a[TriangleIndex(m, m)]), q;
      for (int l = m; l <= max_degree; ++l) {
        const size_t tri = TriangleIndex(l, m);
        if (l > m) {
          q = times_t(q1);
          for (long double& v : q) v *= static_cast<long double>(rec.a[tri]);
          for (size_t k = 0; k < q2.size(); ++k) {
            q[k] -= static_cast<long double>(rec.ab[tri]) * q2[k];
          }
          q2 = q1;
          q1 = q;
        }
        start[tri] = values.size();
        for (int k = l - m; k >= 0; k -= 2) values.push_back(static_cast<double>(q1[k]));
        if (ascending) {
          std::reverse(values.begin() + static_cast<ptrdiff_t>(start[tri]), values.end());
        }
      }
    }
  }
  const double* Of(int l, int m) const { return values.data() + start[TriangleIndex(l, m)]; }
};

// t p(t) of a Chebyshev series p: t T_0 = T_1 and t T_k = (T_{k-1} + T_{k+1}) / 2.
std::vector<long double> TimesT(const std::vector<long double>& p) {
  std::vector<long double> q(p.size() + 1, 0.0L);
  q[1] += p[0];
  for (size_t k = 1; k < p.size(); ++k) {
    q[k - 1] += p[k] / 2;
    q[k + 1] += p[k] / 2;
  }
  return q;
}

// t p(t) of a polynomial p in powers of t.
std::vector<long double> TimesTPower(const std::vector<long double>& p) {
  std::vector<long double> q(p.size() + 1, 0.0L);
  std::copy(p.begin(), p.end(), q.begin() + 1);
  return q;
}

// The Chebyshev coefficients, top first.
const QTable& Table() {
  static const QTable table(kMaxSeriesDegree, TimesT, false);
  return table;
}

// The power coefficients: Q_l^m(t) = t^p sum_j q_j u^j with u = t^2 and p the parity of
// l - m, q_0 first.
const QTable& Powers() {
  static const QTable table(kMaxPowerDegree, TimesTPower, true);
  return table;
}

// Where block `block` starts in a table whose blocks hold `orders` orders each, with one row of
// `row` values per step of the block's lowest order (degree - orders b + 1 of them).
size_t Offset(int degree, int block, int orders, size_t row) {
  size_t offset = 0;
  for (int b = 0; b < block; ++b) offset += row * static_cast<size_t>(degree - orders * b + 1);
  return offset;
}

// The series: four orders (eight series) to a block, one row of eight per coefficient.
size_t BlockOffset(int degree, int block) { return Offset(degree, block, 4, kSeriesLanes); }

// The coefficient of series `part` (0: cos, 1: sin) of order m in band l, the hemisphere's
// sqrt(2) included.
double Coefficient(bool hemisphere, const double* coeffs, int l, int m, int part) {
  const size_t center = static_cast<size_t>(l) * static_cast<size_t>(l + 1);
  const double scale = hemisphere ? std::numbers::sqrt2 : 1.0;
  if (part == 0) return coeffs[center + static_cast<size_t>(m)] * scale;
  return m > 0 ? coeffs[center - static_cast<size_t>(m)] * scale : 0.0;
}

// a b + c, rounded as the twin's target rounds it.
struct Fma {
  Rounding rounding;
  double operator()(double a, double b, double c) const {
    return rounding == Rounding::kFused ? std::fma(a, b, c) : a * b + c;
  }
};

// For every term of the power form, degree <= kMaxPowerDegree: its order m, step k = l - m,
// series part (0: cos, 1: sin), power j of u and value, c_l^{+-m} times Q_l^m's coefficient.
template <class Term>
void ForEachPowerTerm(bool hemisphere, int degree, const double* coeffs, Term term) {
  const QTable& table = Powers();
  for (int m = 0; m <= degree; ++m) {
    for (int l = m; l <= degree; ++l) {
      for (int part = 0; part < 2; ++part) {
        const double c = Coefficient(hemisphere, coeffs, l, m, part);
        for (int j = 0; j <= (l - m) / 2; ++j) term(m, l - m, part, j, c * table.Of(l, m)[j]);
      }
    }
  }
}

// The lane of order m's series `part` in its block's rows.
size_t Lane(int m, int part) { return 2 * static_cast<size_t>(m % 4) + static_cast<size_t>(part); }

// The series' power form: per series the even and odd parts E(u) + t O(u), block rows
// E_{top/2} .. E_0, then O_{(top-1)/2} .. O_0 (as Horner's rule reads them).
void MakePowerSeries(bool hemisphere, int degree, const double* coeffs, double* series) {
  ForEachPowerTerm(hemisphere, degree, coeffs, [&](int m, int k, int part, int j, double value) {
    const int block = m / 4, top = degree - 4 * block, row = (k % 2 == 0 ? top / 2 : top) - j;
    series[BlockOffset(degree, block) + static_cast<size_t>(row) * kSeriesLanes + Lane(m, part)] +=
        value;
  });
}

// One series of a block at t from its rows (row(r), r = 0 .. top), in either form.
template <class Row>
double SeriesValue(const Fma& fma, bool power, const Row& row, int top, double t) {
  if (power) {
    double even = 0, odd = 0;
    for (int r = 0; r <= top; ++r) {
      double& p = r <= top / 2 ? even : odd;
      p = fma(p, t * t, row(r));
    }
    return fma(t, odd, even);
  }
  double b1 = 0, b2 = 0;
  for (int r = 0; r < top; ++r) {
    const double b = fma(2 * t, b1, row(r) - b2);
    b2 = b1;
    b1 = b;
  }
  return fma(t, b1, row(top) - b2);
}

}  // namespace

size_t OrderSeriesSize(int degree) { return BlockOffset(degree, degree / 4 + 1); }

void MakeOrderSeries(bool hemisphere, int degree, const double* coeffs, double* series) {
  std::fill(series, series + OrderSeriesSize(degree), 0.0);
  if (degree <= kMaxPowerDegree) {
    MakePowerSeries(hemisphere, degree, coeffs, series);
    return;
  }
  const QTable& table = Table();
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 4, top = degree - 4 * block;
    double* rows = series + BlockOffset(degree, block) + static_cast<size_t>(2 * m - 8 * block);
    for (int l = m; l <= degree; ++l) {
      const double cos = Coefficient(hemisphere, coeffs, l, m, 0);
      const double sin = Coefficient(hemisphere, coeffs, l, m, 1);
      const double* cheb = table.Of(l, m);
      for (int k = l - m, i = 0; k >= 0; k -= 2, ++i) {
        double* row = rows + static_cast<size_t>(top - k) * kSeriesLanes;
        row[0] += cos * cheb[i];
        row[1] += sin * cheb[i];
      }
    }
  }
}

double EvalOrderSeriesScalar(bool hemisphere, int degree, const double* series, double x, double y,
                             double z, Rounding rounding) {
  const Fma fma{rounding};
  double t, wr, wi;
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
  double f = 0, pr = 1, pi = 0;  // w^m
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 4, top = degree - 4 * block;
    const double* rows = series + BlockOffset(degree, block);
    for (int part = 0; part < 2; ++part) {
      const auto row = [&](int r) {
        return rows[static_cast<size_t>(r) * kSeriesLanes + Lane(m, part)];
      };
      const double p = SeriesValue(fma, degree <= kMaxPowerDegree, row, top, t);
      f = fma(p, part == 0 ? pr : pi, f);
    }
    const double nr = pr * wr - pi * wi;
    pi = pr * wi + pi * wr;
    pr = nr;
  }
  return f;
}

}  // namespace shs::simd

namespace shs::simd {
namespace {

// Rows of a lobes block: a, ab, c cos, c sin, |c| cos, |c| sin, eight lanes each.
constexpr size_t kLobeRow = 6 * kSeriesLanes;

size_t LobesBlockOffset(int degree, int block) { return Offset(degree, block, 8, kLobeRow); }

// The power form of the lobes, degree <= kMaxPowerDegree: blocks of four orders as the series',
// and per step k (l = m + k) the terms c Q_l^m / t^(k mod 2) in powers of u, k / 2 + 1 rows from
// the top power down.
size_t PowerLobesOffset(int degree, int block) {
  size_t offset = 0;
  for (int b = 0; b < block; ++b) offset += PowerStepRows(degree - 4 * b) * kSeriesLanes;
  return offset;
}

void MakePowerLobes(bool hemisphere, int degree, const double* coeffs, double* lobes) {
  ForEachPowerTerm(hemisphere, degree, coeffs, [&](int m, int k, int part, int j, double value) {
    const size_t row = PowerStepRows(k - 1) + static_cast<size_t>(k / 2 - j);
    lobes[PowerLobesOffset(degree, m / 4) + row * kSeriesLanes + Lane(m, part)] = value;
  });
}

LobesFG EvalPowerLobesScalar(bool hemisphere, int degree, const double* lobes, double x, double y,
                             double z, Rounding rounding) {
  const Fma fma{rounding};
  double t, wr, wi;
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
  const double u = t * t;
  double sum_f = 0, sum_abs = 0, pr = 1, pi = 0;  // w^m
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 4, top = degree - 4 * block;
    for (int part = 0; part < 2; ++part) {
      const double* row =
          lobes + PowerLobesOffset(degree, block) + static_cast<size_t>(2 * m - 8 * block + part);
      double fe = 0, fo = 0, ae = 0, ao = 0;
      for (int k = 0; k <= top; ++k) {
        double q = 0;
        for (int j = 0; j <= k / 2; ++j, row += kSeriesLanes) q = fma(q, u, *row);
        (k % 2 == 0 ? fe : fo) += q;
        (k % 2 == 0 ? ae : ao) += std::fabs(q);
      }
      const double b = part == 0 ? pr : pi;
      sum_f = fma(fma(t, fo, fe), b, sum_f);
      sum_abs = fma(fma(std::fabs(t), ao, ae), std::fabs(b), sum_abs);
    }
    const double nr = pr * wr - pi * wi;
    pi = pr * wi + pi * wr;
    pr = nr;
  }
  return {sum_f, LobesGFromSums(sum_f, sum_abs)};
}

}  // namespace

size_t OrderLobesSize(int degree) {
  if (degree <= kMaxPowerDegree) return PowerLobesOffset(degree, degree / 4 + 1);
  return LobesBlockOffset(degree, degree / 8 + 1);
}

void MakeOrderLobes(bool hemisphere, int degree, const double* coeffs, double* lobes) {
  std::fill(lobes, lobes + OrderLobesSize(degree), 0.0);
  if (degree <= kMaxPowerDegree) {
    MakePowerLobes(hemisphere, degree, coeffs, lobes);
    return;
  }
  const Recurrence<double> rec = RecurrenceFor<double>(degree);
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 8;
    const auto lane = static_cast<size_t>(m - 8 * block);
    double* rows = lobes + LobesBlockOffset(degree, block) + lane;
    for (int l = m; l <= degree; ++l) {
      double* row = rows + static_cast<size_t>(l - m) * kLobeRow;
      const size_t tri = TriangleIndex(l, m);
      const double cos = Coefficient(hemisphere, coeffs, l, m, 0);
      const double sin = Coefficient(hemisphere, coeffs, l, m, 1);
      row[0] = rec.a[tri];
      row[kSeriesLanes] = l > m + 1 ? rec.ab[tri] : 0.0;
      row[2 * kSeriesLanes] = cos;
      row[3 * kSeriesLanes] = sin;
      row[4 * kSeriesLanes] = std::fabs(cos);
      row[5 * kSeriesLanes] = std::fabs(sin);
    }
  }
}

LobesFG EvalOrderLobesScalar(bool hemisphere, int degree, const double* lobes, double x, double y,
                             double z, Rounding rounding) {
  if (degree <= kMaxPowerDegree) {
    return EvalPowerLobesScalar(hemisphere, degree, lobes, x, y, z, rounding);
  }
  const Fma fma{rounding};
  double t, wr, wi;
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
  double sum_f = 0, sum_abs = 0, pr = 1, pi = 0;  // w^m
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 8;
    const double* rows =
        lobes + LobesBlockOffset(degree, block) + static_cast<size_t>(m - 8 * block);
    double x1 = 0, x2 = 0, fc = 0, fs = 0, gc = 0, gs = 0;
    for (int k = 0; k <= degree - m; ++k) {
      const double* row = rows + static_cast<size_t>(k) * kLobeRow;
      const double q = k == 0 ? row[0] : fma(row[0] * t, x1, -(row[kSeriesLanes] * x2));
      x2 = x1;
      x1 = q;
      fc = fma(row[2 * kSeriesLanes], q, fc);
      fs = fma(row[3 * kSeriesLanes], q, fs);
      gc = fma(row[4 * kSeriesLanes], std::fabs(q), gc);
      gs = fma(row[5 * kSeriesLanes], std::fabs(q), gs);
    }
    sum_f = fma(fc, pr, fma(fs, pi, sum_f));
    sum_abs = fma(gc, std::fabs(pr), fma(gs, std::fabs(pi), sum_abs));
    const double nr = pr * wr - pi * wi;
    pi = pr * wi + pi * wr;
    pr = nr;
  }
  return {sum_f, LobesGFromSums(sum_f, sum_abs)};
}

}  // namespace shs::simd

namespace shs::simd {

void MakeLowDegree(bool hemisphere, int degree, const double* coeffs, double* k) {
  const Recurrence<double> rec = RecurrenceFor<double>(kMaxLowDegree);
  const double scale = hemisphere ? std::numbers::sqrt2 : 1.0;
  const auto a = [&](int l, int m) { return rec.a[TriangleIndex(l, m)]; };
  const auto c = [&](int l, int m) {
    return l <= degree ? coeffs[static_cast<size_t>(l * (l + 1) + m)] * scale : 0.0;
  };
  std::fill(k, k + kLowDegreeSize, 0.0);
  // Q_l^m as recurrence.h builds it: Q_m^m = a(m, m), Q_l^m = a(l, m) t Q_{l-1}^m - ab Q_{l-2}.
  k[0] = c(0, 0) * a(0, 0);
  k[1] = c(1, 0) * a(1, 0) * a(0, 0);
  k[2] = c(1, 1) * a(1, 1);
  k[3] = c(1, -1) * a(1, 1);
  k[4] = c(2, 0) * a(2, 0) * a(1, 0) * a(0, 0);
  k[5] = -c(2, 0) * rec.ab[TriangleIndex(2, 0)] * a(0, 0);
  k[6] = c(2, 1) * a(2, 1) * a(1, 1);
  k[7] = c(2, -1) * a(2, 1) * a(1, 1);
  k[8] = c(2, 2) * a(2, 2);
  k[9] = c(2, -2) * a(2, 2);
}

}  // namespace shs::simd
