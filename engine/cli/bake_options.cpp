// `shs bake`'s options (bake_options.h).
#include "bake_options.h"

#include "command.h"
#include "common.h"
#include "shs/error.h"
#include "shs/plan.h"

namespace shs::cli {
namespace {

// The job a plan asks for: its lobes and candidates; only --seed and --generator may change it.
BakeJob PlannedJob(const BakeCommandOptions& o, const CLI::App& app) {
  for (const char* name : {"--domain", "--degree", "--candidates", "--lobes", "--profile"}) {
    if (app.count(name) > 0) throw UsageError(std::string(name) + " comes from --plan");
  }
  const Plan plan = LoadPlan(o.plan);
  BakeJob job{PlanBakeOptions(plan)};
  for (uint64_t n : job.options.lobe_candidates) job.items += static_cast<double>(n);
  if (app.count("--seed") > 0) job.options.seed = o.seed;
  if (app.count("--generator") > 0) job.options.generator = o.generator;
  return job;
}

// The job the options ask for, a profile filling in --candidates and --generator where not
// given.
BakeJob ChosenJob(const BakeCommandOptions& o, const CLI::App& app) {
  Profile profile;
  if (!o.profile.empty()) profile = FindProfile(o.profile);
  for (const std::string name : {"--domain", "--degree", "--candidates"}) {
    const bool candidates = name == "--candidates";
    if (app.count(name) == 0 && !(candidates && profile.candidates)) {
      throw UsageError(name + " is required without --plan" +
                       (candidates ? " or a --profile that sets it" : ""));
    }
  }
  BakeJob job;
  BakeOptions& options = job.options;
  options.domain = o.domain;
  options.degree = o.degree;
  options.candidates =
      app.count("--candidates") > 0 ? o.candidates : profile.candidates.value_or(o.candidates);
  options.seed = o.seed;
  options.generator =
      app.count("--generator") > 0 ? o.generator : profile.generator.value_or(o.generator);
  try {
    options.lobes = ParseLobeSpec(o.lobes, o.degree);
  } catch (const Error& e) {
    throw UsageError(std::string("--lobes: ") + e.what());
  }
  job.items = static_cast<double>(options.candidates) * options.lobes.size();
  return job;
}

}  // namespace

void AddBakeOptions(CLI::App* app, BakeCommandOptions& o) {
  AddChoice(app, "--domain", o.domain, DomainNames(), "Domain (required without --plan)");
  app->add_option("--degree", o.degree, "Highest band L (required without --plan)")
      ->check(Integer())
      ->check(CLI::Range(0, kMaxLobeDegree));
  app->add_option("--candidates", o.candidates, "Candidates per lobe (required without --plan)")
      ->check(Integer())
      ->check(CLI::Range(uint64_t{1}, uint64_t{1} << 39));
  app->add_option("--profile", o.profile,
                  "A profile (fast, balanced, exact, or a .json path) for --candidates and "
                  "--generator; options given win");
  app->add_option("--plan", o.plan,
                  "Bake what a plan from 'shs plan' asks for: its lobes, each with its own "
                  "candidates");
  app->add_option("--kernel-candidates", o.kernel_candidates,
                  "Candidates of the kernel-mixture proposal's lobe (sphere, degree <= 32; 0: "
                  "none); it accepts 1 / (ceil(L/2) + 1)^2 of them")
      ->check(Integer())
      ->check(CLI::Range(uint64_t{0}, uint64_t{1} << 40))
      ->capture_default_str();
  app->add_option("--seed", o.seed, "Seed of every stream")
      ->check(Integer())
      ->capture_default_str();
  AddChoice(app, "--generator", o.generator, GeneratorNames(), "Generator");
  app->add_option("--lobes", o.lobes,
                  "Lobes to bake: all, or items like 2 (band), 1-3 (bands), 2:-1 (function), "
                  "2:-1+ (one lobe)")
      ->capture_default_str();
  app->add_option("--threads", o.threads, "Threads (0: all)")
      ->check(Integer())
      ->check(CLI::Range(0, 4096))
      ->capture_default_str();
  app->add_option("--out", o.out, "Output .shseq file")->required();
}

BakeJob ResolveBake(const BakeCommandOptions& o, const CLI::App& app) {
  BakeJob job = o.plan.empty() ? ChosenJob(o, app) : PlannedJob(o, app);
  job.options.kernel_candidates = o.kernel_candidates;
  job.options.threads = o.threads;
  return job;
}

}  // namespace shs::cli
