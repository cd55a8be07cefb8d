// shs-mpi's subcommands, each `shs`'s own options run across the ranks of MPI_COMM_WORLD.
#pragma once

#include <CLI/CLI.hpp>

#include "bake_options.h"
#include "sample_options.h"
#include "world.h"

namespace shs::mpi {

int RunSample(const World& world, cli::SampleOptions o, const CLI::App& app);
int RunBake(const World& world, const cli::BakeCommandOptions& o, const CLI::App& app);

}  // namespace shs::mpi
