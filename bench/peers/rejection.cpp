// Rejection against the uniform density: candidates uniform over the domain, accepted when
// u B < f(w), B the maximum of f. Exact for any B >= max f, and as slow as f is peaked (the
// acceptance is Z+ / (B area)). B comes from a grid search (4 (L+1) x 8 (L+1) points, uniform
// in theta and phi), the best 8 points refined by a pattern search, then padded by 1e-3
// relative; a candidate above B is counted in anomalies() (the trade program reports it).
// The pdf f+ / Z+ needs Z+ (shs::IntegratePositivePart), computed on the first Sample.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "peers/grid.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/rng.h"

namespace shs::peers {
namespace {

constexpr size_t kBatch = 256;

class RejectionMethod final : public Method {
 public:
  explicit RejectionMethod(const MethodOptions& options)
      : domain_(options.domain), degree_(options.degree), rng_(options.stream, 13) {
    const int rows = 4 * (degree_ + 1), columns = 8 * (degree_ + 1);
    const double theta_max = domain_ == Domain::kSphere ? std::numbers::pi : std::numbers::pi / 2;
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < columns; ++c) {
        const double theta = (r + 0.5) * theta_max / rows;
        const double phi = (c + 0.5) * 2 * std::numbers::pi / columns;
        grid_x_.push_back(std::sin(theta) * std::cos(phi));
        grid_y_.push_back(std::sin(theta) * std::sin(phi));
        grid_z_.push_back(std::cos(theta));
      }
    }
    grid_f_.resize(grid_x_.size());
    grid_g_.resize(grid_x_.size());
    step_theta_ = theta_max / rows;
    step_phi_ = 2 * std::numbers::pi / columns;
    basis_.resize(BasisCount(degree_));
  }

  void SetCoefficients(std::span<const double> coeffs) override {
    CheckCoefficients("rejection", degree_, coeffs);
    coeffs_.assign(coeffs.begin(), coeffs.end());
    positive_mass_ = -1;
    pending_.clear();
    EvalDensityProposal<double>(domain_, degree_, coeffs_, {grid_x_, grid_y_, grid_z_}, grid_f_,
                                grid_g_);
    std::vector<size_t> best(grid_f_.size());
    for (size_t k = 0; k < best.size(); ++k) best[k] = k;
    const size_t keep = std::min<size_t>(8, best.size());
    std::partial_sort(best.begin(), best.begin() + keep, best.end(),
                      [&](size_t a, size_t b) { return grid_f_[a] > grid_f_[b]; });
    double bound = grid_f_[best[0]];
    for (size_t k = 0; k < keep; ++k) {
      const size_t j = best[k];
      bound = std::max(bound, Ascend(std::acos(std::clamp(grid_z_[j], -1.0, 1.0)),
                                     std::atan2(grid_y_[j], grid_x_[j])));
    }
    if (!(bound > 0)) {
      throw Error(ErrorCode::kInvalidArgument, "rejection: f is not positive anywhere searched");
    }
    bound_ = bound * (1 + 1e-3);
  }

  void Sample(std::span<DirectionSample<float>> out) override {
    if (positive_mass_ < 0) positive_mass_ = IntegratePositivePart(domain_, degree_, coeffs_);
    const double scale = 1 / positive_mass_;
    Fill(out.size(), [&](size_t k, const Accepted& a) {
      out[k] = {static_cast<float>(a.w.x), static_cast<float>(a.w.y), static_cast<float>(a.w.z),
                static_cast<float>(a.f * scale)};
    });
  }
  void SampleDirections(std::span<Vector3f> out) override {
    Fill(out.size(), [&](size_t k, const Accepted& a) {
      out[k] = {static_cast<float>(a.w.x), static_cast<float>(a.w.y), static_cast<float>(a.w.z)};
    });
  }

  double PDF(const Vector3d& w) const override {
    if (positive_mass_ < 0) positive_mass_ = IntegratePositivePart(domain_, degree_, coeffs_);
    return std::max(Evaluate(w), 0.0) / positive_mass_;
  }

