#include <cmath>

#include "proposal/proposal.h"
#include "simd/basis.h"
#include "simd/directions.h"

namespace shs::detail {
namespace {

class LobeProposal final : public ProposalDensity {
 public:
  LobeProposal(Domain domain, int degree, std::span<const double> coeffs,
               std::vector<Density::Lobe> lobes)
      : degree_(degree), coeffs_float_(coeffs.begin(), coeffs.end()), lobes_(std::move(lobes)) {
    SetCoefficients(domain, degree, coeffs, coeffs.size());
    g_of_lobes_ = true;
    for (const Density::Lobe& lobe : lobes_) mass_ += lobe.weight;
    SetEntries(
        lobes_.size(), [&](size_t j) { return lobes_[j].weight; },
        [&](size_t j) { return lobes_[j].stored; });
  }

  Proposal kind() const override { return Proposal::kLobes; }
  std::span<const Density::Lobe> lobes() const override { return lobes_; }
  bool places_in_lobe_frame() const override { return true; }

  void Place(bool hashed, size_t n, const uint32_t*, const uint64_t* a, const uint64_t* b, float* x,
             float* y, float* z, const ProposalScratch&) const override {
    simd::CandidateDirections<float>(hemisphere_, hashed, n, a, b, x, y, z);
  }
  void Place(bool hashed, size_t n, const uint32_t*, const uint64_t* a, const uint64_t* b,
             double* x, double* y, double* z, const ProposalScratch&) const override {
    simd::CandidateDirections<double>(hemisphere_, hashed, n, a, b, x, y, z);
  }

  void EvaluateFG(size_t n, const float* x, const float* y, const float* z, float* f, float* g,
                  const ProposalScratch& s) const override {
    if (degree_ <= kMaxDegree<float>) {
      simd::EvalDensityProposal<float>(hemisphere_, degree_, coeffs_float_.data(), n, x, y, z, f,
                                       g);
      return;
    }
    // Past float's recurrence range (its polynomials overflow): evaluate in double.
    EvaluateFGInDouble(n, x, y, z, f, g, s);
  }
  void EvaluateFG(size_t n, const double* x, const double* y, const double* z, double* f, double* g,
                  const ProposalScratch&) const override {
    simd::EvalDensityProposal<double>(hemisphere_, degree_, f_coeffs_.data(), n, x, y, z, f, g);
  }
  void EvaluateFG(const Vector3d& w, double& f, double& g) const override {
    const simd::LobesFG fg = f_coeffs_.LobesFG(w);
    f = fg.f;
    g = fg.g;
  }

 private:
  int degree_;
  std::vector<float> coeffs_float_;
  std::vector<Density::Lobe> lobes_;
};

}  // namespace

std::shared_ptr<const ProposalDensity> MakeLobeProposal(Domain domain, int degree,
                                                        std::span<const double> coeffs,
                                                        std::vector<Density::Lobe> lobes) {
  return std::make_shared<const LobeProposal>(domain, degree, coeffs, std::move(lobes));
}

}  // namespace shs::detail
