// The kinks of F(theta), where the positive set on the circle changes: a root pair is born or
// dies, or the whole circle changes sign (engine/DESIGN.md section 10). Each is located to
// ~1e-14 where an extremum value of f(theta, .) crosses zero.
#pragma once

#include <vector>

#include "numerics/circles.h"

namespace shs::numerics {

// A circle of the walk over theta, and whether no walk has seen it yet.
struct Visit {
  const Circle* circle;
  bool fresh;
};

class Kinks {
 public:
  explicit Kinks(Circles& circles) : circles_(circles) {}

  // One walk over neighbouring circles (ascending in theta, the poles or rim included) with
  // one fresh at least and no kink between: circles whose positive sets differ bracket a kink;
  // alike ones whose near-zero dips do not pair up, or a dip close to zero, may hide a pair
  // of kinks. Returns whether it found kinks not known before.
  bool Find(const std::vector<Visit>& walk);
  // The kinks found so far, ascending, none within 1e-9 of another.
  const std::vector<double>& sorted() const { return kinks_; }

 private:
  void Differ(const std::vector<Visit>& walk, std::vector<double>& added);
  void Islands(const std::vector<Visit>& walk, std::vector<double>& added);
  bool Merge(const std::vector<double>& added);
  bool Separated(double lo, double hi) const;
  double Locate(Circle a, Circle b);
  double Illinois(double lo, double hi, double e_lo, double e_hi, double psi_lo, double psi_hi);
  void Unpaired(const Circle& a, const Circle& b, std::vector<double>& added);
  bool Paired(const Dip& dip, const Circle& b, double reach) const;
  void Island(double u0, double u1, double u2, const Dip& dip, std::vector<double>& added);

  Circles& circles_;
  std::vector<double> kinks_;
};

}  // namespace shs::numerics