  size_t memory_bytes() const override {
    return (grid_x_.size() * 5 + coeffs_.size() * 2 + kBatch * 8) * sizeof(double);
  }

  uint64_t anomalies() const override { return above_bound_; }

 private:
  struct Accepted {
    Vector3d w;
    double f;
  };

  double Evaluate(const Vector3d& w) const {
    EvalBasis<double>(domain_, degree_, w, basis_);
    double f = 0;
    for (size_t i = 0; i < coeffs_.size(); ++i) f += coeffs_[i] * basis_[i];
    return f;
  }

  // Pattern search from (theta, phi): the largest f found.
  double Ascend(double theta, double phi) const {
    const double theta_max = domain_ == Domain::kSphere ? std::numbers::pi : std::numbers::pi / 2;
    const auto at = [&](double t, double p) {
      t = std::clamp(t, 0.0, theta_max);
      return Evaluate({std::sin(t) * std::cos(p), std::sin(t) * std::sin(p), std::cos(t)});
    };
    double best = at(theta, phi), h_theta = step_theta_, h_phi = step_phi_;
    while (h_theta > 1e-9) {
      bool moved = false;
      for (int a = -1; a <= 1; ++a) {
        for (int b = -1; b <= 1; ++b) {
          if (a == 0 && b == 0) continue;
          const double t = std::clamp(theta + a * h_theta, 0.0, theta_max), p = phi + b * h_phi;
          const double f = at(t, p);
          if (f > best) {
            best = f;
            theta = t;
            phi = p;
            moved = true;
          }
        }
      }
      if (!moved) {
        h_theta /= 2;
        h_phi /= 2;
      }
    }
    return best;
  }

  template <typename Store>
  void Fill(size_t n, Store store) {
    size_t k = 0;
    while (k < n) {
      if (pending_.empty()) Refill();
      while (k < n && !pending_.empty()) {
        store(k++, pending_.back());
        pending_.pop_back();
      }
    }
  }

  // One batch of candidates through the SIMD kernel; the accepted ones wait in pending_
  // (they are i.i.d., so their order does not matter).
  void Refill() {
    const double z_scale = domain_ == Domain::kSphere ? 2 : 1;
    for (size_t k = 0; k < kBatch; ++k) {
      const uint64_t bits = rng_.Next();
      const double z = 1 - z_scale * (static_cast<double>(bits >> 32) * 0x1p-32);
      const double phi =
          2 * std::numbers::pi * (static_cast<double>(bits & 0xFFFFFFFFull) * 0x1p-32);
      const Vector3d w = Direction(z, phi);
      x_[k] = w.x;
      y_[k] = w.y;
      z_[k] = w.z;
    }
    EvalDensityProposal<double>(domain_, degree_, coeffs_, {x_, y_, z_}, f_, g_);
    for (size_t k = 0; k < kBatch; ++k) {
      if (f_[k] > bound_) ++above_bound_;
      if (UnitDouble(rng_.Next()) * bound_ < f_[k])
        pending_.push_back({{x_[k], y_[k], z_[k]}, f_[k]});
    }
  }

  Domain domain_;
  int degree_;
  Xorshift64Star rng_;
  std::vector<double> grid_x_, grid_y_, grid_z_, grid_f_, grid_g_;
  double step_theta_ = 0, step_phi_ = 0;
  std::vector<double> coeffs_;
  mutable std::vector<double> basis_;
  double bound_ = 0;
  mutable double positive_mass_ = -1;
  uint64_t above_bound_ = 0;
  std::vector<double> x_ = std::vector<double>(kBatch), y_ = x_, z_ = x_, f_ = x_, g_ = x_;
  std::vector<Accepted> pending_;
};

}  // namespace

std::unique_ptr<Method> MakeRejection(const MethodOptions& options) {
  return std::make_unique<RejectionMethod>(options);
}

}  // namespace shs::peers
