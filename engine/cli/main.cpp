// The `shs` command line. Exit codes: 0 success, 1 an error while working, 2 a usage error.
// Errors go to stderr as "shs: error: ...".
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "command.h"
#include "shs/error.h"

namespace {

using shs::cli::Command;

constexpr const Command* kCommands[] = {&shs::cli::kReportCommand};
constexpr const Command& kDefaultCommand = shs::cli::kReportCommand;

void PrintUsage(std::FILE* out) {
  std::fprintf(out,
               "Usage: shs [COMMAND] [OPTIONS]\n\n"
               "Importance sampling of spherical harmonic densities. Without a command, runs\n"
               "'%s' on its defaults.\n\nCommands:\n",
               kDefaultCommand.name);
  for (const Command* c : kCommands) std::fprintf(out, "  %-10s %s\n", c->name, c->summary);
  std::fprintf(out,
               "\n'shs COMMAND --help' lists a command's options. 'shs --version' prints the "
               "version.\nExit codes: 0 success, 1 error, 2 usage error.\n");
}

int Run(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (!args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
    PrintUsage(stdout);
    return 0;
  }
  if (!args.empty() && args[0] == "--version") {
    std::printf("shs %s\n", SHS_VERSION);
    return 0;
  }
  const Command* command = &kDefaultCommand;
  if (!args.empty() && args[0].rfind('-', 0) != 0) {
    command = nullptr;
    for (const Command* c : kCommands) {
      if (args[0] == c->name) command = c;
    }
    if (command == nullptr) {
      throw shs::cli::UsageError("unknown command '" + args[0] + "' (see 'shs --help')");
    }
    args.erase(args.begin());
  }
  for (const std::string& a : args) {
    if (a == "--help" || a == "-h") {
      std::printf("Usage: shs %s [OPTIONS]\n\n%s.\n\nOptions:\n%s", command->name, command->summary,
                  command->usage);
      return 0;
    }
  }
  return command->run(args);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return Run(argc, argv);
  } catch (const shs::cli::UsageError& e) {
    std::fprintf(stderr, "shs: error: %s\n", e.what());
    return 2;
  } catch (const shs::Error& e) {
    std::fprintf(stderr, "shs: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "shs: error: %s\n", e.what());
    return 1;
  }
}
