#include "numerics/circles.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace shs::numerics {

Circles::Circles(Domain domain, int degree, std::span<const double> coeffs)
    : polar_(domain, degree, coeffs), grid_(8 * (degree + 1)) {
  for (Trig* t : {&t_, &dt_}) {
    t->a.assign(static_cast<size_t>(degree) + 1, 0.0);
    t->b.assign(static_cast<size_t>(degree) + 1, 0.0);
  }
  const int half = grid_ / 2;
  cos_.resize(static_cast<size_t>(half) * (degree + 1));
  sin_.resize(cos_.size());
  for (int m = 0; m <= degree; ++m) {
    for (int j = 0; j < half; ++j) {
      cos_[static_cast<size_t>(m) * half + j] = std::cos(kTwoPi * j * m / grid_);
      sin_[static_cast<size_t>(m) * half + j] = std::sin(kTwoPi * j * m / grid_);
    }
  }
  values_.resize(static_cast<size_t>(grid_));
  slopes_.resize(values_.size());
}

Circle Circles::MeasureAt(double u) {
  LoadAt(u);
  return MeasureLoaded(u);
}

// The polar parts a block at a time, a block's table a few hundred KiB at most.
void Circles::MeasureAll(const std::vector<double>& us, std::vector<Circle>& out) {
  const size_t block = std::clamp<size_t>(32768 / BasisCount(degree()), 8, 256);
  for (size_t start = 0; start < us.size(); start += block) {
    const size_t n = std::min(block, us.size() - start);
    polar_.Evaluate(&us[start], n);
    for (size_t k = start; k < start + n; ++k) {
      Load(k - start);
      out.push_back(MeasureLoaded(us[k]));
    }
  }
}

Circle Circles::Measure(double u, const Trig& t, double zero) {
  t_ = t;
  Bound(zero);
  return MeasureLoaded(u);
}

void Circles::Load(size_t k) { Bound(polar_.Load(k, t_)); }

void Circles::LoadAt(double u) {
  polar_.Evaluate(&u, 1);
  Load(0);
}

void Circles::Bound(double zero) {
  zero_ = zero;
  amplitude_ = 0;
  fourth_ = 0;
  for (int m = 1; m <= degree(); ++m) {
    const double size = std::fabs(t_.a[m]) + std::fabs(t_.b[m]), m2 = double(m) * m;
    amplitude_ += size;
    fourth_ += m2 * m2 * size;
  }
}

Circle Circles::MeasureLoaded(double u) {
  ++work_;
  Circle c;
  c.u = u;
  c.first = static_cast<uint32_t>(roots_.size());
  c.dip_first = static_cast<uint32_t>(dips_.size());
  c.varies = amplitude_ > 0;
  c.zero = zero_;
  const double a0 = t_.a[0];
  scale_ = std::max(scale_, std::fabs(a0) + amplitude_);
  if (!c.varies) {
    Constant(c);
    return c;
  }
  GridValues();
  ScanGrid();
  const int left = Prune(c.first);
  c.count = static_cast<uint32_t>(roots_.size()) - c.first;
  c.dip_count = static_cast<uint32_t>(dips_.size()) - c.dip_first;
  if (c.count == 0) {
    c.sign = left != 0 ? left : values_[0] > 0 ? 1 : -1;
    c.positive = c.sign > 0 ? kTwoPi * a0 : 0;
    return c;
  }
  IntegrateArcs(c);
  return c;
}

// f constant on the circle (f zonal about z): its value is the extremum to follow, for a ring
// of the other sign between circles. Not at a pole or the rim: no island there.
void Circles::Constant(Circle& c) {
  const double a0 = t_.a[0];
  c.sign = (a0 > 0) - (a0 < 0);
  c.positive = a0 > 0 ? kTwoPi * a0 : 0;
  if (c.u > 0 && c.u < std::numbers::pi && a0 != 0) {
    dips_.push_back({0, a0});
    c.dip_count = 1;
  }
}

// Values and slopes on the grid by halves, phi + pi flipping the odd harmonics; the loops over
// j vectorize.
void Circles::GridValues() {
  const int half = grid_ / 2;
  double* even = values_.data();
  double* odd = values_.data() + half;
  double* even_slope = slopes_.data();
  double* odd_slope = slopes_.data() + half;
  std::fill(values_.begin(), values_.end(), 0.0);
  std::fill(slopes_.begin(), slopes_.end(), 0.0);
  for (int m = 1; m <= degree(); ++m) {
    const double* cm = &cos_[static_cast<size_t>(m) * half];
    const double* sm = &sin_[static_cast<size_t>(m) * half];
    const double am = t_.a[m], bm = t_.b[m], dam = -m * am, dbm = m * bm;
    double* v = m % 2 == 0 ? even : odd;
    double* d = m % 2 == 0 ? even_slope : odd_slope;
    for (int j = 0; j < half; ++j) {
      v[j] += am * cm[j] + bm * sm[j];
      d[j] += dbm * cm[j] + dam * sm[j];
    }
  }
  const double a0 = t_.a[0];
  for (int j = 0; j < half; ++j) {
    const double e = even[j] + a0, o = odd[j], de = even_slope[j], dd = odd_slope[j];
    even[j] = e + o;
    odd[j] = e - o;
    even_slope[j] = de + dd;
    odd_slope[j] = de - dd;
  }
}

