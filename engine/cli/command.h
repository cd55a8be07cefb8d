// The `shs` command: one file per subcommand, each an options struct, a function that adds
// the subcommand and its options to the CLI11 parser, and a function that runs it.
#pragma once

#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>

namespace shs::cli {

// Validators whose messages name the bad text: "'1.5' is not an integer".
inline CLI::Validator Integer() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        errno = 0;
        char* end = nullptr;
        std::strtoll(text.c_str(), &end, 10);
        const bool ok = !text.empty() && *end == '\0' && errno == 0;
        return ok ? std::string() : "'" + text + "' is not an integer";
      },
      "INTEGER");
}

inline CLI::Validator Real() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        const bool ok = !text.empty() && *end == '\0' && std::isfinite(value);
        return ok ? std::string() : "'" + text + "' is not a finite number";
      },
      "NUMBER");
}

// A mistake on the command line found after parsing: exit code 2, like a parse error.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The subcommand a usage error belongs to, as a message prefix ("sample: "), or "".
inline std::string SubcommandPrefix(const CLI::App& app) {
  for (const CLI::App* sub : app.get_subcommands()) return sub->get_name() + ": ";
  return "";
}

struct Command {
  CLI::App* app;             // the subcommand's parser, owned by the parent
  std::function<int()> run;  // runs it with the options parsed into it
};

Command AddDemoCommand(CLI::App& parent);
Command AddBakeCommand(CLI::App& parent);
Command AddInfoCommand(CLI::App& parent);
Command AddSampleCommand(CLI::App& parent);
Command AddPdfCommand(CLI::App& parent);
Command AddReportCommand(CLI::App& parent);
Command AddSceneCommand(CLI::App& parent);
Command AddPlanCommand(CLI::App& parent);
Command AddProjectCommand(CLI::App& parent);
Command AddPlotCommand(CLI::App& parent);

}  // namespace shs::cli
