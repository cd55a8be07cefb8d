// The cost model through the shs command: SHS_PROPOSAL_COSTS changes what --proposal auto picks
// (and only that: the samples are those of the proposal picked), and a file that cannot be
// used is an error, never silently ignored.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "shs/basis.h"
#include "support.h"

namespace shs {
namespace {

// Runs `ENV shs ARGS` with stderr to `log`; returns the exit status.
int Shs(const std::string& env, const std::string& args, const std::string& log = "/dev/null") {
  const std::string command = env + " " + SHS_BINARY + " " + args + " 2>" + log + " >/dev/null";
  return std::system(command.c_str());
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class CliCosts : public ::testing::Test {
 protected:
  void SetUp() override {
    // A sharp zonal lobe at L = 24, where exact mode's kernels beat the lobes by the defaults.
    std::ofstream out(coeffs_);
    for (int l = 0; l <= 24; ++l) {
      for (int m = -l; m <= l; ++m) {
        out << (m == 0 ? std::sqrt((2 * l + 1) / (4 * M_PI)) * std::exp(-l * (l + 1) / 120.0) : 0)
            << "\n";
      }
    }
    out.close();
    ASSERT_EQ(Shs("",
                  "bake --domain sphere --degree 24 --candidates 1024 --kernel-candidates "
                  "65536 --out " +
                      set_),
              0);
  }

  // The samples of `proposal` (and `env`) as bytes.
  std::string Sample(const std::string& proposal, const std::string& env = "") {
    const std::string out = test::TempPath("s.f32");
    EXPECT_EQ(Shs(env, "sample --sequences " + set_ + " --coeffs " + coeffs_ +
                           " --count 4096 --mode exact --format f32 --proposal " + proposal +
                           " --out " + out),
              0);
    return Slurp(out);
  }

  const std::string coeffs_ = test::TempPath("c.txt"), set_ = test::TempPath("k.shseq");
};

TEST_F(CliCosts, EnvironmentDecidesAuto) {
  const std::string kernels = Sample("kernels"), lobes = Sample("lobes");
  ASSERT_NE(kernels, lobes);
  EXPECT_EQ(Sample("auto"), kernels);
  const std::string costs = test::TempPath("costs.json");
  std::ofstream(costs) << R"({"description": "a slow setup", "setup_ns": 1e9})";
  EXPECT_EQ(Sample("auto", "SHS_PROPOSAL_COSTS=" + costs), lobes);
  EXPECT_EQ(Sample("kernels", "SHS_PROPOSAL_COSTS=" + costs), kernels);  // forced stays forced
}

TEST_F(CliCosts, AnUnusableFileIsAnError) {
  const std::string log = test::TempPath("log.txt"), costs = test::TempPath("bad.json");
  std::ofstream(costs) << R"({"setup_ns": -5})";
  for (const std::string& path : {std::string("/nonexistent/costs.json"), costs}) {
    const std::string out = test::TempPath("never.f32");
    std::remove(out.c_str());
    EXPECT_NE(
        Shs("SHS_PROPOSAL_COSTS=" + path,
            "sample --sequences " + set_ + " --coeffs " + coeffs_ + " --count 16 --out " + out,
            log),
        0);
    EXPECT_NE(Slurp(log).find("shs: error:"), std::string::npos) << Slurp(log);
    EXPECT_NE(Slurp(log).find(path), std::string::npos) << Slurp(log);
    EXPECT_FALSE(std::ifstream(out).good());  // nothing written
  }
}

}  // namespace
}  // namespace shs
