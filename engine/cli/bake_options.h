// `shs bake`'s options, shared with `shs-mpi bake` (engine/mpi/), which must bake the same set.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>

#include "shs/sequence.h"

namespace shs::cli {

struct BakeCommandOptions {
  Domain domain = Domain::kSphere;
  int degree = 4;
  uint64_t candidates = uint64_t{1} << 20;
  uint64_t seed = 1;
  uint64_t kernel_candidates = 0;
  GeneratorKind generator = GeneratorKind::kCounter;
  std::string lobes = "all";
  std::string plan, profile;
  int threads = 0;
  std::string out;
};

// What to bake, and the candidates it draws (the progress bar's items).
struct BakeJob {
  BakeOptions options;
  double items = 0;
};

// Every option of `shs bake` into `o`.
void AddBakeOptions(CLI::App* app, BakeCommandOptions& o);
// What the options ask for (a plan's lobes, or the chosen ones with a profile's defaults), with
// --kernel-candidates and --threads; a bad combination throws UsageError.
BakeJob ResolveBake(const BakeCommandOptions& o, const CLI::App& app);

}  // namespace shs::cli
