// Scene-driven baking: bake only the lobes a scene's vectors draw from, with pools sized by
// how often each will be drawn, so that memory goes where samples land and no lobe wraps
// before the others.
//
// For a vector v drawing S samples, lobe i is picked with probability w_vi / W_v in mixture
// mode, so it is drawn S w_vi / W_v times; in exact mode S / acceptance_v times as often,
// S w_vi / Z+_v. A vector the tent samples (mixture mode) draws Y_0^0+ S times. Summed over the
// scene, these are the lobe's draws d_i. A budget of B bytes holds about B / 1.01 stored samples
// (the measured cost per sample, checkpoints included); giving lobe i the share d_i / sum d makes
// every lobe's expected number of turns through its pool the same, sum d / (B / 1.01). A lobe's
// candidates are its samples over its acceptance M_i / (B_i area).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "shs/density.h"
#include "shs/export.h"
#include "shs/scene.h"
#include "shs/sequence.h"

namespace shs {

// What a plan can be made for: plans bake lobes, never the kernels' lobe.
inline constexpr std::array<Proposal, 3> kPlanProposals = {Proposal::kAuto, Proposal::kLobes,
                                                           Proposal::kTent};

struct SHS_API PlanOptions {
  uint64_t budget_bytes = uint64_t{64} << 20;  // for the stored samples of all lobes
  double samples_per_vector = 1024;
  SampleMode mode = SampleMode::kMixture;  // exact: draws weighted by 1 / acceptance
  // What the consumer's Densities will be built with (mixture mode; exact mode plans lobes):
  // kLobes, kTent (every draw from Y_0^0+), or kAuto, which plans each vector as Density's
  // kAuto decides for samples_per_vector samples under the current shs::ProposalCosts.
  Proposal proposal = Proposal::kLobes;
  double caller_ns = 0;       // per vector, as DensityOptions::caller_ns (kAuto's decision)
  double prune = 0;           // as Density's: lobes below prune W_v are not drawn
  double energy = 1;          // < 1: plan for the smallest degree keeping this share of the energy
  uint64_t min_samples = 64;  // per planned lobe, so that a rarely drawn lobe still has a pool
  uint64_t seed = 1;
  GeneratorKind generator = GeneratorKind::kCounter;
};

struct SHS_API LobePlan {
  LobeId id;
  double draws = 0;  // expected over the scene
  uint64_t candidates = 0;
  double samples = 0;  // expected stored samples: candidates times the lobe's acceptance
};

struct SHS_API Plan {
  Domain domain = Domain::kSphere;
  int degree = 0;          // of the bake: the scene's, or the truncated one (energy < 1)
  int scene_degree = 0;    // of the scene's vectors
  double energy_kept = 1;  // share of the scene's energy (sum of c^2) in bands <= degree
  uint64_t vectors = 0;
  double samples_per_vector = 0;
  SampleMode mode = SampleMode::kMixture;
  Proposal proposal = Proposal::kLobes;
  uint64_t tent_vectors = 0;              // planned for the tent
  double prune = 0, pruned_fraction = 0;  // mean share of W dropped per vector
  uint64_t budget_bytes = 0;
  uint64_t seed = 1;
  GeneratorKind generator = GeneratorKind::kCounter;
  std::vector<LobePlan> lobes;  // drawn ones only, in slot order

  double total_draws() const;
  double total_samples() const;
  // Expected turns through every pool: total draws over total stored samples.
  double turns() const { return total_draws() / total_samples(); }
};

// Reads the scene streaming (twice when energy < 1: band energies first). Throws shs::Error
// for a bad option or vector, naming it.
SHS_API Plan MakePlan(const std::string& scene_path, const PlanOptions& options);

// The smallest degree whose bands hold `energy` of the scene's sum of squared coefficients
// (bands 0..L), for energies per band; and that share.
SHS_API int DegreeForEnergy(const std::vector<double>& band_energy, double energy, double* kept);

// Text files: "shs-plan 1", then "key value" lines, then one "lobe NAME candidates N draws D"
// line per lobe. Written atomically; read strictly (errors name the line).
SHS_API void SavePlan(const Plan& plan, const std::string& path);
SHS_API Plan LoadPlan(const std::string& path);

// What SequenceSet::Bake needs to bake the plan.
SHS_API BakeOptions PlanBakeOptions(const Plan& plan);

}  // namespace shs
