// f on the circles theta = u of the domain: the polar parts of the basis on a block of circles,
// and f's trigonometric polynomial in phi on each. On the hemisphere u is the angle of the HSH
// argument 2 z - 1.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "numerics/trig.h"
#include "shs/basis.h"

namespace shs::numerics {

class PolarParts {
 public:
  PolarParts(Domain domain, int degree, std::span<const double> coeffs);

  int degree() const { return degree_; }
  // dz/du.
  double Jacobian(double u) const;
  // Y_{l,|m|}(u, phi = 0) for n angles u: the block that Load reads.
  void Evaluate(const double* u, size_t n);
  // t (sized for the degree) = f on circle k of the block. Returns the rounding in f's values
  // there: kRounding times the sum of the sizes of the (L + 1)^2 terms.
  double Load(size_t k, Trig& t) const;

 private:
  // A direction at angle u and phi = 0.
  void Direction(double u, double& x, double& z) const;

  bool hemisphere_;
  int degree_;
  std::span<const double> coeffs_;
  size_t n_ = 0;                               // circles in the block
  std::vector<double> radial_, xs_, ys_, zs_;  // radial_ basis-major
};

}  // namespace shs::numerics
