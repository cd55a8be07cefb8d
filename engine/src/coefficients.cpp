#include "shs/coefficients.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "shs/error.h"

namespace shs {

int CoefficientDegree(size_t count) {
  const auto root = static_cast<size_t>(std::llround(std::sqrt(static_cast<double>(count))));
  return root * root == count && root > 0 ? static_cast<int>(root) - 1 : -1;
}

std::vector<double> ParseCoefficients(std::string_view text, const std::string& source) {
  std::vector<double> values;
  size_t line = 1, i = 0;
  const auto separator = [](char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == ',';
  };
  while (i < text.size()) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (separator(c)) {
      ++i;
      continue;
    }
    if (c == '#') {
      while (i < text.size() && text[i] != '\n') ++i;
      continue;
    }
    size_t end = i;
    while (end < text.size() && !separator(text[end]) && text[end] != '#') ++end;
    const std::string token(text.substr(i, end - i));
    char* stop = nullptr;
    const double value = std::strtod(token.c_str(), &stop);
    // Underflow to a denormal or to zero is a fine value; overflow, NaN and junk are not.
    if (*stop != '\0' || !std::isfinite(value)) {
      throw Error(ErrorCode::kInvalidArgument,
                  source + ":" + std::to_string(line) + ": '" + token + "' is not a finite number");
    }
    values.push_back(value);
    i = end;
  }
  if (CoefficientDegree(values.size()) < 0) {
    throw Error(ErrorCode::kInvalidArgument,
                source + ": " + std::to_string(values.size()) +
                    " numbers is not (L+1)^2 coefficients for any degree L");
  }
  return values;
}

std::vector<double> ReadCoefficients(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(ErrorCode::kIo, "cannot read '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return ParseCoefficients(text.str(), path);
}

}  // namespace shs
