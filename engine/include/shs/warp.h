// The uniform proposal over a domain (engine/DESIGN.md section 1), pbrt style: Sample, PDF, Invert.
// u is a point of [0,1)^2; the pdf is per steradian.
#pragma once

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shs/basis.h"
#include "shs/export.h"

namespace shs {

struct SHS_API Point2d {
  double x = 0, y = 0;
};

// Sphere: z = 1 - 2 u.x; hemisphere: z = 1 - u.x; phi = 2 pi u.y.
inline Vector3d SampleUniformDomain(Domain domain, Point2d u) {
  const double z = domain == Domain::kHemisphere ? 1 - u.x : 1 - 2 * u.x;
  const double r = std::sqrt(std::max(0.0, 1 - z * z)), phi = 2 * std::numbers::pi * u.y;
  return {r * std::cos(phi), r * std::sin(phi), z};
}

inline double UniformDomainPDF(Domain domain) { return 1 / DomainArea(domain); }

inline Point2d InvertUniformDomainSample(Domain domain, const Vector3d& w) {
  const double ux = domain == Domain::kHemisphere ? 1 - w.z : (1 - w.z) / 2;
  double phi = std::atan2(w.y, w.x);
  if (phi < 0) phi += 2 * std::numbers::pi;
  return {std::clamp(ux, 0.0, 1.0), phi / (2 * std::numbers::pi)};
}

}  // namespace shs
