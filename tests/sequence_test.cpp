// Baking and .shseq files: lobe selections, determinism across thread counts and generators,
// the stored samples' distribution, round trips, and damage of every kind detected.
#include "shs/sequence.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "sequence_format.h"
#include "shs/error.h"
#include "shs/sampler.h"
#include "shs/stats.h"
#include "shs/warp.h"
#include "support.h"

namespace shs {
namespace {

BakeOptions Options(Domain domain, int degree, uint64_t candidates,
                    GeneratorKind generator = GeneratorKind::kCounter) {
  BakeOptions o;
  o.domain = domain;
  o.degree = degree;
  o.candidates = candidates;
  o.generator = generator;
  o.seed = 42;
  return o;
}

template <class F>
ErrorCode CodeOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.code();
  }
  ADD_FAILURE() << "no shs::Error";
  return ErrorCode::kInternal;
}

TEST(LobeSpec, ParsesBandsFunctionsAndSigns) {
  EXPECT_EQ(AllLobes(2).size(), 17u);  // 9 functions x 2 signs, minus Y_0^0-
  EXPECT_EQ(ParseLobeSpec("all", 2).size(), 17u);
  EXPECT_EQ(ParseLobeSpec("0", 3).size(), 1u);
  EXPECT_EQ(ParseLobeSpec("1-2", 3).size(), 16u);
  const auto one = ParseLobeSpec("2:-1+", 3);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0], (LobeId{BasisIndex(2, -1), Sign::kPositive}));
  EXPECT_EQ(ParseLobeSpec("2:1,2:1-,1", 3).size(), 8u);  // duplicates merge
  EXPECT_EQ(LobeName({BasisIndex(2, -1), Sign::kNegative}), "Y_2^-1-");
  for (const char* bad : {"5", "2:3", "x", "0:0-", "1:", "-1", "2:1*", "4294967296:0+"}) {
    EXPECT_EQ(CodeOf([&] { ParseLobeSpec(bad, 3); }), ErrorCode::kInvalidArgument) << bad;
  }
}

TEST(Bake, IsBitIdenticalForAnyThreadCount) {
  BakeOptions o = Options(Domain::kSphere, 3, 200000);
  o.threads = 1;
  const auto one = SequenceSet::Bake(o);
  for (int threads : {2, 8}) {
    o.threads = threads;
    const auto many = SequenceSet::Bake(o);
    ASSERT_EQ(one->bytes().size(), many->bytes().size());
    EXPECT_TRUE(std::equal(one->bytes().begin(), one->bytes().end(), many->bytes().begin()))
        << threads << " threads";
  }
}

TEST(Bake, XorshiftStepAndJumpStoreTheSameSkips) {
  const auto step =
      SequenceSet::Bake(Options(Domain::kHemisphere, 2, 100000, GeneratorKind::kXorshiftStep));
  const auto jump =
      SequenceSet::Bake(Options(Domain::kHemisphere, 2, 100000, GeneratorKind::kXorshiftJump));
  ASSERT_EQ(step->lobe_count(), jump->lobe_count());
  for (size_t k = 0; k < step->lobe_count(); ++k) {
    const auto a = step->SkipBytes(k), b = jump->SkipBytes(k);
    ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin(), b.end())) << "lobe " << k;
  }
}

TEST(Bake, AcceptsAtTheRateMassOverBoundTimesArea) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto set = SequenceSet::Bake(Options(domain, 4, 1 << 16));
    for (size_t k = 0; k < set->lobe_count(); ++k) {
      const StoredLobe l = set->lobe(k);
      const double p = l.mass / (l.bound * DomainArea(domain));
      const double sigma = std::sqrt(p * (1 - p) * l.candidates);
      EXPECT_NEAR(double(l.samples), p * l.candidates, 5 * sigma + 1) << LobeName(l.id);
    }
  }
}

TEST(Bake, StoresAboutOneBytePerSample) {
  const auto set = SequenceSet::Bake(Options(Domain::kSphere, 8, 1 << 16));
  EXPECT_LT(double(set->memory_bytes()) / set->total_samples(), 1.05);
}

