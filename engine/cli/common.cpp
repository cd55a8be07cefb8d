#include "common.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace shs::cli {

const std::map<std::string, Domain>& DomainNames() {
  static const std::map<std::string, Domain> names = {{"sphere", Domain::kSphere},
                                                      {"hemisphere", Domain::kHemisphere}};
  return names;
}

const std::map<std::string, GeneratorKind>& GeneratorNames() {
  static const std::map<std::string, GeneratorKind> names = {
      {"counter", GeneratorKind::kCounter},
      {"xorshift-jump", GeneratorKind::kXorshiftJump},
      {"xorshift-step", GeneratorKind::kXorshiftStep}};
  return names;
}

const std::map<std::string, SampleMode>& ModeNames() {
  static const std::map<std::string, SampleMode> names = {{"mixture", SampleMode::kMixture},
                                                          {"exact", SampleMode::kExact},
                                                          {"paper", SampleMode::kPaper}};
  return names;
}

const std::map<std::string, Exhaustion>& ExhaustionNames() {
  static const std::map<std::string, Exhaustion> names = {
      {"wrap", Exhaustion::kWrap}, {"extend", Exhaustion::kExtend}, {"fail", Exhaustion::kFail}};
  return names;
}

const std::map<std::string, Proposal>& ProposalNames() {
  static const std::map<std::string, Proposal> names = {
      {"auto", Proposal::kAuto}, {"lobes", Proposal::kLobes}, {"kernels", Proposal::kKernels}};
  return names;
}

Profile FindProfile(const std::string& name_or_path) {
  if (const char* directory = std::getenv("SHS_PROFILE_DIR")) {
    return LoadProfile(name_or_path, directory);
  }
  // Installed, the profiles lie in ../share/shs/profiles from the executable.
  std::error_code error;
  const auto installed =
      std::filesystem::read_symlink("/proc/self/exe", error).parent_path().parent_path() / "share" /
      "shs" / "profiles";
  if (!error && std::filesystem::is_directory(installed, error)) {
    return LoadProfile(name_or_path, installed.string());
  }
  return LoadProfile(name_or_path, SHS_PROFILE_DIR);
}

std::atomic<bool> interrupted{false};

void InstallInterruptHandler() {
  std::signal(SIGINT, [](int) { interrupted = true; });
}

namespace {

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

Progress::Progress(std::string label, double total_items)
    : label_(std::move(label)),
      total_(total_items),
      terminal_(isatty(STDERR_FILENO) != 0),
      start_(Now()) {}

void Progress::Update(double fraction) {
  if (!terminal_) return;
  const double now = Now();
  if (now - last_ < 0.2 && fraction < 1) return;
  last_ = now;
  const double elapsed = now - start_;
  const double rate = fraction * total_ / std::max(elapsed, 1e-9);
  const double left = fraction > 0 ? elapsed * (1 - fraction) / fraction : 0;
  std::fprintf(stderr, "\r%s: %3.0f%%  %.3g M/s  %.0f s left   ", label_.c_str(), 100 * fraction,
               rate * 1e-6, left);
  std::fflush(stderr);
}

void Progress::Finish() {
  if (terminal_ && last_ >= 0) std::fprintf(stderr, "\r%*s\r", 60, "");
}

}  // namespace shs::cli
