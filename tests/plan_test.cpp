// Scene-driven baking: a plan bakes only the lobes a scene draws, sizes pools by the draws so
// that no lobe wraps before the others, and serves the scene without wrapping where an
// all-lobe bake of the same size wraps; plans round-trip and bad ones are refused by line.
#include "shs/plan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/sampler.h"
#include "support.h"

namespace shs {
namespace {

// Vectors of degree 4 that use bands 0-2 strongly and bands 3-4 faintly, and never
// coefficient 5 (Y_2^-1).
std::vector<std::vector<double>> SceneVectors(int count) {
  std::vector<std::vector<double>> v;
  for (int k = 0; k < count; ++k) {
    std::vector<double> c = peers::RandomCoefficients(4, 500 + k, 1.5);
    c[5] = 0;
    for (int i = 9; i < 25; ++i) c[i] *= 0.01;
    v.push_back(c);
  }
  return v;
}

std::string WriteScene(const std::vector<std::vector<double>>& vectors) {
  std::string path = test::TempPath("scene.bin");
  SceneWriter writer(path, Domain::kSphere, 4);
  for (const auto& c : vectors) writer.Add(c);
  writer.Commit();
  return path;
}

TEST(Plan, BakesOnlyDrawnLobesWithPoolsFollowingDraws) {
  const auto vectors = SceneVectors(40);
  PlanOptions o;
  o.budget_bytes = 200000;
  o.samples_per_vector = 2000;
  o.min_samples = 1;
  const Plan plan = MakePlan(WriteScene(vectors), o);
  EXPECT_EQ(plan.vectors, 40u);
  EXPECT_NEAR(plan.total_draws(), 40 * 2000, 1e-6);
  // Exactly the lobes some vector draws from.
  std::vector<bool> used(2 * 25, false);
  for (const auto& c : vectors) {
    for (size_t i = 0; i < c.size(); ++i) {
      if (c[i] != 0 && !(i == 0 && c[i] < 0)) used[2 * i + (c[i] > 0 ? 0 : 1)] = true;
    }
  }
  size_t expected = 0;
  for (bool u : used) expected += u;
  ASSERT_EQ(plan.lobes.size(), expected);
  for (const LobePlan& l : plan.lobes) {
    EXPECT_TRUE(used[2 * l.id.index + static_cast<int>(l.id.sign)]) << LobeName(l.id);
    EXPECT_NE(l.id.index, 5);
    // Same expected turns for every lobe: samples in proportion to draws.
    EXPECT_NEAR(l.draws / l.samples, plan.turns(), 0.02 * plan.turns() + 1 / l.samples)
        << LobeName(l.id);
  }
  EXPECT_NEAR(plan.total_samples() * 1.006, o.budget_bytes, 0.02 * o.budget_bytes);
}

// Draws every vector's samples from one sampler, as a renderer's thread would, and returns
// the wraps.
uint64_t Wraps(const std::shared_ptr<const SequenceSet>& set,
               const std::vector<std::vector<double>>& vectors, size_t samples) {
  Sampler sampler(set, 1);
  std::vector<Vector3f> out(samples);
  for (const auto& c : vectors) {
    const Density density(set, c);
    sampler.SampleDirections<float>(density, out);
  }
  return sampler.counters().wraps;
}

TEST(Plan, ServesTheSceneWithoutWrapsWhereUniformPoolsOfTheSameSizeWrap) {
  const auto vectors = SceneVectors(40);
  PlanOptions o;
  o.budget_bytes = 400000;
  o.samples_per_vector = 4000;
  const Plan plan = MakePlan(WriteScene(vectors), o);
  ASSERT_LT(plan.turns(), 0.5);
  const auto planned = SequenceSet::Bake(PlanBakeOptions(plan));
  EXPECT_NEAR(static_cast<double>(planned->memory_bytes()), o.budget_bytes, 0.03 * o.budget_bytes);
  EXPECT_EQ(Wraps(planned, vectors, 4000), 0u);
  // Every lobe to degree 4 with the same candidates each, in as many bytes.
  BakeOptions uniform;
  uniform.domain = Domain::kSphere;
  uniform.degree = 4;
  uniform.candidates = 1;
  const double per_candidate = static_cast<double>(SequenceSet::Bake([&] {
                                                     BakeOptions b = uniform;
                                                     b.candidates = 1 << 14;
                                                     return b;
                                                   }())
                                                       ->total_samples()) /
                               (1 << 14);
  uniform.candidates = static_cast<uint64_t>(o.budget_bytes / 1.006 / per_candidate);
  const auto all = SequenceSet::Bake(uniform);
  EXPECT_NEAR(static_cast<double>(all->memory_bytes()), o.budget_bytes, 0.05 * o.budget_bytes);
  EXPECT_GT(Wraps(all, vectors, 4000), 0u);
}

// Planned for auto, every vector is planned as Density's kAuto then picks for the same sample
// count (the tent on Y_0^0+, or its lobes), and the planned set serves the scene, each vector
// through kAuto, without wrapping; a scene of constants and sharp vectors mixes both.
TEST(Plan, AutoPlansWhatDensityPicks) {
  auto vectors = SceneVectors(20);
  for (int k = 0; k < 20; ++k) {
    std::vector<double> constant(25, 0.0);
    constant[0] = 1 + k;
    vectors.push_back(constant);
  }
  const std::string scene = WriteScene(vectors);
  PlanOptions o;
  o.budget_bytes = 400000;
  o.samples_per_vector = 1000;
  o.proposal = Proposal::kAuto;
  const Plan plan = MakePlan(scene, o);
  BakeOptions all;
  all.degree = 4;
  all.candidates = 1 << 8;
  const auto full = SequenceSet::Bake(all);
  uint64_t tents = 0;
  for (const auto& c : vectors) {
    tents += Density(full, c, DensityOptions{SampleMode::kMixture, 0, Proposal::kAuto, 1000})
                 .proposal() == Proposal::kTent;
  }
  EXPECT_EQ(plan.tent_vectors, tents);
  EXPECT_GT(tents, 0u);
  EXPECT_LT(tents, vectors.size());  // the constants keep their one lobe
  ASSERT_LT(plan.turns(), 0.5);
  const auto planned = SequenceSet::Bake(PlanBakeOptions(plan));
  Sampler sampler(planned, 1);
  std::vector<Vector3f> out(1000);
  uint64_t tents_served = 0;
  for (const auto& c : vectors) {
    const Density density(planned, c,
                          DensityOptions{SampleMode::kMixture, 0, Proposal::kAuto, 1000});
    tents_served += density.proposal() == Proposal::kTent;
    sampler.SampleDirections<float>(density, out);
  }
  EXPECT_EQ(tents_served, tents);
  EXPECT_EQ(sampler.counters().wraps, 0u);
  // A plan for the lobes would have left Y_0^0+ too small for the tent's draws.
  PlanOptions lobes = o;
  lobes.proposal = Proposal::kLobes;
  const Plan for_lobes = MakePlan(scene, lobes);
  EXPECT_EQ(for_lobes.tent_vectors, 0u);
  EXPECT_LT(for_lobes.lobes[0].draws, plan.lobes[0].draws);
  const Plan back = [&] {
    const std::string path = test::TempPath("auto.plan");
    SavePlan(plan, path);
    Plan p = LoadPlan(path);
    std::remove(path.c_str());
    return p;
  }();
  EXPECT_EQ(back.proposal, Proposal::kAuto);
  EXPECT_EQ(back.tent_vectors, plan.tent_vectors);
}

TEST(Plan, PruningAndTruncationPlanLess) {
  const auto vectors = SceneVectors(10);
  const std::string scene = WriteScene(vectors);
  PlanOptions o;
  o.prune = 0.002;
  const Plan pruned = MakePlan(scene, o);
  const Plan full = MakePlan(scene, PlanOptions{});
  EXPECT_LT(pruned.lobes.size(), full.lobes.size());
  EXPECT_GT(pruned.pruned_fraction, 0);
  // A vector needing a lobe the bake lacks is refused by name; pruned like the plan, served.
  o.budget_bytes = 1 << 16;
  const auto set = SequenceSet::Bake(PlanBakeOptions(MakePlan(scene, o)));
  try {
    const Density density(set, vectors[0]);
    FAIL() << "a lobe the plan dropped was not missed";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("which the set did not bake"), std::string::npos);
  }
  for (const auto& c : vectors) EXPECT_NO_THROW(Density(set, c, SampleMode::kMixture, o.prune));
  // Bands 3 and 4 hold 1e-4 of the energy: 0.999 of it needs degree 2 only.
  PlanOptions t;
  t.energy = 0.999;
  const Plan truncated = MakePlan(scene, t);
  EXPECT_EQ(truncated.degree, 2);
  EXPECT_EQ(truncated.scene_degree, 4);
  EXPECT_GT(truncated.energy_kept, 0.999);
  for (const LobePlan& l : truncated.lobes) EXPECT_LT(l.id.index, 9);
  double kept = 0;
  EXPECT_EQ(DegreeForEnergy({1, 0, 0}, 1.0, &kept), 0);
  EXPECT_EQ(DegreeForEnergy({1, 1, 2}, 0.5, &kept), 1);
  EXPECT_DOUBLE_EQ(kept, 0.5);
}

// Draws depend on a vector's shape, not its scale: 5e307 (whose weights overflow)
// and 1e-305 plan like 1.
TEST(Plan, DoesNotDependOnScale) {
  auto vectors = SceneVectors(3);
  const Plan one = MakePlan(WriteScene(vectors), PlanOptions{});
  for (double& v : vectors[0]) v *= 5e307;
  for (double& v : vectors[1]) v *= 1e-305;
  const Plan scaled = MakePlan(WriteScene(vectors), PlanOptions{});
  ASSERT_EQ(scaled.lobes.size(), one.lobes.size());
  PlanOptions t;
  t.energy = 0.999;
  const Plan truncated = MakePlan(WriteScene(vectors), t);  // squares overflow double here
  EXPECT_TRUE(std::isfinite(truncated.energy_kept));
  EXPECT_GT(truncated.energy_kept, 0.999);
  for (size_t k = 0; k < one.lobes.size(); ++k) {
    EXPECT_NEAR(scaled.lobes[k].draws, one.lobes[k].draws, 1e-9 * one.lobes[k].draws);
  }
}

TEST(Plan, ExactModeCountsRejectedDraws) {
  const auto vectors = SceneVectors(5);
  PlanOptions o;
  o.mode = SampleMode::kExact;
  o.budget_bytes = 1 << 16;
  const Plan plan = MakePlan(WriteScene(vectors), o);
  double expected = 0;
  const auto set = SequenceSet::Bake(PlanBakeOptions(plan));
  for (const auto& c : vectors) {
    expected += o.samples_per_vector / Density(set, c, SampleMode::kExact).Acceptance();
  }
  EXPECT_NEAR(plan.total_draws(), expected, 1e-9 * expected);
}

TEST(Plan, RoundTripsAndRefusesBadFilesByLine) {
  const Plan plan = MakePlan(WriteScene(SceneVectors(3)), PlanOptions{});
  const std::string path = test::TempPath("p.plan");
  SavePlan(plan, path);
  const Plan back = LoadPlan(path);
  ASSERT_EQ(back.lobes.size(), plan.lobes.size());
  for (size_t k = 0; k < plan.lobes.size(); ++k) {
    EXPECT_EQ(back.lobes[k].id, plan.lobes[k].id);
    EXPECT_EQ(back.lobes[k].candidates, plan.lobes[k].candidates);
    EXPECT_DOUBLE_EQ(back.lobes[k].draws, plan.lobes[k].draws);
  }
  EXPECT_EQ(back.degree, plan.degree);
  EXPECT_EQ(back.vectors, plan.vectors);
  const auto check = [&](const std::string& text, const std::string& message) {
    std::ofstream(path) << text;
    try {
      LoadPlan(path);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(message), std::string::npos) << e.what();
    }
  };
  check("x,y,z\n", ":1: not an shs plan");
  check("shs-plan 1\ndegree 2\ncolour blue\n", ":3: unknown key 'colour'");
  check("shs-plan 1\ndegree 2\nlobe 3:0+ candidates 10 draws 1\n", ":3: ");
  check("shs-plan 1\ndegree 2\nlobe 1:0 candidates 10 draws 1\n", "is not one lobe");
  check("shs-plan 1\ndegree 2\nlobe 1:0+ candidates 0 draws 1\n", "candidates 0 out of range");
  check("shs-plan 1\ndegree 2\n", "the plan has no lobes");
  // Found by fuzz_plan: values that would have been cast out of range (undefined behaviour),
  // NaN and infinity, and plans that contradict themselves.
  const std::string lobe = "lobe 0:0+ candidates 10 draws 1\n";
  check("shs-plan 1\ndegree 2\nvectors -1\n" + lobe, "vectors -1 is not a whole number");
  check("shs-plan 1\ndegree 2\nbudget_bytes 1e30\n" + lobe, "budget_bytes 1");
  check("shs-plan 1\ndegree 2\nscene_degree 1e10\n" + lobe, "scene_degree 1");
  check("shs-plan 1\ndegree 2\nprune nan\n" + lobe, "'nan' is not a finite number");
  check("shs-plan 1\ndegree 2\nenergy_kept inf\n" + lobe, "'inf' is not a finite number");
  check("shs-plan 1\ndegree 2\nenergy_kept 1.5\n" + lobe, "energy_kept 1.5 is outside [0, 1]");
  check("shs-plan 1\ndegree 2\n" + lobe + lobe, "lobe 0:0+ planned twice");
  check("shs-plan 1\ndegree 2\nlobe 2:2+ candidates 10 draws 1\ndegree 0\n", "degree given twice");
  check("shs-plan 1\ndegree 2\n" + lobe + "domain hemisphere\n", "domain after the lobes");
  check("shs-plan 1\ndegree 2\nlobe 4294967296:0+ candidates 10 draws 1\n", "not a lobe item");
  check("shs-plan 1\ndegree 2\nseed -3\n" + lobe, "seed -3 out of range");
  check("shs-plan 1\ndegree 2\nproposal kernels\n" + lobe, "unknown proposal 'kernels'");
  std::remove(path.c_str());
}

TEST(Plan, RejectsBadOptions) {
  const std::string scene = WriteScene(SceneVectors(2));
  const auto fails = [&](PlanOptions o) { EXPECT_THROW(MakePlan(scene, o), Error); };
  PlanOptions o;
  o.budget_bytes = 10;
  fails(o);
  o = {};
  o.samples_per_vector = std::nan("");
  fails(o);
  o = {};
  o.prune = 1;
  fails(o);
  o = {};
  o.energy = 0;
  fails(o);
  o = {};
  o.mode = SampleMode::kPaper;
  fails(o);
  o = {};
  o.proposal = Proposal::kKernels;  // plans bake no kernel lobe
  fails(o);
  o = {};
  o.caller_ns = -1;
  fails(o);
  o = {};
  o.mode = SampleMode::kExact;
  o.proposal = Proposal::kTent;
  fails(o);
  EXPECT_THROW(MakePlan(test::TempPath("none"), PlanOptions{}), Error);
}

}  // namespace
}  // namespace shs