// Replays every stored sample of a lobe through a sampler whose density is that lobe alone
// (coefficient +-1 on its basis function), and tests them against Y^s / M.
TEST(Bake, StoredSamplesAreDistributedAsTheirLobe) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    const auto set = SequenceSet::Bake(Options(domain, 3, 1 << 20));
    for (const LobeId lobe :
         {LobeId{BasisIndex(1, 0), Sign::kNegative}, LobeId{BasisIndex(2, -2), Sign::kPositive},
          LobeId{BasisIndex(3, 1), Sign::kNegative}, LobeId{BasisIndex(3, 0), Sign::kPositive}}) {
      std::vector<double> c(static_cast<size_t>(BasisCount(3)), 0.0);
      c[static_cast<size_t>(lobe.index)] = lobe.sign == Sign::kPositive ? 1 : -1;
      const Density density(set, c, SampleMode::kMixture);
      const StoredLobe stored = set->lobe(static_cast<size_t>(set->Find(lobe)));
      // Fewer samples than the pool holds: a wrap continues from the start without repeats.
      Sampler sampler(set, 0);
      std::vector<DirectionSample<double>> samples(std::min<uint64_t>(stored.samples, 200000));
      sampler.Sample<double>(density, samples);
      std::vector<Vector3d> w;
      w.reserve(samples.size());
      for (const auto& s : samples) w.push_back({s.x, s.y, s.z});
      const DirectionGrid grid{domain, 8, 16};
      const auto expected = ExpectedCounts(
          grid,
          [&](size_t n, const double* x, const double* y, const double* z, double* out) {
            density.ProposalPDF({x, n}, {y, n}, {z, n}, {out, n});
          },
          double(w.size()));
      const ChiSquareResult r = PearsonChiSquare(Histogram(grid, w), expected);
      EXPECT_GT(r.p_value, test::kChiSquareAlpha)
          << DomainName(domain) << " " << LobeName(lobe) << " of " << stored.samples;
    }
  }
}

TEST(SequenceFile, RoundTripsThroughAFile) {
  const auto set = SequenceSet::Bake(Options(Domain::kHemisphere, 2, 5000));
  const std::string path = ::testing::TempDir() + "/round_trip.shseq";
  set->Save(path);
  const auto loaded = SequenceSet::Load(path);
  EXPECT_TRUE(std::equal(set->bytes().begin(), set->bytes().end(), loaded->bytes().begin(),
                         loaded->bytes().end()));
  EXPECT_EQ(loaded->domain(), Domain::kHemisphere);
  EXPECT_EQ(loaded->degree(), 2);
  EXPECT_EQ(loaded->seed(), 42u);
  std::remove(path.c_str());
  EXPECT_EQ(CodeOf([&] { SequenceSet::Load(path); }), ErrorCode::kIo);
}

