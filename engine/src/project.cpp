#include "shs/project.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "quadrature.h"
#include "shs/error.h"
#include "validate.h"

namespace shs {
namespace {

constexpr double kPi = std::numbers::pi;

void CheckMap(const char* where, Domain domain, int degree, int width, int height,
              std::span<const float> values) {
  detail::CheckDegree(where, degree, kMaxDegree<double>, "double");
  if (domain != Domain::kSphere && domain != Domain::kHemisphere) {
    detail::Fail(ErrorCode::kInvalidArgument, where, "unknown domain");
  }
  if (width <= 0 || height <= 0 ||
      values.size() != static_cast<size_t>(width) * static_cast<size_t>(height)) {
    detail::Fail(ErrorCode::kInvalidArgument, where,
                 std::to_string(values.size()) + " values for a " + std::to_string(width) + " x " +
                     std::to_string(height) + " map");
  }
  for (size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(values[k])) {
      detail::Fail(ErrorCode::kInvalidArgument, where,
                   "value at pixel (" + std::to_string(k % width) + ", " +
                       std::to_string(k / width) + ") is " + detail::Format(values[k]));
    }
  }
}

// The z range of row y, clipped to the domain: empty (z0 >= z1) below the horizon.
void RowRange(Domain domain, int y, int height, double& z0, double& z1) {
  z1 = std::cos(kPi * y / height);
  z0 = std::cos(kPi * (y + 1) / height);
  if (y + 1 == height) z0 = -1;
  if (domain == Domain::kHemisphere) z0 = std::max(z0, 0.0);
}

}  // namespace

const char* ChannelName(Channel channel) {
  switch (channel) {
    case Channel::kLuminance:
      return "luminance";
    case Channel::kRed:
      return "r";
    case Channel::kGreen:
      return "g";
    case Channel::kBlue:
      return "b";
  }
  return "unknown";
}

std::vector<float> ImageChannel(const Image& image, Channel channel) {
  const size_t n = static_cast<size_t>(image.width) * image.height;
  std::vector<float> out(n);
  for (size_t k = 0; k < n; ++k) {
    const float* p = &image.rgb[3 * k];
    switch (channel) {
      case Channel::kLuminance:
        out[k] = 0.2126f * p[0] + 0.7152f * p[1] + 0.0722f * p[2];
        break;
      case Channel::kRed:
        out[k] = p[0];
        break;
      case Channel::kGreen:
        out[k] = p[1];
        break;
      case Channel::kBlue:
        out[k] = p[2];
        break;
    }
  }
  return out;
}

