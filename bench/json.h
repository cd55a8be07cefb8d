// What the benchmark programs write besides Google Benchmark's output: a JSON writer just big
// enough for their reports, and the machine's name for them.
#pragma once

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace shs::bench {

// Keys and values in order; non-finite numbers are written as null.
class Json {
 public:
  explicit Json(std::FILE* out) : out_(out) {}
  void Open(const char* key, char bracket) {
    Key(key);
    std::fputc(bracket, out_);
    first_ = true;
  }
  void Close(char bracket) {
    std::fputc(bracket, out_);
    first_ = false;
  }
  void Number(const char* key, double value) {
    Key(key);
    if (std::isfinite(value)) {
      std::fprintf(out_, "%.9g", value);
    } else {
      std::fputs("null", out_);
    }
  }
  void String(const char* key, const std::string& value) {
    Key(key);
    std::fputc('"', out_);
    for (char c : value) {
      if (c == '"' || c == '\\') std::fputc('\\', out_);
      if (static_cast<unsigned char>(c) >= 0x20) std::fputc(c, out_);
    }
    std::fputc('"', out_);
  }
  void Bool(const char* key, bool value) {
    Key(key);
    std::fputs(value ? "true" : "false", out_);
  }

 private:
  void Key(const char* key) {
    if (!first_) std::fputc(',', out_);
    first_ = false;
    if (key) std::fprintf(out_, "\n\"%s\":", key);
  }
  std::FILE* out_;
  bool first_ = true;
};

// The CPU model from /proc/cpuinfo.
inline std::string CpuName() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.starts_with("model name")) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

}  // namespace shs::bench
