// The proposal pieces on their own: the alias table's picks against its PMF, and the cost model
// that Proposal::kAuto decides by, from its JSON file to the decision it changes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "proposal/alias_table.h"
#include "proposal/kernel_grid.h"
#include "shs/density.h"
#include "shs/error.h"
#include "shs/proposal_costs.h"
#include "shs/rng.h"
#include "shs/sequence.h"
#include "shs/stats.h"

namespace shs {
namespace {

// The PMF is what the table picks, thresholds in steps of 2^-32: the normalized weight to
// 2^-32, exactly 0 for a zero weight, and summing to 1.
TEST(AliasTable, PMFIsTheNormalizedWeight) {
  const std::vector<double> w = {3, 0, 1, 0.5, 7.25, 1e-9};
  double total = 0;
  for (double x : w) total += x;
  const detail::AliasTable table(w);
  ASSERT_EQ(table.size(), w.size());
  double sum = 0;
  for (uint32_t i = 0; i < w.size(); ++i) {
    EXPECT_NEAR(table.PMF(i), w[i] / total, 0x1p-32) << "entry " << i;
    sum += table.PMF(i);
  }
  EXPECT_EQ(table.PMF(1), 0);
  EXPECT_NEAR(sum, 1, 1e-15);
}

// Picks of hashed words fit the PMF (chi-square), and a zero weight is never picked.
TEST(AliasTable, SampleFollowsThePMF) {
  const std::vector<double> w = {5, 1, 0, 2.5, 0.25, 9, 3, 0.75, 4, 1.5, 0, 6};
  const detail::AliasTable table(w);
  constexpr uint64_t kDraws = 1 << 20;
  std::vector<double> observed(w.size()), expected(w.size());
  for (uint64_t d = 0; d < kDraws; ++d) observed[table.Sample(CounterRng::Hash(42, d))] += 1;
  for (uint32_t i = 0; i < w.size(); ++i) {
    expected[i] = table.PMF(i) * kDraws;
    if (w[i] == 0) {
      EXPECT_EQ(observed[i], 0) << "entry " << i;
    }
  }
  EXPECT_GT(PearsonChiSquare(observed, expected).p_value, 1e-4);
}

// Every word maps to an entry, and the words of a slot split by its threshold: the exact
// share of each entry over a full sweep of the low 32 bits is its PMF to 2^-32 (and here, with
// weights summing to 16, the weight's share exactly).
TEST(AliasTable, SweepGivesExactShares) {
  const std::vector<double> w = {1, 2, 3, 10};
  const detail::AliasTable table(w);
  std::vector<double> share(w.size());
  constexpr uint64_t kSteps = 1 << 12;  // low 32 bits in steps of 2^20
  for (uint64_t slot = 0; slot < w.size(); ++slot) {
    // A high half that scales to this slot.
    const uint64_t high = ((slot << 32) + (uint64_t{1} << 31)) / w.size();
    for (uint64_t k = 0; k < kSteps; ++k) {
      share[table.Sample((high << 32) | (k << 20))] += 1.0 / (kSteps * w.size());
    }
  }
  for (uint32_t i = 0; i < w.size(); ++i) {
    EXPECT_NEAR(share[i], table.PMF(i), 1e-3);
    // Dyadic shares are exact in the table's fixed point: the PMF is the weight's share, and
    // the large entry left over at the end keeps its own slot.
    EXPECT_EQ(table.PMF(i), w[i] / 16) << "entry " << i;
  }
}

// Past the stack scratch (n > 512) and at the ends of double's range: zero weights are never
// picked, the PMF is the normalized weight, and a sum that is not positive and finite is
// refused by name.
TEST(AliasTable, LargeTinyAndBadSums) {
  std::vector<double> w(1000);
  for (size_t i = 0; i < w.size(); ++i) w[i] = i % 3 == 0 ? 0.0 : 1.0 + static_cast<double>(i % 7);
  double total = 0;
  for (double x : w) total += x;
  for (double scale : {1.0, 1e-305, 1e300}) {
    SCOPED_TRACE(scale);
    std::vector<double> scaled(w);
    for (double& x : scaled) x *= scale;
    const detail::AliasTable table(scaled);
    double sum = 0;
    for (uint32_t i = 0; i < w.size(); ++i) {
      if (w[i] == 0) {
        ASSERT_EQ(table.PMF(i), 0) << "entry " << i;
      }
      ASSERT_NEAR(table.PMF(i), w[i] / total, 0x1p-32) << "entry " << i;
      sum += table.PMF(i);
    }
    EXPECT_NEAR(sum, 1, 1e-12);
    for (uint64_t d = 0; d < 4096; ++d) {
      ASSERT_NE(w[table.Sample(CounterRng::Hash(7, d))], 0) << "draw " << d;
    }
  }
  for (double bad : {0.0, std::numeric_limits<double>::infinity()}) {
    const std::vector<double> v = {1.0, bad};
    try {
      const detail::AliasTable table(bad == 0 ? std::vector<double>{0.0, 0.0} : v);
      ADD_FAILURE() << "no shs::Error for a sum of " << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("the weights sum to"), std::string::npos) << e.what();
    }
  }
}

TEST(ProposalCosts, DefaultsAreTheDocumentedOnes) {
  const ProposalCosts c = GetProposalCosts();
  EXPECT_EQ(c.draw_ns, 6.4);
  EXPECT_EQ(c.basis_ns, 0.0495);
  EXPECT_EQ(c.kernel_draw_ns, 2);
  EXPECT_EQ(c.setup_ns, 1100);
  EXPECT_EQ(c.setup_unit_ns, 0.125);
  EXPECT_EQ(c.tent_draw_ns, 10.7);
  EXPECT_EQ(c.tent_setup_ns, 500);
  EXPECT_EQ(c.tent_setup_unit_ns, 0.063);
  EXPECT_EQ(c.exact_draw_ns, 8.5);
  EXPECT_EQ(c.bound_draw_ns, 13.2);
  EXPECT_EQ(c.bound_setup_ns, 0);
  EXPECT_EQ(c.bound_setup_unit_ns, 0.129);
}

TEST(ProposalCosts, ParsesItsFile) {
  const ProposalCosts c = ParseProposalCosts(
      R"({"description": "a machine", "draw_ns": 9.5, "setup_unit_ns": 0.5, "exact_draw_ns": 3,
          "bound_setup_unit_ns": 0.3})",
      "test");
  EXPECT_EQ(c.bound_setup_unit_ns, 0.3);
  EXPECT_EQ(c.draw_ns, 9.5);
  EXPECT_EQ(c.setup_unit_ns, 0.5);
  EXPECT_EQ(c.exact_draw_ns, 3);
  EXPECT_EQ(c.basis_ns, ProposalCosts{}.basis_ns);  // absent: the default
  for (const char* bad : {R"({"draw_ns": -1})", R"({"draw_ns": 0})", R"({"exact_draw_ns": -1})",
                          R"({"speed": 1})", R"({"setup_ns": 1, "setup_ns": 2})",
                          R"({"basis_ns": "fast"})", "[]", R"({"draw_ns": 1} x)"}) {
    EXPECT_THROW(ParseProposalCosts(bad, "test"), Error) << bad;
  }
  EXPECT_THROW(LoadProposalCosts("/nonexistent/costs.json"), Error);
}