std::vector<double> ProjectEquirect(Domain domain, int degree, int width, int height,
                                    std::span<const float> values) {
  CheckMap("ProjectEquirect", domain, degree, width, height, values);
  const int n = BasisCount(degree), terms = 2 * degree + 1;
  // Azimuthal integrals per column: phi interval of 1 (m = 0), cos(m phi) (m > 0) or
  // sin(|m| phi) (m < 0), from sines and cosines at the column edges.
  std::vector<double> edge_cos(static_cast<size_t>(width + 1) * (degree + 1));
  std::vector<double> edge_sin(edge_cos.size());
  for (int x = 0; x <= width; ++x) {
    for (int m = 0; m <= degree; ++m) {
      const double phi = 2 * kPi * x / width;
      edge_cos[static_cast<size_t>(x) * (degree + 1) + m] = std::cos(m * phi);
      edge_sin[static_cast<size_t>(x) * (degree + 1) + m] = std::sin(m * phi);
    }
  }
  // Polar integrals per row, as in the hierarchical peer: in the angle a with cos a = t,
  // t = z (SH) or 2z - 1 (HSH), dz = (dz/dt) sin a da, smooth in a.
  const bool hemisphere = domain == Domain::kHemisphere;
  const double dz_dt = hemisphere ? 0.5 : 1.0;
  const auto angle = [&](double z) {
    return std::acos(std::clamp(hemisphere ? 2 * z - 1 : z, -1.0, 1.0));
  };
  const detail::GaussLegendreRule rule = detail::GaussLegendre(degree / 2 + 8);
  std::vector<double> coeffs(static_cast<size_t>(n), 0.0), basis(static_cast<size_t>(n));
  std::vector<double> band(static_cast<size_t>(n)), row_sum(static_cast<size_t>(terms));
  for (int y = 0; y < height; ++y) {
    double z0, z1;
    RowRange(domain, y, height, z0, z1);
    if (z0 >= z1) continue;
    const double a0 = angle(z1), a1 = angle(z0);
    std::fill(band.begin(), band.end(), 0.0);
    for (size_t q = 0; q < rule.nodes.size(); ++q) {
      const double a = 0.5 * (a0 + a1) + 0.5 * (a1 - a0) * rule.nodes[q];
      const double weight = 0.5 * (a1 - a0) * rule.weights[q] * std::sin(a) * dz_dt;
      const double z = hemisphere ? (1 + std::cos(a)) / 2 : std::cos(a);
      // At phi = 0 the cosine terms are the polar parts themselves (see the peer).
      EvalBasisReference<double>(domain, degree,
                                 Vector3d{std::sqrt(std::max(0.0, 1 - z * z)), 0, z}, basis);
      for (int l = 0; l <= degree; ++l) {
        for (int m = 0; m <= l; ++m) band[BasisIndex(l, m)] += weight * basis[BasisIndex(l, m)];
      }
    }
    // The row's map against each azimuthal term.
    std::fill(row_sum.begin(), row_sum.end(), 0.0);
    const float* row = &values[static_cast<size_t>(y) * width];
    for (int x = 0; x < width; ++x) {
      const double v = row[x];
      if (v == 0) continue;
      const double* c0 = &edge_cos[static_cast<size_t>(x) * (degree + 1)];
      const double* c1 = c0 + (degree + 1);
      const double* s0 = &edge_sin[static_cast<size_t>(x) * (degree + 1)];
      const double* s1 = s0 + (degree + 1);
      row_sum[degree] += v * 2 * kPi / width;
      for (int m = 1; m <= degree; ++m) {
        row_sum[degree + m] += v * (s1[m] - s0[m]) / m;
        row_sum[degree - m] += v * (c0[m] - c1[m]) / m;
      }
    }
    for (int l = 0; l <= degree; ++l) {
      for (int m = -l; m <= l; ++m) {
        coeffs[BasisIndex(l, m)] += band[BasisIndex(l, std::abs(m))] * row_sum[degree + m];
      }
    }
  }
  return coeffs;
}

double ProjectionError(Domain domain, int degree, std::span<const double> coeffs, int width,
                       int height, std::span<const float> values) {
  CheckMap("ProjectionError", domain, degree, width, height, values);
  detail::CheckCoefficients("ProjectionError", degree, coeffs);
  std::vector<double> x(width), yy(width), z(width), f(width), g(width);
  double error = 0, norm = 0;
  for (int y = 0; y < height; ++y) {
    double z0, z1;
    RowRange(domain, y, height, z0, z1);
    if (z0 >= z1) continue;
    const double solid_angle = (z1 - z0) * 2 * kPi / width;
    const double theta = std::acos(0.5 * (z0 + z1));
    for (int c = 0; c < width; ++c) {
      const double phi = 2 * kPi * (c + 0.5) / width;
      x[c] = std::sin(theta) * std::cos(phi);
      yy[c] = std::sin(theta) * std::sin(phi);
      z[c] = std::cos(theta);
    }
    EvalDensityProposal<double>(domain, degree, coeffs, {x, yy, z}, f, g);
    for (int c = 0; c < width; ++c) {
      const double v = values[static_cast<size_t>(y) * width + c];
      error += (v - f[c]) * (v - f[c]) * solid_angle;
      norm += v * v * solid_angle;
    }
  }
  return norm > 0 ? std::sqrt(error / norm) : 0;
}

}  // namespace shs
