// What several subcommands share: names of the engine's enums for CLI11, interruption by
// Ctrl-C, progress on a terminal, and loading the usual inputs.
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "shs/density.h"
#include "shs/profile.h"
#include "shs/sampler.h"
#include "shs/sequence.h"

namespace shs::cli {

const std::map<std::string, Domain>& DomainNames();
const std::map<std::string, GeneratorKind>& GeneratorNames();
const std::map<std::string, SampleMode>& ModeNames();
const std::map<std::string, Exhaustion>& ExhaustionNames();
const std::map<std::string, Proposal>& ProposalNames();

// An option taking one of `names` (shown as such in --help) that sets `target`. The names
// are copied into the callback: callers pass temporaries.
template <typename E>
CLI::Option* AddChoice(CLI::App* app, const std::string& name, E& target,
                       std::map<std::string, E> names, const std::string& description) {
  std::vector<std::string> keys;
  std::string current;
  for (const auto& [key, value] : names) {
    keys.push_back(key);
    if (value == target) current = key;
  }
  return app
      ->add_option_function<std::string>(
          name, [&target, names](const std::string& key) { target = names.at(key); }, description)
      ->check(CLI::IsMember(keys))
      ->default_str(current);
}

// --partition I/N into `target` (a StreamPartition): partition I of N of the stream.
CLI::Option* AddPartition(CLI::App* app, StreamPartition& target);

// --caller-ns C into `target`: what the consumer spends beyond the engine, in ns (>= 0), which
// auto weighs; `help` says on what.
CLI::Option* AddCallerNs(CLI::App* app, double& target, const std::string& help);

// When samples repeated (counters.reused > 0), says so on stderr as `command: ...`: how many,
// the busiest lobe, and the bake size or count that would avoid it.
void WarnRepeats(const char* command, const SamplerCounters& counters, const PoolUse& busiest,
                 const SequenceSet& set, uint64_t count);

// A profile by name (NAME.json in $SHS_PROFILE_DIR, else in ../share/shs/profiles next to an
// installed shs, else in the source tree's profiles/) or by path.
Profile FindProfile(const std::string& name_or_path);

// Set by SIGINT once InstallInterruptHandler ran; long jobs poll it and stop cleanly.
extern std::atomic<bool> interrupted;
void InstallInterruptHandler();

// Exit code of a run stopped by Ctrl-C (128 + SIGINT).
inline constexpr int kInterruptedExit = 130;

// "label: 42% 180 M/s, 3 s left" on stderr, rewritten in place, at most 5 times a second;
// silent when stderr is not a terminal.
class Progress {
 public:
  Progress(std::string label, double total_items);
  void Update(double fraction);
  void Finish();

 private:
  std::string label_;
  double total_;
  bool terminal_;
  double start_, last_ = -1;
};

}  // namespace shs::cli
