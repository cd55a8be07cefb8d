#include "shs/coefficients.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "shs/error.h"
#include "shs/file.h"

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
    // stop must reach the token's end, not a NUL inside it.
    if (stop != token.c_str() + token.size() || !std::isfinite(value)) {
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

void SaveCoefficients(const std::string& path, const std::vector<double>& coeffs,
                      const std::string& comment) {
  const int degree = CoefficientDegree(coeffs.size());
  if (degree < 0) {
    throw Error(ErrorCode::kInvalidArgument, "SaveCoefficients: " + std::to_string(coeffs.size()) +
                                                 " values is not (L+1)^2 for any degree L");
  }
  AtomicFile file(path);
  std::FILE* f = file.stream();
  std::fprintf(f, "# %s\n", comment.c_str());
  for (int l = 0; l <= degree; ++l) {
    for (int m = -l; m <= l; ++m) {
      std::fprintf(f, m < l ? "%.17g " : "%.17g\n", coeffs[static_cast<size_t>(l) * (l + 1) + m]);
    }
  }
  file.Commit();
}

}  // namespace shs
