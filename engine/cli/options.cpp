#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "command.h"

namespace shs::cli {

Options::Options(std::string command, std::vector<std::string> args)
    : command_(std::move(command)), args_(std::move(args)) {}

void Options::Fail(const std::string& message) const {
  throw UsageError(command_ + ": " + message);
}

bool Options::Has(const std::string& name) const {
  for (const std::string& a : args_) {
    if (a == name || a.rfind(name + "=", 0) == 0) return true;
  }
  return false;
}

bool Options::Flag(const std::string& name) {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (*it == name) {
      args_.erase(it);
      return true;
    }
  }
  return false;
}

std::string Options::TakeValue(const std::string& name) {
  for (auto it = args_.begin(); it != args_.end(); ++it) {
    if (it->rfind(name + "=", 0) == 0) {
      std::string value = it->substr(name.size() + 1);
      args_.erase(it);
      return value;
    }
    if (*it == name) {
      if (it + 1 == args_.end()) Fail(name + " needs a value");
      std::string value = *(it + 1);
      args_.erase(it, it + 2);
      return value;
    }
  }
  return {};
}

std::string Options::Text(const std::string& name, const std::string& fallback) {
  if (!Has(name)) return fallback;
  return TakeValue(name);
}

int Options::ParseInteger(const std::string& name, const std::string& text, int lo, int hi) const {
  errno = 0;
  char* end = nullptr;
  const long value = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno != 0) Fail(name + ": '" + text + "' is not an integer");
  if (value < lo || value > hi) {
    Fail(name + ": " + text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "]");
  }
  return static_cast<int>(value);
}

int Options::Integer(const std::string& name, int fallback, int lo, int hi) {
  if (!Has(name)) return fallback;
  return ParseInteger(name, TakeValue(name), lo, hi);
}

double Options::Real(const std::string& name, double fallback, double lo, double hi) {
  if (!Has(name)) return fallback;
  const std::string text = TakeValue(name);
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0' || !std::isfinite(value)) {
    Fail(name + ": '" + text + "' is not a number");
  }
  if (value < lo || value > hi) {
    Fail(name + ": " + text + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) +
         "]");
  }
  return value;
}

std::vector<int> Options::IntegerList(const std::string& name, const std::vector<int>& fallback,
                                      int lo, int hi) {
  if (!Has(name)) return fallback;
  const std::string text = TakeValue(name);
  std::vector<int> values;
  size_t start = 0;
  while (true) {
    const size_t comma = text.find(',', start);
    values.push_back(ParseInteger(name, text.substr(start, comma - start), lo, hi));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return values;
}

void Options::Finish() const {
  if (!args_.empty()) {
    Fail(args_.front().rfind("--", 0) == 0 ? "unknown option '" + args_.front() + "'"
                                           : "unexpected argument '" + args_.front() + "'");
  }
}

}  // namespace shs::cli