std::string MessageOf(const std::vector<uint8_t>& bytes) {
  try {
    SequenceSet::FromBytes(bytes);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(SequenceFile, EveryFlippedByteIsDetected) {
  const auto set = SequenceSet::Bake(Options(Domain::kSphere, 1, 3000));
  const std::vector<uint8_t> good(set->bytes().begin(), set->bytes().end());
  ASSERT_LT(good.size(), 10000u);
  for (size_t i = 0; i < good.size(); ++i) {
    std::vector<uint8_t> bad = good;
    bad[i] ^= 0x5A;
    ASSERT_NE(MessageOf(bad), "") << "byte " << i << " of " << good.size();
  }
}

TEST(SequenceFile, TruncatedForeignAndNewerFilesAreRefusedByName) {
  const auto set = SequenceSet::Bake(Options(Domain::kSphere, 1, 3000));
  const std::vector<uint8_t> good(set->bytes().begin(), set->bytes().end());
  for (size_t keep : {size_t{0}, size_t{7}, size_t{100}, good.size() / 2, good.size() - 1}) {
    const std::vector<uint8_t> cut(good.begin(), good.begin() + static_cast<ptrdiff_t>(keep));
    EXPECT_NE(MessageOf(cut).find("truncated"), std::string::npos) << keep << " bytes";
  }
  std::vector<uint8_t> foreign(good.size(), 'x');
  EXPECT_NE(MessageOf(foreign).find("bad magic"), std::string::npos);
  std::vector<uint8_t> newer = good;
  newer[8] = detail::kFormatVersion + 1;  // the version field
  EXPECT_NE(MessageOf(newer).find("newer"), std::string::npos);
  EXPECT_EQ(CodeOf([&] { SequenceSet::FromBytes(newer); }), ErrorCode::kUnsupported);
}

// Found by fuzz_sequence: a resealed file (fresh checksum) whose lobe record carries another
// bound or mass than the lobe's own made extension spin (a huge bound) or pdfs overflow (a
// tiny one).
TEST(SequenceFile, MassesAndBoundsMustBeTheLobesOwn) {
  const auto set = SequenceSet::Bake(Options(Domain::kSphere, 1, 3000));
  const std::vector<uint8_t> good(set->bytes().begin(), set->bytes().end());
  detail::FileHeader h;
  std::memcpy(&h, good.data(), sizeof h);
  for (size_t field : {offsetof(detail::LobeRecord, mass), offsetof(detail::LobeRecord, bound)}) {
    for (double factor : {1e6, 1e-6, 1 + 1e-6}) {
      std::vector<uint8_t> bad = good;
      double value;
      const size_t at = h.lobe_offset + sizeof(detail::LobeRecord) + field;  // lobe 1
      std::memcpy(&value, bad.data() + at, 8);
      value *= factor;
      std::memcpy(bad.data() + at, &value, 8);
      const uint64_t sum = detail::Checksum(std::span<const uint8_t>(bad).first(bad.size() - 8));
      std::memcpy(bad.data() + bad.size() - 8, &sum, 8);
      EXPECT_NE(MessageOf(bad).find("mass or bound is not that of Y_1^"), std::string::npos)
          << MessageOf(bad);
    }
  }
}

// The loader's skip check, the way it read skips before it read runs of them in SIMD: one skip
// at a time. Only the payload of `bytes` may differ from `good`'s; returns the first error's
// text, or "" where the skips are sound.
std::string ReferenceSkipError(const SequenceSet& good, const std::vector<uint8_t>& bytes) {
  const uint64_t interval = good.checkpoint_interval();
  for (size_t k = 0; k < good.lobe_count(); ++k) {
    const StoredLobe lobe = good.lobe(k);
    const size_t begin = static_cast<size_t>(good.SkipBytes(k).data() - good.bytes().data());
    const std::span<const uint8_t> skips(bytes.data() + begin, lobe.bytes);
    uint64_t byte = 0, candidate = 0;
    for (uint64_t sample = 0; sample < lobe.samples; ++sample) {
      if (sample % interval == 0) {
        const LobeCursor c = good.Checkpoint(k, sample / interval);
        if (c.byte != byte || c.candidate != candidate) {
          return "checkpoint " + std::to_string(sample / interval) + " does not match its skips";
        }
      }
      uint64_t skip = 0;
      if (byte >= skips.size() || !ReadSkip(skips, byte, skip)) {
        return "skips end before sample " + std::to_string(sample);
      }
      if (skip >= lobe.candidates - candidate) return "skips pass the baked candidate count";
      candidate += skip + 1;
    }
    if (byte != skips.size()) return "stray bytes after the last skip";
  }
  return "";
}

// The loader reads runs of plain skips a vector at a time (simd::SkipRun) and escapes one by
// one: every payload byte changed (and the file resealed) must meet the same verdict, with
// the same message, as the one-skip-at-a-time reference: short checkpoint intervals, so
// that runs end at checkpoints, at escapes (255 written in) and at the lobes' ends.
TEST(SequenceFile, SkipChecksAgreeWithOneSkipAtATime) {
  BakeOptions o = Options(Domain::kSphere, 2, 1500);
  o.checkpoint_interval = 37;
  const auto set = SequenceSet::Bake(o);
  const std::vector<uint8_t> good(set->bytes().begin(), set->bytes().end());
  detail::FileHeader h;
  std::memcpy(&h, good.data(), sizeof h);
  ASSERT_EQ(ReferenceSkipError(*set, good), "");
  size_t refused = 0, accepted = 0;
  for (uint64_t at = h.payload_offset; at < h.payload_offset + h.payload_bytes; ++at) {
    for (const int value : {good[at] + 1, 0, 254, 255}) {
      std::vector<uint8_t> bad = good;
      bad[at] = static_cast<uint8_t>(value);
      const uint64_t sum = detail::Checksum(std::span<const uint8_t>(bad).first(bad.size() - 8));
      std::memcpy(bad.data() + bad.size() - 8, &sum, 8);
      const std::string expected = ReferenceSkipError(*set, bad), message = MessageOf(bad);
      if (expected.empty()) {
        ASSERT_EQ(message, "") << "byte " << at << " = " << value;
        ++accepted;
      } else {
        ASSERT_NE(message.find(expected), std::string::npos)
            << "byte " << at << " = " << value << ": " << message << " (expected " << expected
            << ")";
        ++refused;
      }
    }
  }
  // Both verdicts occur: a later skip one larger can still fit the lobe's candidates.
  EXPECT_GT(refused, 1000u);
  EXPECT_GT(accepted, 0u);
}

// Files written by earlier builds (the fuzzer's seeds, 2026-12-14: counter and xorshift
// generators, both domains, the kernel's lobe) load: the checksum and the checks are the same.
TEST(SequenceFile, FilesOfEarlierBuildsStillLoad) {
  for (const char* name : {"sphere_degree1", "sphere_degree2_kernel", "hemisphere_degree2",
                           "sphere_degree1_xorshift_jump", "two_lobes_xorshift_step"}) {
    const std::string path =
        std::string(SHS_SOURCE_DIR) + "/tests/fuzz/corpus/fuzz_sequence/" + name + ".shseq";
    EXPECT_NO_THROW(SequenceSet::Load(path)) << path;
  }
}

TEST(SequenceFile, SavingIntoAMissingDirectoryFailsCleanly) {
  const auto set = SequenceSet::Bake(Options(Domain::kSphere, 1, 1000));
  EXPECT_EQ(CodeOf([&] { set->Save("/nonexistent-dir/x.shseq"); }), ErrorCode::kIo);
}

TEST(Bake, RejectsBadOptions) {
  BakeOptions o = Options(Domain::kSphere, 2, 1000);
  o.candidates = 0;
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kInvalidArgument);
  o = Options(Domain::kSphere, kMaxLobeDegree + 1, 1000);
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kInvalidArgument);
  o = Options(Domain::kSphere, 2, 1000);
  o.lobes = {{BasisIndex(3, 0), Sign::kPositive}};
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kInvalidArgument);
  o.lobes = {{0, Sign::kNegative}};
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kInvalidArgument);
}

