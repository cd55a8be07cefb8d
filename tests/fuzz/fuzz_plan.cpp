// libFuzzer target: LoadPlan on arbitrary text.
//
// LoadPlan reads files, so each input goes to a temporary file of this process, which is
// loaded and removed. Bad text must end in shs::Error; any other exception or a crash aborts,
// and so does a plan that SequenceSet::Bake could not take as it is: a lobe outside the
// plan's degree or listed twice, candidates out of range, a NaN or infinity anywhere.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <set>
#include <string>
#include <utility>

#include "fuzz.h"
#include "shs/error.h"
#include "shs/plan.h"

namespace {

using shs::fuzz::Require;

void CheckPlan(const shs::Plan& p) {
  Require(p.domain == shs::Domain::kSphere || p.domain == shs::Domain::kHemisphere,
          "unknown domain");
  Require(p.degree >= 0 && p.degree <= shs::kMaxLobeDegree, "degree out of range");
  Require(p.mode == shs::SampleMode::kMixture || p.mode == shs::SampleMode::kExact,
          "mode neither mixture nor exact");
  Require(std::isfinite(p.energy_kept) && std::isfinite(p.samples_per_vector) &&
              std::isfinite(p.prune) && std::isfinite(p.pruned_fraction),
          "a number of the plan is not finite");
  Require(!p.lobes.empty(), "a plan without lobes");
  std::set<std::pair<int, int>> seen;
  for (const shs::LobePlan& l : p.lobes) {
    Require(l.id.index >= 0 && l.id.index < shs::BasisCount(p.degree),
            "a lobe outside the plan's degree");
    Require(l.id.sign == shs::Sign::kPositive || l.id.sign == shs::Sign::kNegative,
            "a lobe sign neither + nor -");
    Require(!(l.id.index == 0 && l.id.sign == shs::Sign::kNegative), "Y_0^0-, which is empty");
    Require(seen.insert({l.id.index, static_cast<int>(l.id.sign)}).second, "a lobe listed twice");
    Require(l.candidates >= 1 && l.candidates <= uint64_t{1} << 39, "candidates out of range");
    Require(std::isfinite(l.draws) && std::isfinite(l.samples) && l.samples >= 0,
            "a lobe's draws or samples not finite");
  }
  const shs::BakeOptions bake = shs::PlanBakeOptions(p);
  Require(bake.lobes.size() == p.lobes.size() && bake.lobe_candidates.size() == p.lobes.size(),
          "PlanBakeOptions lost lobes");
  Require(bake.degree == p.degree && bake.domain == p.domain, "PlanBakeOptions changed the set");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const std::string& path = shs::fuzz::WriteInput(".plan", {data, size});
    try {
      CheckPlan(shs::LoadPlan(path));
    } catch (const shs::Error&) {
      // the expected outcome for bad text
    }
    std::remove(path.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_plan: unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