TEST(ProposalCosts, SetRefusesWhatIsNoCost) {
  ProposalCosts c;
  c.setup_ns = -1;
  EXPECT_THROW(SetProposalCosts(c), Error);
  c = ProposalCosts{};
  c.basis_ns = std::nan("");
  EXPECT_THROW(SetProposalCosts(c), Error);
  c = ProposalCosts{};
  c.draw_ns = 0;
  EXPECT_THROW(SetProposalCosts(c), Error);
  EXPECT_EQ(GetProposalCosts().draw_ns, ProposalCosts{}.draw_ns);  // unchanged
}

// A sharp zonal lobe, the heat kernel exp(-l (l + 1) / 2 kappa) about +z.
std::vector<double> SharpLobe(int degree, double kappa) {
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)), 0.0);
  for (int l = 0; l <= degree; ++l) {
    c[BasisIndex(l, 0)] =
        std::sqrt((2 * l + 1) / (4 * M_PI)) * std::exp(-l * (l + 1) / (2 * kappa));
  }
  return c;
}

// The costs decide kAuto: a sharp lobe at L = 24 in exact mode takes the kernels with the
// defaults, the lobes once the kernels' setup is priced at a second, and the kernels again once
// restored.
TEST(ProposalCosts, DecideAuto) {
  BakeOptions o;
  o.degree = 24;
  o.candidates = 1 << 10;
  o.kernel_candidates = 1 << 16;
  const auto set = SequenceSet::Bake(o);
  const auto sharp = SharpLobe(24, 60);
  const auto choice = [&] {
    return Density(set, sharp, SampleMode::kExact, 0, Proposal::kAuto, 4096).proposal();
  };
  ASSERT_EQ(choice(), Proposal::kKernels);
  ProposalCosts slow_setup;
  slow_setup.setup_ns = 1e9;
  SetProposalCosts(slow_setup);
  EXPECT_EQ(choice(), Proposal::kLobes);
  SetProposalCosts(ProposalCosts{});
  EXPECT_EQ(choice(), Proposal::kKernels);
}

}  // namespace
}  // namespace shs
