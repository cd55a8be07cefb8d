// libFuzzer target: the command line's argument layer, shs::cli::Main with run = false.
//
// The input is split on '\0', the one byte no argument can hold, into at most kMaxArguments
// arguments after "shs". Parsing must end in exit code 0 (parsed, or --help / --version) or
// 2 (a usage error); 1, which Main returns for an exception that is not a CLI11 parse error,
// aborts, as does a crash or a sanitizer report.
#include <fcntl.h>
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "app.h"

namespace {

constexpr size_t kMaxArguments = 16;

// The process's stderr as it was, for this target's own report.
std::FILE* report = nullptr;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // Main writes a usage error to stderr for almost every input, and help to stdout. glibc's
  // stderr is a plain variable: pointed at /dev/null, it silences Main's fprintf while
  // libFuzzer (which keeps the stream it started with) and the sanitizers (which write to
  // fd 2) still report.
  report = stderr;
  stderr = std::fopen("/dev/null", "w");
  const int null = open("/dev/null", O_WRONLY | O_CLOEXEC);
  if (stderr == nullptr || null < 0 || dup2(null, STDOUT_FILENO) < 0) {
    std::fprintf(report, "fuzz_cli: cannot open /dev/null\n");
    std::abort();
  }
  close(null);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> arguments = {"shs"};
  const char* text = reinterpret_cast<const char*>(data);
  for (size_t begin = 0; begin <= size && arguments.size() <= kMaxArguments;) {
    size_t end = begin;
    while (end < size && text[end] != '\0') ++end;
    // A trailing '\0' ends the last argument rather than starting an empty one.
    if (end > begin || end < size) arguments.emplace_back(text + begin, end - begin);
    begin = end + 1;
  }
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  const int rc = shs::cli::Main(static_cast<int>(arguments.size()), argv.data(), /*run=*/false);
  if (rc != 0 && rc != 2) {
    std::fprintf(report, "fuzz_cli: exit code %d, not 0 or 2, for:", rc);
    for (const std::string& a : arguments) std::fprintf(report, " '%s'", a.c_str());
    std::fprintf(report, "\n");
    // Once more with stderr back, for Main's own message.
    stderr = report;
    shs::cli::Main(static_cast<int>(arguments.size()), argv.data(), /*run=*/false);
    std::abort();
  }
  return 0;
}