TEST(Bake, CanBeCancelled) {
  BakeOptions o = Options(Domain::kSphere, 4, 1 << 20);
  o.progress = [](double fraction) { return fraction < 0.1; };
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kCancelled);
}

TEST(Bake, BakesOnlyTheChosenLobes) {
  BakeOptions o = Options(Domain::kSphere, 3, 1000);
  o.lobes = ParseLobeSpec("0,2:1+", 3);
  const auto set = SequenceSet::Bake(o);
  EXPECT_EQ(set->lobe_count(), 2u);
  EXPECT_GE(set->Find({BasisIndex(2, 1), Sign::kPositive}), 0);
  EXPECT_EQ(set->Find({BasisIndex(2, 1), Sign::kNegative}), -1);
}

// Pools sized per lobe (what a plan asks for): each lobe gets its own count, stored samples
// follow it, and inconsistent requests are refused by name.
TEST(Bake, SizesEachLobeAsAsked) {
  BakeOptions o = Options(Domain::kSphere, 3, 1);
  o.lobes = ParseLobeSpec("0,1:0+,2:1-", 3);
  o.lobe_candidates = {50000, 2000, 70000};
  const auto set = SequenceSet::Bake(o);
  ASSERT_EQ(set->lobe_count(), 3u);
  for (size_t k = 0; k < o.lobes.size(); ++k) {
    const StoredLobe lobe = set->lobe(static_cast<size_t>(set->Find(o.lobes[k])));
    EXPECT_EQ(lobe.candidates, o.lobe_candidates[k]) << LobeName(o.lobes[k]);
    const double expected = o.lobe_candidates[k] * lobe.mass / (lobe.bound * DomainArea(o.domain));
    EXPECT_NEAR(lobe.samples, expected, 5 * std::sqrt(expected) + 1) << LobeName(o.lobes[k]);
  }
  // The same lobe baked alone with the same count stores the same skips.
  BakeOptions alone = Options(Domain::kSphere, 3, 70000);
  alone.lobes = {o.lobes[2]};
  const auto single = SequenceSet::Bake(alone);
  EXPECT_TRUE(std::ranges::equal(single->SkipBytes(0), set->SkipBytes(set->Find(o.lobes[2]))));

  o.lobe_candidates = {1, 2};
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kInvalidArgument);
  o.lobe_candidates = {1, 0, 3};
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kInvalidArgument);
  o.lobes = ParseLobeSpec("0", 3);
  o.lobes.push_back(o.lobes[0]);
  o.lobe_candidates = {10, 20};
  EXPECT_EQ(CodeOf([&] { SequenceSet::Bake(o); }), ErrorCode::kInvalidArgument);
}

