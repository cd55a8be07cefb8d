// `shs sample`'s options and output format, shared with `shs-mpi sample` (engine/mpi/), which
// must take the same options and write the same bytes.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <span>
#include <string>

#include "shs/density.h"
#include "shs/sampler.h"

namespace shs::cli {

struct SampleOptions {
  std::string sequences, coeffs, out, format = "csv";
  uint64_t count = 0, stream = 0;
  StreamPartition partition;
  SampleMode mode = SampleMode::kExact;
  Proposal proposal = Proposal::kAuto;
  Exhaustion exhaustion = Exhaustion::kWrap;
  int threads = 0;
  int tent_rings = 0;
  int bound_rings = 0;
  double caller_ns = 0;
  double prune = 0;
  std::string profile;
};

// Every option of `shs sample` into `o`.
void AddSampleOptions(CLI::App* app, SampleOptions& o);
// The profile's knobs (--profile), where no option set them.
void ApplySampleProfile(SampleOptions& o, const CLI::App& app);
// One vector serves all --count samples: kAuto weighs the proposals' setup against them.
DensityOptions SampleDensityOptions(const SampleOptions& o);
SamplerOptions SampleSamplerOptions(const SampleOptions& o);
// "sample: pruning dropped ..." on stderr when --prune dropped lobes.
void ReportPruning(const Density& density);

// Draws per chunk of `shs sample` and per round of an `shs-mpi sample` rank at --threads
// `threads` (0: every core): 2^16 per thread, at most 2^20. A chunk's samples (32 bytes each)
// and their formatted bytes then stay in the caches; at 2^20 for one thread they spilled to
// memory, and exact sampling of 2^24 samples at L = 8 took 0.60 s against 0.45 s.
uint64_t ChunkDraws(int threads);

// The csv format's first line.
inline constexpr const char* kCsvHeader = "x,y,z,pdf\n";
// The samples as the file holds them, appended to `out`: csv lines (9 significant digits, as
// printf's %.9g) or f32 records (little-endian float32 x, y, z, pdf). csv lines are formatted
// on `threads` threads (0: every core).
void FormatSamples(const std::string& format, std::span<const DirectionSample<double>> samples,
                   std::string& out, int threads = 1);

}  // namespace shs::cli
