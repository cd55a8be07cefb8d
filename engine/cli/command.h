// The `shs` command: one file per subcommand, each an options struct, a parse function and a
// run function, registered in main.cpp.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace shs::cli {

// A mistake on the command line: printed as "shs: error: <command>: <message>", exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Command {
  const char* name;
  const char* summary;
  const char* usage;  // options, one per line
  int (*run)(const std::vector<std::string>& args);
};

// Takes options from an argument list: --name value or --name=value.
class Options {
 public:
  Options(std::string command, std::vector<std::string> args);

  bool Flag(const std::string& name);
  bool Has(const std::string& name) const;
  std::string Text(const std::string& name, const std::string& fallback);
  int Integer(const std::string& name, int fallback, int lo, int hi);
  double Real(const std::string& name, double fallback, double lo, double hi);
  std::vector<int> IntegerList(const std::string& name, const std::vector<int>& fallback, int lo,
                               int hi);
  // Every argument must have been taken.
  void Finish() const;

  [[noreturn]] void Fail(const std::string& message) const;

 private:
  std::string TakeValue(const std::string& name);
  int ParseInteger(const std::string& name, const std::string& text, int lo, int hi) const;

  std::string command_;
  std::vector<std::string> args_;
};

extern const Command kReportCommand;

}  // namespace shs::cli
