#include "common.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <system_error>

#include "command.h"
#include "shs/error.h"

namespace shs::cli {

namespace {

// Option values are the library's own names for its enums, so the two never drift apart.
template <typename E>
std::map<std::string, E> NamesOf(std::initializer_list<E> values, const char* (*name)(E)) {
  std::map<std::string, E> names;
  for (E e : values) names.emplace(name(e), e);
  return names;
}

}  // namespace

const std::map<std::string, Domain>& DomainNames() {
  static const auto names = NamesOf({Domain::kSphere, Domain::kHemisphere}, DomainName);
  return names;
}

const std::map<std::string, GeneratorKind>& GeneratorNames() {
  static const auto names =
      NamesOf({GeneratorKind::kCounter, GeneratorKind::kXorshiftJump, GeneratorKind::kXorshiftStep},
              GeneratorKindName);
  return names;
}

const std::map<std::string, SampleMode>& ModeNames() {
  static const auto names =
      NamesOf({SampleMode::kMixture, SampleMode::kExact, SampleMode::kPaper}, SampleModeName);
  return names;
}

const std::map<std::string, Exhaustion>& ExhaustionNames() {
  static const auto names =
      NamesOf({Exhaustion::kWrap, Exhaustion::kExtend, Exhaustion::kFail}, ExhaustionName);
  return names;
}

const std::map<std::string, Proposal>& ProposalNames() {
  static const auto names = NamesOf(
      {Proposal::kAuto, Proposal::kLobes, Proposal::kKernels, Proposal::kTent, Proposal::kBound},
      ProposalName);
  return names;
}

namespace {

// "I/N" into a partition; an empty string, else what is wrong, naming the text.
std::string ParsePartition(const std::string& text, StreamPartition& out) {
  const char* const end = text.data() + text.size();
  uint64_t index = 0, count = 0;
  const auto [slash, e1] = std::from_chars(text.data(), end, index);
  bool parsed = e1 == std::errc() && slash != end && *slash == '/';
  if (parsed) {
    const auto [rest, e2] = std::from_chars(slash + 1, end, count);
    parsed = e2 == std::errc() && rest == end;
  }
  if (!parsed) return "'" + text + "' is not I/N (two integers, 0 <= I < N)";
  if (count == 0 || count > 0xFFFFFFFFull) {
    return "'" + text + "': the partition count N must be in [1, 4294967295]";
  }
  if (index >= count) return "'" + text + "': the index I must be below N";
  out = {static_cast<uint32_t>(index), static_cast<uint32_t>(count)};
  return {};
}

}  // namespace

CLI::Option* AddCallerNs(CLI::App* app, double& target, const std::string& help) {
  return app->add_option("--caller-ns", target, help)
      ->check(Real())
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
}

CLI::Option* AddPartition(CLI::App* app, StreamPartition& target) {
  return app
      ->add_option_function<std::string>(
          "--partition", [&target](const std::string& text) { ParsePartition(text, target); },
          "Partition I/N of the stream: its own disjoint share of every pool, for one of N "
          "independent consumers (processes, tiles) of one run")
      ->check(CLI::Validator(
          [](std::string& text) {
            StreamPartition unused;
            return ParsePartition(text, unused);
          },
          "I/N"));
}

void WarnRepeats(const char* command, const SamplerCounters& counters, const PoolUse& busiest,
                 const SequenceSet& set, uint64_t count) {
  if (counters.reused == 0) return;
  const int k = busiest.kernel ? set.FindKernel() : set.Find(busiest.lobe);
  const double turns = busiest.turns();
  std::fprintf(stderr,
               "%s: warning: %llu of %llu draws (%.3g%%) reused stored samples, so samples "
               "repeat: the pools wrapped %llu times, and lobe %s was drawn %.3g times its %llu "
               "stored samples",
               command, static_cast<unsigned long long>(counters.reused),
               static_cast<unsigned long long>(counters.draws),
               100.0 * static_cast<double>(counters.reused) /
                   static_cast<double>(std::max<uint64_t>(counters.draws, 1)),
               static_cast<unsigned long long>(counters.wraps),
               busiest.kernel ? "kernel" : LobeName(busiest.lobe).c_str(), turns,
               static_cast<unsigned long long>(busiest.segment));
  if (k >= 0 && std::isfinite(turns)) {
    const double candidates = std::ceil(turns * static_cast<double>(set.lobe(k).candidates));
    std::fprintf(stderr, "; bake with %s >= %.0f, or sample --count <= %.0f\n",
                 busiest.kernel ? "--kernel-candidates" : "--candidates", candidates,
                 std::floor(static_cast<double>(count) / turns));
  } else {
    std::fprintf(stderr, "; bake more candidates for it\n");
  }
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