void Circles::ScanGrid() {
  const double h = kTwoPi / grid_;
  derivative_ = false;
  rising_.clear();
  integrals_.clear();
  for (int j = 0; j < grid_; ++j) {
    const int next = j + 1 == grid_ ? 0 : j + 1;
    Scan(h * j, h * (j + 1), values_[j], values_[next], slopes_[j], slopes_[next], 0);
  }
}

// F between roots by the antiderivative.
void Circles::IntegrateArcs(Circle& c) const {
  const double a0 = t_.a[0];
  c.rising = rising_[0];
  c.noise = 1e-15 * (c.count + 1) * (kTwoPi * std::fabs(a0) + amplitude_);
  for (uint32_t i = 0; i < c.count; ++i) {
    if (!rising_[i]) continue;
    c.positive += ArcEnd(i, c.count) - integrals_[i];
  }
}

double Circles::ArcEnd(size_t i, size_t n) const {
  return i + 1 == n ? integrals_[0] + kTwoPi * t_.a[0] : integrals_[i + 1];
}

// Among the cyclic shifts next to the one pairing a's first root with b's nearest.
bool Circles::Same(const Circle& a, const Circle& b) const {
  if (a.count != b.count) return false;
  if (a.count == 0) return a.sign == b.sign;
  const uint32_t n = a.count;
  const double* ra = &roots_[a.first];
  const double* rb = &roots_[b.first];
  const auto distance = [](double x, double y) {
    const double d = std::fabs(x - y);
    return std::min(d, kTwoPi - d);
  };
  uint32_t nearest = 0;
  for (uint32_t i = 1; i < n; ++i) {
    if (distance(rb[i], ra[0]) < distance(rb[nearest], ra[0])) nearest = i;
  }
  double same = std::numeric_limits<double>::infinity(), swapped = same;
  for (uint32_t shift : {nearest + n - 1, nearest, nearest + 1}) {
    double moved = 0;
    for (uint32_t i = 0; i < n; ++i) moved += distance(ra[i], rb[(i + shift) % n]);
    const bool rising = (shift % n % 2 == 1) != b.rising;
    double& best = rising == a.rising ? same : swapped;
    best = std::min(best, moved);
  }
  return same <= swapped;
}

// Reaching 1/8, 1/2 and 2 grid steps either side of psi.
double Circles::CriticalValue(double u, double& psi) {
  ++work_;
  LoadAt(u);
  if (!(amplitude_ > 0)) return t_.a[0];
  t_.Derivative(dt_);
  for (int widen = 0; widen < 3; ++widen) {
    const double reach = kTwoPi / (8 * grid_) * std::pow(4.0, widen);
    const double lo = psi - reach, hi = psi + reach, d0 = dt_(lo), d1 = dt_(hi);
    if ((d0 > 0) == (d1 > 0)) continue;
    psi = CriticalPoint(dt_, lo, hi, d0, d1);
    return t_(psi);
  }
  return std::numeric_limits<double>::quiet_NaN();
}

Dip Circles::Seed(const Circle& c, bool fewer) {
  LoadAt(c.u);
  const Circle again = MeasureLoaded(c.u);
  const double psi = again.varies ? SeedPoint(again, fewer) : 0;
  return {psi, amplitude_ > 0 ? t_(psi) : t_.a[0]};
}

double Circles::SeedPoint(const Circle& c, bool fewer) {
  t_.Derivative(dt_);
  const double reach = kTwoPi / grid_;
  if (c.count == 0) {
    int best = 0;
    for (int j = 1; j < grid_; ++j) {
      if (c.sign * values_[j] < c.sign * values_[best]) best = j;
    }
    const double psi = reach * best, d0 = dt_(psi - reach), d1 = dt_(psi + reach);
    return (d0 > 0) != (d1 > 0) ? CriticalPoint(dt_, psi - reach, psi + reach, d0, d1) : psi;
  }
  const uint32_t n = c.count;
  uint32_t arc = 0;
  double least = std::numeric_limits<double>::infinity();
  for (uint32_t i = 0; fewer && i < n; ++i) {
    const double mass = std::fabs(ArcEnd(i, n) - integrals_[i]);
    if (mass < least) least = mass, arc = i;
  }
  const double lo = roots_[c.first + arc];
  const double hi = arc + 1 == n ? roots_[c.first] + kTwoPi : roots_[c.first + arc + 1];
  return CriticalPoint(dt_, lo, hi, dt_(lo), dt_(hi));
}

}  // namespace shs::numerics
