// `shs bake`: bake a sequence set and save it as a .shseq file.
#include <cstdio>
#include <memory>
#include <string>

#include "bake_options.h"
#include "command.h"
#include "common.h"
#include "shs/error.h"
#include "shs/plan.h"
#include "shs/sequence.h"

namespace shs::cli {
namespace {

int RunBake(const BakeCommandOptions& o, const CLI::App& app) {
  BakeJob job = ResolveBake(o, app);
  BakeOptions& options = job.options;
  Progress progress("bake", job.items + static_cast<double>(o.kernel_candidates));
  InstallInterruptHandler();
  options.progress = [&](double fraction) {
    progress.Update(fraction);
    return !interrupted.load();
  };
  std::shared_ptr<const SequenceSet> set;
  try {
    set = SequenceSet::Bake(options);
  } catch (const Error& e) {
    progress.Finish();
    if (e.code() != ErrorCode::kCancelled) throw;
    std::fprintf(stderr, "shs: error: bake: interrupted; nothing was written\n");
    return kInterruptedExit;
  }
  progress.Finish();
  set->Save(o.out);
  std::fprintf(stderr, "bake: %zu lobes, %llu samples, %llu bytes -> %s\n", set->lobe_count(),
               static_cast<unsigned long long>(set->total_samples()),
               static_cast<unsigned long long>(set->memory_bytes()), o.out.c_str());
  return 0;
}

}  // namespace

Command AddBakeCommand(CLI::App& parent) {
  auto o = std::make_shared<BakeCommandOptions>();
  CLI::App* app = parent.add_subcommand("bake", "Bake a sequence set into a .shseq file");
  AddBakeOptions(app, *o);
  return {app, [o, app] { return RunBake(*o, *app); }};
}

}  // namespace shs::cli
