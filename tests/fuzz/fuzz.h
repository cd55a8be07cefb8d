// What the fuzz targets share: a broken property aborts, so that libFuzzer keeps the input,
// and parsers that read files get the input as a temporary file of this process.
#pragma once

#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <span>
#include <string>

namespace shs::fuzz {

inline void Require(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "%s: %s\n", program_invocation_short_name, what);
  std::abort();
}

// Writes the input to this process's temporary file with that extension; returns its path.
inline const std::string& WriteInput(const char* extension, std::span<const uint8_t> bytes) {
  static const std::string path =
      (std::filesystem::temp_directory_path() /
       (std::string(program_invocation_short_name) + "." + std::to_string(getpid()) + extension))
          .string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  Require(f != nullptr, "cannot create the temporary file");
  const bool ok = bytes.empty() || std::fwrite(bytes.data(), bytes.size(), 1, f) == 1;
  Require(std::fclose(f) == 0 && ok, "cannot write the temporary file");
  return path;
}

}  // namespace shs::fuzz
