#include "render/scene.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "numerics/quadrature.h"

namespace shs::render {
namespace {
constexpr double kPi = std::numbers::pi;
}  // namespace

Environment::Environment(const Image& image) : width_(image.width), height_(image.height) {
  const size_t n = static_cast<size_t>(width_) * height_;
  const size_t padded = (n + 15) / 16 * 16;  // zeros: the reference loop's lanes
  for (auto* v : {&mx_, &my_, &mz_, &r_, &g_, &b_}) v->assign(padded, 0.0F);
  const double dphi = 2 * kPi / width_;
  for (int y = 0; y < height_; ++y) {
    const double t0 = kPi * y / height_, t1 = kPi * (y + 1) / height_;
    // integral of sin^2 t dt and of cos t sin t dt over the row
    const double s2 = (t1 - t0) / 2 - (std::sin(2 * t1) - std::sin(2 * t0)) / 4;
    const double cs = (std::sin(t1) * std::sin(t1) - std::sin(t0) * std::sin(t0)) / 2;
    for (int x = 0; x < width_; ++x) {
      const double p0 = dphi * x, p1 = dphi * (x + 1);
      const size_t k = static_cast<size_t>(y) * width_ + x;
      mx_[k] = static_cast<float>((std::sin(p1) - std::sin(p0)) * s2);
      my_[k] = static_cast<float>((std::cos(p0) - std::cos(p1)) * s2);
      mz_[k] = static_cast<float>(dphi * cs);
      const float* rgb = image.Pixel(x, y);
      r_[k] = rgb[0];
      g_[k] = rgb[1];
      b_[k] = rgb[2];
    }
  }
  rgb_.resize(n);
  for (size_t k = 0; k < n; ++k) rgb_[k] = {r_[k], g_[k], b_[k], 0.0F};
  for (int k = 0; k <= height_; ++k) row_z_.push_back(std::cos(kPi * k / height_));
  row_z_.front() = 1;
  row_z_.back() = -1;
  for (int k = 0; k <= width_; ++k) {
    column_x_.push_back(std::cos(dphi * k));
    column_y_.push_back(std::sin(dphi * k));
  }
  column_x_.back() = 1;
  column_y_.back() = 0;
}

// Row y holds theta = acos(z) in [pi y / H, pi (y + 1) / H), z = -1 in the last row.
int Environment::Row(double z) const {
  // acos by Abramowitz and Stegun 4.4.45 (error below 7e-5): a row or so off at most
  const double a = std::min(1.0, std::abs(z));
  double theta =
      std::sqrt(1 - a) * (1.5707288 + a * (-0.2121144 + a * (0.0742610 - 0.0187293 * a)));
  if (z < 0) theta = kPi - theta;
  int y = std::clamp(static_cast<int>(theta * (height_ / kPi)), 0, height_ - 1);
  while (y + 1 < height_ && z <= row_z_[y + 1]) ++y;
  while (y > 0 && z > row_z_[y]) --y;
  return y;
}

// Column x holds phi = atan2(y, x) in [2 pi x / W, 2 pi (x + 1) / W), phi in [0, 2 pi); the
// poles in column 0. The edges' test is the sign of a cross product: exact, trigonometry-free.
int Environment::Column(double x, double y) const {
  if (x == 0 && y == 0) return 0;
  // atan on [0, 1] by Abramowitz and Stegun 4.4.49 (error below 1e-5), then the octant
  const double ax = std::abs(x), ay = std::abs(y);
  const double t = std::min(ax, ay) / std::max(ax, ay), t2 = t * t;
  double phi =
      t * (0.9998660 + t2 * (-0.3302995 + t2 * (0.1801410 + t2 * (-0.0851330 + t2 * 0.0208351))));
  if (ay > ax) phi = kPi / 2 - phi;
  if (x < 0) phi = kPi - phi;
  if (y < 0) phi = 2 * kPi - phi;
  const auto at_or_past = [&](int k) { return column_x_[k] * y - column_y_[k] * x >= 0; };
  int c = std::clamp(static_cast<int>(phi * (width_ / (2 * kPi))), 0, width_ - 1);
  // An edge within half a turn ahead is passed iff its cross product is >= 0.
  for (int steps = 0; steps < width_ && at_or_past(c + 1); ++steps) c = c + 1 == width_ ? 0 : c + 1;
  for (int steps = 0; steps < width_ && !at_or_past(c); ++steps) c = c == 0 ? width_ - 1 : c - 1;
  return c;
}

std::array<double, 3> Environment::Radiance(const Vector3d& w) const {
  const std::array<float, 4>& rgb = rgb_[static_cast<size_t>(Row(w.z)) * width_ + Column(w.x, w.y)];
  return {rgb[0], rgb[1], rgb[2]};
}

void Environment::Reference(std::span<const double> normals, std::span<double> rgb) const {
  const size_t count = normals.size() / 3;
  std::fill(rgb.begin(), rgb.end(), 0.0);
  constexpr size_t kChunk = 1024;
  for (size_t begin = 0; begin < mx_.size(); begin += kChunk) {
    const size_t end = std::min(mx_.size(), begin + kChunk);
    for (size_t j = 0; j < count; ++j) {
      const auto nx = static_cast<float>(normals[3 * j]);
      const auto ny = static_cast<float>(normals[3 * j + 1]);
      const auto nz = static_cast<float>(normals[3 * j + 2]);
      float ar[16] = {}, ag[16] = {}, ab[16] = {};
      for (size_t p = begin; p < end; p += 16) {
        for (size_t k = 0; k < 16; ++k) {
          const float d = std::max(0.0F, nx * mx_[p + k] + ny * my_[p + k] + nz * mz_[p + k]);
          ar[k] += d * r_[p + k];
          ag[k] += d * g_[p + k];
          ab[k] += d * b_[p + k];
        }
      }
      for (size_t k = 0; k < 16; ++k) {
        rgb[3 * j] += ar[k];
        rgb[3 * j + 1] += ag[k];
        rgb[3 * j + 2] += ab[k];
      }
    }
  }
}

std::array<double, 3> Environment::Supersampled(const Vector3d& n, int s) const {
  std::array<double, 3> sum = {0, 0, 0};
  for (int y = 0; y < height_; ++y) {
    for (int sy = 0; sy < s; ++sy) {
      const double t0 = kPi * (y + static_cast<double>(sy) / s) / height_;
      const double t1 = kPi * (y + (sy + 1.0) / s) / height_;
      const double t = (t0 + t1) / 2, area = (std::cos(t0) - std::cos(t1)) * 2 * kPi / width_ / s;
      for (int x = 0; x < width_; ++x) {
        double c = 0;
        for (int sx = 0; sx < s; ++sx) {
          const double phi = 2 * kPi * (x + (sx + 0.5) / s) / width_;
          c += std::max(0.0, n.x * std::sin(t) * std::cos(phi) + n.y * std::sin(t) * std::sin(phi) +
                                 n.z * std::cos(t));
        }
        const size_t k = static_cast<size_t>(y) * width_ + x;
        sum[0] += c * area * r_[k];
        sum[1] += c * area * g_[k];
        sum[2] += c * area * b_[k];
      }
    }
  }
  return sum;
}

namespace {

// The factors that turn Y_lm(n) into K_n's coefficients: the clamped cosine
// max(0, t) = sum a_l P_l(t), a_l = (2l + 1) / 2 integral_0^1 t P_l(t) dt, times the Lanczos
// window sinc(l / (L + 1)), times 4 pi / (2l + 1) (the addition theorem).
std::vector<double> WindowedCosineScales(int degree) {
  std::vector<double> scale(static_cast<size_t>(BasisCount(degree)));
  const detail::GaussLegendreRule half = detail::GaussLegendre(degree + 2);
  for (int l = 0; l <= degree; ++l) {
    double a = 0;
    for (size_t q = 0; q < half.nodes.size(); ++q) {
      const double t = (half.nodes[q] + 1) / 2;
      double p0 = 1, p1 = t;  // Legendre recurrence up to P_l(t)
      for (int k = 1; k < l; ++k) {
        const double p2 = ((2 * k + 1) * t * p1 - k * p0) / (k + 1);
        p0 = p1;
        p1 = p2;
      }
      a += half.weights[q] / 2 * t * (l == 0 ? 1 : p1);
    }
    a *= (2 * l + 1) / 2.0;
    if (l > 0) a *= std::sin(kPi * l / (degree + 1)) / (kPi * l / (degree + 1));
    for (int m = -l; m <= l; ++m) scale[BasisIndex(l, m)] = a * 4 * kPi / (2 * l + 1);
  }
  return scale;
}

// T_ij = integral M Y_i Y_j, row-major: degree map_degree + 2L, exact with Gauss-Legendre in z
// and equal steps in phi.
std::vector<double> ProductTable(int degree, int map_degree, std::span<const double> map) {
  const int count = BasisCount(degree);
  const int order = map_degree + 2 * degree;
  const detail::GaussLegendreRule rule = detail::GaussLegendre(order / 2 + 1);
  const int steps = order + 1;
  std::vector<double> yl(count), ym(BasisCount(map_degree));
  std::vector<double> table(static_cast<size_t>(count) * count, 0.0);
  for (size_t q = 0; q < rule.nodes.size(); ++q) {
    const double z = rule.nodes[q], s = std::sqrt(std::max(0.0, 1 - z * z));
    for (int k = 0; k < steps; ++k) {
      const double phi = 2 * kPi * k / steps;
      const Vector3d w = {s * std::cos(phi), s * std::sin(phi), z};
      EvalBasis<double>(Domain::kSphere, map_degree, w, ym);
      double m = 0;
      for (size_t i = 0; i < ym.size(); ++i) m += map[i] * ym[i];
      EvalBasis<double>(Domain::kSphere, degree, w, yl);
      const double weight = rule.weights[q] * 2 * kPi / steps * m;
      for (int i = 0; i < count; ++i) {
        for (int j = 0; j < count; ++j) table[i * count + j] += weight * yl[i] * yl[j];
      }
    }
  }
  return table;
}

}  // namespace

LobeProduct::LobeProduct(int degree, int map_degree, std::span<const double> map)
    : degree_(degree),
      count_(BasisCount(degree)),
      kernel_scale_(WindowedCosineScales(degree)),
      table_(ProductTable(degree, map_degree, map)) {}

void LobeProduct::Coefficients(const Vector3d& n, std::span<double> scratch,
                               std::span<double> out) const {
  EvalBasis<double>(Domain::kSphere, degree_, n, scratch);
  for (int j = 0; j < count_; ++j) scratch[j] *= kernel_scale_[j];
  for (int i = 0; i < count_; ++i) {
    double c = 0;
    for (int j = 0; j < count_; ++j) c += table_[i * count_ + j] * scratch[j];
    out[i] = c;
  }
}

std::optional<Vector3d> Normal(int px, int py, int size) {
  const double x = 2 * (px + 0.5) / size - 1, z = 1 - 2 * (py + 0.5) / size;
  const double r2 = x * x + z * z;
  if (r2 >= 1) return std::nullopt;
  return Vector3d{x, -std::sqrt(1 - r2), z};
}

}  // namespace shs::render
