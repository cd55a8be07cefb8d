// The order series' setup (series.h) and the scalar twin of series-inl.h.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "simd/recurrence.h"
#include "simd/series.h"

namespace shs::simd {
namespace {

// Chebyshev coefficients of every Q_l^m, l <= kMaxSeriesDegree, by the recurrence of
// recurrence.h with t T_0 = T_1 and t T_k = (T_{k-1} + T_{k+1}) / 2, in long double from the
// recurrence's own constants. Q_l^m has the parity of l - m: only every other coefficient is
// kept, k = l - m, l - m - 2, ... down to 0 or 1.
// t p(t) of a Chebyshev series p.
std::vector<long double> TimesT(const std::vector<long double>& p) {
  std::vector<long double> q(p.size() + 1, 0.0L);
  q[1] += p[0];
  for (size_t k = 1; k < p.size(); ++k) {
    q[k - 1] += p[k] / 2;
    q[k + 1] += p[k] / 2;
  }
  return q;
}

struct ChebyshevTable {
  std::vector<double> values;
  std::vector<size_t> start;  // by TriangleIndex(l, m)

  ChebyshevTable() {
    constexpr int kL = kMaxSeriesDegree;
    const Recurrence<double> rec = RecurrenceFor<double>(kL);
    start.resize(TriangleIndex(kL, kL) + 1);
    for (int m = 0; m <= kL; ++m) {
      std::vector<long double> q2, q1(1, rec.a[TriangleIndex(m, m)]), q;
      for (int l = m; l <= kL; ++l) {
        const size_t tri = TriangleIndex(l, m);
        if (l > m) {
          q = TimesT(q1);
          for (long double& v : q) v *= static_cast<long double>(rec.a[tri]);
          for (size_t k = 0; k < q2.size(); ++k) {
            q[k] -= static_cast<long double>(rec.ab[tri]) * q2[k];
          }
          q2 = q1;
          q1 = q;
        }
        start[tri] = values.size();
        for (int k = l - m; k >= 0; k -= 2) values.push_back(static_cast<double>(q1[k]));
      }
    }
  }
};

const ChebyshevTable& Table() {
  static const ChebyshevTable table;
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

}  // namespace

size_t OrderSeriesSize(int degree) { return BlockOffset(degree, degree / 4 + 1); }

void MakeOrderSeries(bool hemisphere, int degree, const double* coeffs, double* series) {
  const ChebyshevTable& table = Table();
  const double scale = hemisphere ? std::numbers::sqrt2 : 1.0;
  std::fill(series, series + OrderSeriesSize(degree), 0.0);
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 4, top = degree - 4 * block;
    double* rows = series + BlockOffset(degree, block) + static_cast<size_t>(2 * m - 8 * block);
    for (int l = m; l <= degree; ++l) {
      const size_t center = static_cast<size_t>(l) * static_cast<size_t>(l + 1);
      const double cos = coeffs[center + static_cast<size_t>(m)] * scale;
      const double sin = m > 0 ? coeffs[center - static_cast<size_t>(m)] * scale : 0.0;
      const double* cheb = table.values.data() + table.start[TriangleIndex(l, m)];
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
  const auto fma = [rounding](double a, double b, double c) {
    return rounding == Rounding::kFused ? std::fma(a, b, c) : a * b + c;
  };
  double t, wr, wi;
  SeriesArguments(hemisphere, x, y, z, t, wr, wi);
  double f = 0, pr = 1, pi = 0;  // w^m
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 4, top = degree - 4 * block;
    const double* rows =
        series + BlockOffset(degree, block) + static_cast<size_t>(2 * m - 8 * block);
    for (int part = 0; part < 2; ++part) {
      double b1 = 0, b2 = 0;
      for (int r = 0; r < top; ++r) {
        const double b = fma(2 * t, b1, rows[static_cast<size_t>(r) * kSeriesLanes + part] - b2);
        b2 = b1;
        b1 = b;
      }
      const double p = fma(t, b1, rows[static_cast<size_t>(top) * kSeriesLanes + part] - b2);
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

}  // namespace

size_t OrderLobesSize(int degree) { return LobesBlockOffset(degree, degree / 8 + 1); }

void MakeOrderLobes(bool hemisphere, int degree, const double* coeffs, double* lobes) {
  const Recurrence<double> rec = RecurrenceFor<double>(degree);
  const double scale = hemisphere ? std::numbers::sqrt2 : 1.0;
  std::fill(lobes, lobes + OrderLobesSize(degree), 0.0);
  for (int m = 0; m <= degree; ++m) {
    const int block = m / 8;
    const auto lane = static_cast<size_t>(m - 8 * block);
    double* rows = lobes + LobesBlockOffset(degree, block) + lane;
    for (int l = m; l <= degree; ++l) {
      double* row = rows + static_cast<size_t>(l - m) * kLobeRow;
      const size_t tri = TriangleIndex(l, m);
      const size_t center = static_cast<size_t>(l) * static_cast<size_t>(l + 1);
      const double cos = coeffs[center + static_cast<size_t>(m)] * scale;
      const double sin = m > 0 ? coeffs[center - static_cast<size_t>(m)] * scale : 0.0;
      row[0] = rec.a[tri];
      row[kSeriesLanes] = l > m + 1 ? rec.ab[tri] : 0.0;
      row[2 * kSeriesLanes] = cos;
      row[3 * kSeriesLanes] = sin;
      row[4 * kSeriesLanes] = std::fabs(cos);
      row[5 * kSeriesLanes] = std::fabs(sin);
    }
  }
}

void EvalOrderLobesScalar(bool hemisphere, int degree, const double* lobes, double x, double y,
                          double z, double* f, double* g, Rounding rounding) {
  const auto fma = [rounding](double a, double b, double c) {
    return rounding == Rounding::kFused ? std::fma(a, b, c) : a * b + c;
  };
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
  *f = sum_f;
  *g = std::max(0.5 * (sum_f + sum_abs), std::max(sum_f, 0.0));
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
