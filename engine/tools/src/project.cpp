#include "shs/project.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "numerics/cell_integrals.h"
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
  // The azimuthal integrals of every column, once for all rows.
  std::vector<double> azimuth(static_cast<size_t>(width) * terms);
  for (int x = 0; x < width; ++x) {
    detail::AzimuthIntegrals(
        degree, 2 * kPi * x / width, 2 * kPi * (x + 1) / width,
        {&azimuth[static_cast<size_t>(x) * terms], static_cast<size_t>(terms)});
  }
  std::vector<double> coeffs(static_cast<size_t>(n), 0.0), band(static_cast<size_t>(n));
  std::vector<double> row_sum(static_cast<size_t>(terms));
  for (int y = 0; y < height; ++y) {
    double z0, z1;
    RowRange(domain, y, height, z0, z1);
    if (z0 >= z1) continue;
    detail::PolarBandIntegrals(domain, degree, z0, z1, band);
    // The row's map against each azimuthal term.
    std::fill(row_sum.begin(), row_sum.end(), 0.0);
    const float* row = &values[static_cast<size_t>(y) * width];
    for (int x = 0; x < width; ++x) {
      const double v = row[x];
      if (v == 0) continue;
      const double* a = &azimuth[static_cast<size_t>(x) * terms];
      for (int t = 0; t < terms; ++t) row_sum[t] += v * a[t];
    }
    for (int l = 0; l <= degree; ++l) {
      for (int m = -l; m <= l; ++m)
        coeffs[BasisIndex(l, m)] += band[BasisIndex(l, m)] * row_sum[degree + m];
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
