// `shs-mpi bake`: `shs bake` across MPI ranks, saving the same file byte for byte. The bake's
// jobs (its lobes, each a stream of its own) are split into contiguous ranges balanced by their
// candidates; each rank bakes its range into a part, rank 0 gathers the parts, joins them into
// the set and saves it (a temporary name, then a rename).
#include <cstdio>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "bake_options.h"
#include "commands.h"
#include "common.h"
#include "inject.h"
#include "shs/sequence.h"
#include "world.h"

namespace shs::mpi {
namespace {

// Job j goes to the rank whose share of the candidates holds the job's midpoint: contiguous
// ranges, each about total / ranks candidates. Returns rank r's first job and count; a rank
// with none starts where the next rank's range does, so that the parts still tile the jobs.
std::pair<size_t, size_t> MyJobs(const std::vector<uint64_t>& candidates, int rank, int ranks) {
  const double total =
      static_cast<double>(std::accumulate(candidates.begin(), candidates.end(), uint64_t{0}));
  size_t below = 0, count = 0;
  double before = 0;
  for (const uint64_t n : candidates) {
    const double middle = before + 0.5 * static_cast<double>(n);
    before += static_cast<double>(n);
    const int owner = std::min(ranks - 1, static_cast<int>(middle / total * ranks));
    below += owner < rank ? 1 : 0;
    count += owner == rank ? 1 : 0;
  }
  return {below, count};
}

}  // namespace

int RunBake(const World& world, const cli::BakeCommandOptions& o, const CLI::App& app) {
  cli::BakeJob job;
  std::vector<uint64_t> candidates;
  world.Agree([&] {
    job = cli::ResolveBake(o, app);
    candidates = SequenceSet::BakeJobCandidates(job.options);
  });
  const std::pair<size_t, size_t> jobs = MyJobs(candidates, world.rank(), world.size());
  // Progress on rank 0, of its own part: the ranks' parts are about equal.
  cli::Progress progress("bake", 1.0);
  if (world.root()) {
    job.options.progress = [&](double fraction) {
      progress.Update(fraction);
      return true;
    };
  }
  std::vector<uint8_t> part;
  world.Agree([&] {
    part = SequenceSet::BakePart(job.options, jobs.first, jobs.second);
    InjectedFailure(world.rank());
  });
  progress.Finish();
  std::vector<std::vector<uint8_t>> parts = world.Gather(std::move(part));
  world.Agree([&] {
    if (!world.root()) return;
    const auto set = SequenceSet::JoinParts(job.options, parts);
    set->Save(o.out);
    std::fprintf(stderr, "bake: %zu lobes, %llu samples, %llu bytes -> %s, on %d ranks\n",
                 set->lobe_count(), static_cast<unsigned long long>(set->total_samples()),
                 static_cast<unsigned long long>(set->memory_bytes()), o.out.c_str(), world.size());
  });
  return 0;
}

}  // namespace shs::mpi
