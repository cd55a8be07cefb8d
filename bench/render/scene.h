// The scene of the batch renderer (render.cpp): the environment map, with its exact
// reference irradiance, and each pixel's proposal vector, the map's luminance SH times the
// clamped cosine about the pixel's normal.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <vector>

#include "shs/basis.h"
#include "shs/image.h"

namespace shs::render {

// The environment: RGB per map pixel and, for the reference, each pixel's moment
// M_p = integral of w over the pixel (row 0 at the zenith, column 0 at phi = 0).
class Environment {
 public:
  explicit Environment(const Image& image);

  // The map's radiance at a unit direction: the pixel it falls in.
  std::array<double, 3> Radiance(const Vector3d& w) const;
  // That pixel's row and column: polynomial estimates of acos and atan2, corrected against the
  // pixels' edges, so the answer is the geometric one without libm's double trigonometry (which
  // cost a sample more than the samplers did).
  int Row(double z) const;
  int Column(double x, double y) const;

  // Irradiance at normals n (x, y, z interleaved): sum over map pixels of L_p max(0, n . M_p).
  // Pixels in chunks that stay in cache while every normal passes over them; 16 float lanes
  // per normal, flushed to double each chunk.
  void Reference(std::span<const double> normals, std::span<double> rgb) const;

  // The same integral by an s x s midpoint rule inside every map pixel, in double: slow, for
  // checking Reference where the horizon crosses pixels.
  std::array<double, 3> Supersampled(const Vector3d& n, int s) const;

 private:
  int width_, height_;
  std::vector<float> mx_, my_, mz_, r_, g_, b_;
  std::vector<std::array<float, 4>> rgb_;    // interleaved for the lookups: one cache line each
  std::vector<double> row_z_;                // cos(pi k / H), k = 0 .. H: the rows' edges
  std::vector<double> column_x_, column_y_;  // cos and sin of 2 pi k / W, k = 0 .. W
};

// c = T k(n): the degree-L coefficients of (the map's luminance SH) x (the clamped cosine
// about n, truncated to degree L), K_n Lanczos-windowed. The product is linear in K_n's
// coefficients, so T_ij = integral M Y_i Y_j is computed once (render.cpp's file comment).
class LobeProduct {
 public:
  LobeProduct(int degree, int map_degree, std::span<const double> map);

  // out = T k(n); `scratch` holds k(n), count() values.
  void Coefficients(const Vector3d& n, std::span<double> scratch, std::span<double> out) const;

  int count() const { return count_; }

 private:
  int degree_, count_;
  std::vector<double> kernel_scale_, table_;
};

// The sphere, seen orthographically along +y: pixel (x, y) of a size x size image, x to the
// right, z up; its normal, or none off the sphere.
std::optional<Vector3d> Normal(int px, int py, int size);

// Rec. 709 luminance of an RGB triple.
inline double Luminance(const double* rgb) {
  return 0.2126 * rgb[0] + 0.7152 * rgb[1] + 0.0722 * rgb[2];
}

}  // namespace shs::render