// Parts baked apart and joined (shs-mpi bake): the bytes of one Bake, for any split, with the
// kernel's lobe and per-lobe counts; damaged, missing or misordered parts are refused by name.
TEST(Bake, PartsJoinToTheWholeBake) {
  BakeOptions o = Options(Domain::kSphere, 3, 30000);
  o.kernel_candidates = 20000;
  BakeOptions planned = Options(Domain::kHemisphere, 3, 1);
  planned.lobes = ParseLobeSpec("0,1:0+,2:1-,3:2+", 3);
  planned.lobe_candidates = {50000, 2000, 70000, 9000};
  for (const BakeOptions& options : {o, planned}) {
    const auto whole = SequenceSet::Bake(options);
    const size_t jobs = SequenceSet::BakeJobCandidates(options).size();
    ASSERT_EQ(jobs, whole->lobe_count());
    for (const size_t split : {size_t{1}, size_t{2}, size_t{5}}) {
      std::vector<std::vector<uint8_t>> parts;
      for (size_t p = 0; p < split; ++p) {
        const size_t first = jobs * p / split, end = jobs * (p + 1) / split;
        parts.push_back(SequenceSet::BakePart(options, first, end - first));
      }
      const auto joined = SequenceSet::JoinParts(options, parts);
      EXPECT_TRUE(std::ranges::equal(whole->bytes(), joined->bytes())) << split << " parts";
    }
  }
  std::vector<std::vector<uint8_t>> parts = {SequenceSet::BakePart(o, 0, 4),
                                             SequenceSet::BakePart(o, 4, 12)};
  const auto refused = [&](std::vector<std::vector<uint8_t>> p, const std::string& what) {
    try {
      SequenceSet::JoinParts(o, p);
      ADD_FAILURE() << "joined: " << what;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kCorrupt);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused({parts[1], parts[0]}, "part 0 holds jobs 4 .. 16, not the 32 jobs' next from 0");
  refused({parts[0]}, "the parts hold 4 of the bake's 32 jobs");
  for (const size_t at : {size_t{9}, size_t{20}, parts[1].size() - 1}) {
    auto damaged = parts;
    damaged[1][at] ^= 0x10;
    refused(damaged, "part 1 fails its checksum");
  }
  auto cut = parts;
  cut[1].resize(cut[1].size() / 2);
  refused(cut, "part 1");
  EXPECT_EQ(CodeOf([&] { SequenceSet::BakePart(o, 30, 8); }), ErrorCode::kInvalidArgument);
}

}  // namespace
}  // namespace shs
