// The `shs` command line (app.h). Exit codes: 0 success, 1 an error while working, 2 a usage error.
// Errors go to stderr as "shs: error: ...".
#include "app.h"

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "command.h"
#include "shs/error.h"
#include "shs/proposal_costs.h"

namespace {

int Run(int argc, char** argv, bool run) {
  CLI::App app(
      "Importance sampling of spherical harmonic densities. Without a command, runs "
      "'demo' on its defaults.\nExit codes: 0 success, 1 error, 2 usage error.",
      "shs");
  app.set_version_flag("--version", "shs " SHS_VERSION);
  app.require_subcommand(0, 1);
  const std::vector<shs::cli::Command> commands = {
      shs::cli::AddDemoCommand(app),    shs::cli::AddBakeCommand(app),
      shs::cli::AddInfoCommand(app),    shs::cli::AddSampleCommand(app),
      shs::cli::AddPdfCommand(app),     shs::cli::AddReportCommand(app),
      shs::cli::AddSceneCommand(app),   shs::cli::AddPlanCommand(app),
      shs::cli::AddProjectCommand(app), shs::cli::AddPlotCommand(app)};
  const shs::cli::Command& fallback = commands.front();

  const auto known = [&](const std::string& name) {
    for (const shs::cli::Command& c : commands) {
      if (c.app->get_name() == name) return true;
    }
    return false;
  };
  if (argc > 1 && argv[1][0] != '-' && !known(argv[1])) {
    std::fprintf(stderr, "shs: error: unknown command '%s' (see 'shs --help')\n", argv[1]);
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "shs: error: %s%s\n", shs::cli::SubcommandPrefix(app).c_str(), e.what());
    return 2;
  }
  if (!run) return 0;
  // A machine's own cost model for --proposal auto (proposal_bench --calibrate writes it).
  if (const char* costs = std::getenv("SHS_PROPOSAL_COSTS"); costs != nullptr && *costs != 0) {
    shs::SetProposalCosts(shs::LoadProposalCosts(costs));
  }
  for (const shs::cli::Command& c : commands) {
    if (!c.app->parsed()) continue;
    try {
      return c.run();
    } catch (const shs::cli::UsageError& e) {
      std::fprintf(stderr, "shs: error: %s: %s\n", c.app->get_name().c_str(), e.what());
      return 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "shs: error: %s: %s\n", c.app->get_name().c_str(), e.what());
      return 1;
    }
  }
  return fallback.run();
}

}  // namespace

namespace shs::cli {

int Main(int argc, char** argv, bool run) {
  try {
    return Run(argc, argv, run);
  } catch (const shs::Error& e) {
    std::fprintf(stderr, "shs: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shs: error: %s\n", e.what());
    return 1;
  }
}

}  // namespace shs::cli
