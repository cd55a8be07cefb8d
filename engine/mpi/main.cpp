// shs-mpi: `shs sample` and `shs bake` across the ranks of an MPI run, started by mpirun:
//   mpirun -n 4 shs-mpi sample ...   (the options of shs sample; the same output file)
// Every rank parses the same command line; rank 0 alone prints. A failure on any rank ends the
// run on all with one "shs: error: ..." line from rank 0 and no output file. Exit codes as shs:
// 0 success, 1 an error, 2 a usage error.
#include <mpi.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "command.h"
#include "commands.h"
#include "world.h"

namespace {

int Run(const shs::mpi::World& world, int argc, char** argv) {
  CLI::App app(
      "shs sample and shs bake across MPI ranks (start with mpirun -n P); same options, "
      "the same output file byte for byte.\nExit codes: 0 success, 1 error, 2 usage error.",
      "shs-mpi");
  app.set_version_flag("--version", "shs-mpi " SHS_VERSION);
  app.require_subcommand(1, 1);
  shs::cli::SampleOptions sample;
  CLI::App* sample_app =
      app.add_subcommand("sample", "Draw samples of a coefficient vector (as shs sample)");
  shs::cli::AddSampleOptions(sample_app, sample);
  shs::cli::BakeCommandOptions bake;
  CLI::App* bake_app =
      app.add_subcommand("bake", "Bake a sequence set into a .shseq file (as shs bake)");
  shs::cli::AddBakeOptions(bake_app, bake);
  if (argc > 1 && argv[1][0] != '-' && std::string(argv[1]) != "sample" &&
      std::string(argv[1]) != "bake") {
    if (world.root()) {
      std::fprintf(stderr, "shs: error: unknown command '%s' (shs-mpi runs sample and bake)\n",
                   argv[1]);
    }
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // Every rank parsed the same line; rank 0 speaks for all.
    if (!world.root()) return e.get_exit_code() == 0 ? 0 : 2;
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "shs: error: %s%s\n", shs::cli::SubcommandPrefix(app).c_str(), e.what());
    return 2;
  }
  CLI::App* chosen = sample_app->parsed() ? sample_app : bake_app;
  try {
    return sample_app->parsed() ? shs::mpi::RunSample(world, sample, *sample_app)
                                : shs::mpi::RunBake(world, bake, *bake_app);
  } catch (const shs::mpi::RankFailure& e) {
    if (world.root()) {
      const std::string rank =
          world.size() > 1 ? " (rank " + std::to_string(e.rank()) + ")" : std::string();
      std::fprintf(stderr, "shs: error: %s: %s%s\n", chosen->get_name().c_str(), e.what(),
                   rank.c_str());
    }
    return e.usage() ? 2 : 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  int provided = 0;
  // oneTBB's threads never call MPI: only the main thread does.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int code = 1;
  try {
    const shs::mpi::World world;
    shs::mpi::InstallStopHandler(world.root());
    code = Run(world, argc, argv);
    // Done and reported: from here a signal from mpirun (another rank's exit code) says nothing.
    shs::mpi::UninstallStopHandler();
  } catch (const std::exception& e) {
    // Outside an agreed step: this rank alone knows, so the run cannot end cleanly together.
    std::fprintf(stderr, "shs: error: %s\n", e.what());
    MPI_Abort(MPI_COMM_WORLD, 1);
  }
  MPI_Finalize();
  return code;
}
