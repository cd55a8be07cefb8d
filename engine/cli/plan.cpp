// `shs plan`: from a scene's vectors, which lobes are drawn and how often, and the pool size
// per lobe that spends a byte budget where the draws land (shs/plan.h); `shs bake --plan`
// bakes it.
#include "shs/plan.h"

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "command.h"
#include "common.h"

namespace shs::cli {
namespace {

struct PlanCommandOptions {
  std::string scene;
  PlanOptions plan;
  bool per_lobe = false;
  std::string out;
};

int RunPlan(const PlanCommandOptions& o) {
  const Plan plan = MakePlan(o.scene, o.plan);
  SavePlan(plan, o.out);
  const size_t all = AllLobes(plan.degree).size();
  std::printf("scene: %llu vectors, degree %d", static_cast<unsigned long long>(plan.vectors),
              plan.scene_degree);
  if (plan.degree != plan.scene_degree) {
    std::printf(", planned at degree %d (%.6g of its energy)", plan.degree, plan.energy_kept);
  }
  std::printf("\n%s mode, %.6g samples per vector: %.6g draws\n", SampleModeName(plan.mode),
              plan.samples_per_vector, plan.total_draws());
  if (plan.tent_vectors > 0) {
    std::printf("proposal %s: %llu vectors planned for the tent (their draws on Y_0^0+)\n",
                ProposalName(plan.proposal), static_cast<unsigned long long>(plan.tent_vectors));
  }
  if (plan.prune > 0) {
    std::printf("pruning below %.3g of W drops %.3g%% of the proposal mass per vector (mean)\n",
                plan.prune, 100 * plan.pruned_fraction);
  }
  std::printf(
      "lobes drawn: %zu of %zu; budget %llu bytes holds %.6g samples: %.4g expected "
      "turns through every pool\n",
      plan.lobes.size(), all, static_cast<unsigned long long>(plan.budget_bytes),
      plan.total_samples(), plan.turns());
  std::printf("band  lobes  share of draws  candidates  expected bytes\n");
  for (int l = 0; l <= plan.degree; ++l) {
    size_t lobes = 0;
    double draws = 0, candidates = 0, samples = 0;
    for (const LobePlan& lobe : plan.lobes) {
      if (lobe.id.index < l * l || lobe.id.index >= (l + 1) * (l + 1)) continue;
      ++lobes;
      draws += lobe.draws;
      candidates += static_cast<double>(lobe.candidates);
      samples += lobe.samples;
    }
    std::printf("%4d  %5zu  %14.4g  %10.4g  %14.4g\n", l, lobes, draws / plan.total_draws(),
                candidates, samples * 1.006 + 64.0 * lobes);
  }
  if (o.per_lobe) {
    std::printf("\nlobe          expected draws  candidates  expected samples  turns  bytes\n");
    for (const LobePlan& lobe : plan.lobes) {
      std::printf("%-12s  %14.6g  %10llu  %16.6g  %5.3g  %.6g\n", LobeName(lobe.id).c_str(),
                  lobe.draws, static_cast<unsigned long long>(lobe.candidates), lobe.samples,
                  lobe.draws / lobe.samples, lobe.samples * 1.006 + 64);
    }
  }
  std::fprintf(stderr, "plan: %zu lobes -> %s\n", plan.lobes.size(), o.out.c_str());
  return 0;
}

}  // namespace

Command AddPlanCommand(CLI::App& parent) {
  auto o = std::make_shared<PlanCommandOptions>();
  CLI::App* app = parent.add_subcommand(
      "plan", "Plan a bake from a scene: the lobes it draws and a pool size for each");
  app->add_option("--scene", o->scene, "Scene file (shs scene)")
      ->required()
      ->check(CLI::ExistingFile);
  app->add_option("--budget-bytes", o->plan.budget_bytes, "Bytes for all stored samples")
      ->check(Integer())
      ->check(CLI::Range(uint64_t{1024}, uint64_t{1} << 46))
      ->capture_default_str();
  app->add_option("--samples-per-vector", o->plan.samples_per_vector,
                  "Samples the renderer draws from each vector")
      ->check(Real())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  AddChoice(app, "--mode", o->plan.mode,
            std::map<std::string, SampleMode>{
                {SampleModeName(SampleMode::kMixture), SampleMode::kMixture},
                {SampleModeName(SampleMode::kExact), SampleMode::kExact}},
            "Sampling mode the draws are counted for");
  o->plan.proposal = Proposal::kAuto;  // as shs sample's default
  std::map<std::string, Proposal> proposals;
  for (Proposal p : kPlanProposals) proposals[ProposalName(p)] = p;
  AddChoice(app, "--proposal", o->plan.proposal, proposals,
            "Proposal the vectors will be sampled with (mixture mode), as shs sample's --proposal: "
            "auto plans each vector as auto picks for --samples-per-vector samples, the tent "
            "draws all from Y_0^0+");
  AddCallerNs(app, o->plan.caller_ns,
              "What the consumer spends on each vector and its samples, in ns (auto's "
              "decision, as shs sample's --caller-ns)");
  app->add_option("--prune", o->plan.prune, "Drop lobes below this share of a vector's W")
      ->check(Real())
      ->check(CLI::Range(0.0, 0.999999))
      ->capture_default_str();
  app->add_option("--energy", o->plan.energy,
                  "Plan for the smallest degree keeping this share of the scene's energy")
      ->check(Real())
      ->check(CLI::Range(1e-9, 1.0))
      ->capture_default_str();
  app->add_option("--min-samples", o->plan.min_samples,
                  "Stored samples of every planned lobe at least (with --partition N, at least "
                  "N, so that each partition has a share of every pool)")
      ->check(Integer())
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 40))
      ->capture_default_str();
  app->add_option("--seed", o->plan.seed, "Seed of the bake")->check(Integer());
  AddChoice(app, "--generator", o->plan.generator, GeneratorNames(), "Generator of the bake");
  app->add_flag("--per-lobe", o->per_lobe,
                "Also print every lobe: draws, candidates, samples, turns and bytes");
  app->add_option("--out", o->out, "Output plan file")->required();
  return {app, [o] { return RunPlan(*o); }};
}

}  // namespace shs::cli
