#include "peers/naive.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "shs/error.h"
#include "simd/lobe.h"

namespace shs::peers {

NaiveSampler::NaiveSampler(const Density& density)
    : hemisphere_(density.domain() == Domain::kHemisphere), picks_(density.set().seed(), 1) {
  const SequenceSet& set = density.set();
  if (set.generator() == GeneratorKind::kCounter) {
    throw Error(ErrorCode::kInvalidArgument, "NaiveSampler: the paper's generator is xorshift");
  }
  double total = 0;
  for (const Density::Lobe& d : density.lobes()) {
    Lobe lobe;
    lobe.skips = set.SkipBytes(d.stored);
    lobe.start = set.Checkpoint(d.stored, 0);
    lobe.byte = lobe.start.byte;
    lobe.state = lobe.start.state;
    lobe.samples = set.lobe(d.stored).samples;
    lobe.l = d.l;
    lobe.m = d.m;
    lobe.sign = d.sign;
    lobe.bound = d.bound;
    lobe.probability = d.weight / density.NormalizedProposalMass();
    lobes_.push_back(lobe);
    total += d.weight;
    cdf_.push_back(total);
  }
}

DirectionSample<double> NaiveSampler::Sample() {
  // y_l^m, p <- pick-basis(F)
  const double u0 = UnitDouble(picks_.Next()) * cdf_.back();
  const size_t j = std::min<size_t>(std::upper_bound(cdf_.begin(), cdf_.end(), u0) - cdf_.begin(),
                                    cdf_.size() - 1);
  Lobe& lobe = lobes_[j];
  if (lobe.taken == lobe.samples) {  // start over, as the paper's fixed sequence must
    lobe.byte = lobe.start.byte;
    lobe.state = lobe.start.state;
    lobe.taken = 0;
  }
  // step <- 2 S[i++]; for k < step: random_skip(seed)
  uint64_t skip = 0;
  ReadSkip(lobe.skips, lobe.byte, skip);
  Xorshift64Star g = Xorshift64Star::FromState(lobe.state);
  for (uint64_t k = 0; k < 2 * skip; ++k) g.Next();
  // u, v <- random(seed); theta, phi <- sample_hemisphere(u, v)
  const double u = UnitDouble(g.Next()), v = UnitDouble(g.Next());
  lobe.state = g.state();
  ++lobe.taken;
  const double theta = std::acos(hemisphere_ ? 1 - u : 1 - 2 * u);
  const double phi = 2 * std::numbers::pi * v;
  // p <- p * normalize(y(theta, phi))
  double y;
  simd::EvalLobeScalar(hemisphere_, lobe.l, lobe.m, 1, &u, &v, &y);
  const double pdf = lobe.probability * std::max(lobe.sign * y, 0.0) / lobe.bound;
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta), pdf};
}

}  // namespace shs::peers
