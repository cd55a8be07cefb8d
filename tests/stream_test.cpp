// Streams (shs/sampler.h): one deterministic sequence however it is computed (one call or many,
// one thread or sixteen, any block size), no stored sample returned twice before a lobe's pool
// (or partition's segment) is used up, disjoint partitions, and exhaustion that is counted.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "peers/sets.h"
#include "sampling.h"
#include "shs/error.h"
#include "shs/image.h"
#include "shs/plan.h"
#include "shs/project.h"
#include "shs/sampler.h"
#include "shs/scene.h"
#include "support.h"

namespace shs {
namespace {

using test::PValue;
using test::Repeats;
using test::Same;

constexpr const char* kMaps = "/usr/share/blender/datafiles/studiolights/world/";

// A real light probe: a map's luminance projected to `degree`.
std::vector<double> Probe(const char* map, Domain domain, int degree) {
  const Image image = LoadImage(std::string(kMaps) + map);
  return ProjectEquirect(domain, degree, image.width, image.height,
                         ImageChannel(image, Channel::kLuminance));
}

// A set planned by shs plan's rule for `samples` samples of `c` in `mode`, its pools holding
// `factor` times the draws each lobe expects.
std::shared_ptr<const SequenceSet> PlannedSet(Domain domain, int degree,
                                              const std::vector<double>& c, SampleMode mode,
                                              double samples, double factor,
                                              uint64_t min_samples = 64) {
  const std::string scene = test::TempPath("scene.shscene");
  {
    SceneWriter writer(scene, domain, degree);
    writer.Add(c);
    writer.Commit();
  }
  PlanOptions o;
  o.samples_per_vector = samples;
  o.mode = mode;
  o.min_samples = min_samples;
  o.budget_bytes = uint64_t{1} << 20;
  const double draws = MakePlan(scene, o).total_draws();
  o.budget_bytes = static_cast<uint64_t>(factor * draws * 1.01);
  const Plan plan = MakePlan(scene, o);
  std::filesystem::remove(scene);
  EXPECT_NEAR(plan.turns(), 1 / factor, 0.2 / factor);
  return SequenceSet::Bake(PlanBakeOptions(plan));
}

template <typename T>
std::vector<DirectionSample<T>> Serial(const Density& density, size_t n, uint64_t stream,
                                       SamplerOptions options = {}) {
  return test::Draw<T>(density, n, stream, options);
}

template <typename T>
std::vector<DirectionSample<T>> Parallel(const Density& density, size_t n, uint64_t stream,
                                         int threads, size_t block = 0, SamplerOptions options = {},
                                         SamplerCounters* counters = nullptr) {
  SampleParallelOptions o;
  o.stream = stream;
  o.threads = threads;
  o.block = block;
  o.sampler = options;
  std::vector<DirectionSample<T>> out(n);
  const SamplerCounters c = SampleParallel<T>(density, out, o);
  if (counters) *counters = c;
  return out;
}

// Every counter but `discarded`, which depends on how the stream was cut.
void ExpectSameCounters(const SamplerCounters& a, const SamplerCounters& b) {
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.draws, b.draws);
  EXPECT_EQ(a.rejections, b.rejections);
  EXPECT_EQ(a.candidates, b.candidates);
  EXPECT_EQ(a.wraps, b.wraps);
  EXPECT_EQ(a.reused, b.reused);
  EXPECT_EQ(a.extended, b.extended);
}

struct Case {
  Domain domain;
  int degree;
  SampleMode mode;
  GeneratorKind generator;
};

std::string Name(const Case& c) {
  return std::string(DomainName(c.domain)) + " L" + std::to_string(c.degree) + " " +
         SampleModeName(c.mode) + " " + GeneratorKindName(c.generator);
}

// Sample in one call, Sample in uneven pieces, SampleParallel on 1, 2 and 16 threads and with
// blocks of any size: the same bytes, and the same counters.
template <typename T>
void CheckOneSequence(const Case& c, uint64_t candidates, SamplerOptions options = {}) {
  SCOPED_TRACE(Name(c));
  const auto set = peers::BakedSet(c.domain, c.degree, c.generator, candidates, 3);
  const Density density(set, peers::RandomCoefficients(c.degree, 31), c.mode);
  const size_t n = 20011;
  Sampler one(set, 7, options);
  std::vector<DirectionSample<T>> whole(n);
  one.Sample<T>(density, whole);

  Sampler pieces(set, 7, options);
  std::vector<DirectionSample<T>> cut(n);
  for (size_t begin = 0, size = 1; begin < n; begin += size, size = size * 3 + 1) {
    pieces.Sample<T>(density, std::span(cut).subspan(begin, std::min(size, n - begin)));
  }
  EXPECT_TRUE(Same(whole, cut));
  ExpectSameCounters(one.counters(), pieces.counters());

  for (const int threads : {1, 2, 16}) {
    for (const size_t block : {size_t{0}, size_t{777}, size_t{4096}}) {
      SamplerCounters counters;
      EXPECT_TRUE(Same(whole, Parallel<T>(density, n, 7, threads, block, options, &counters)))
          << threads << " threads, block " << block;
      ExpectSameCounters(one.counters(), counters);
    }
  }
  // Serial and parallel calls on one sampler continue one stream.
  Sampler mixed(set, 7, options);
  std::vector<DirectionSample<T>> joined(n);
  mixed.Sample<T>(density, std::span(joined).first(1000));
  mixed.SampleParallel<T>(density, std::span(joined).subspan(1000, 12000), 2);
  mixed.Sample<T>(density, std::span(joined).subspan(13000));
  EXPECT_TRUE(Same(whole, joined));
  ExpectSameCounters(one.counters(), mixed.counters());
}

TEST(Streams, AreOneSequenceHoweverComputed) {
  for (const SampleMode mode : {SampleMode::kMixture, SampleMode::kExact, SampleMode::kPaper}) {
    CheckOneSequence<float>({Domain::kSphere, 4, mode, GeneratorKind::kCounter}, 1 << 14);
    CheckOneSequence<double>({Domain::kHemisphere, 3, mode, GeneratorKind::kXorshiftJump}, 1 << 14);
  }
  CheckOneSequence<double>({Domain::kSphere, 2, SampleMode::kExact, GeneratorKind::kXorshiftStep},
                           1 << 14);
}

// Pools so small that every lobe wraps many times, or extends: still one sequence.
TEST(Streams, AreOneSequenceThroughExhaustion) {
  SamplerOptions options;
  CheckOneSequence<double>({Domain::kSphere, 2, SampleMode::kExact, GeneratorKind::kCounter}, 512,
                           options);
  options.exhaustion = Exhaustion::kExtend;
  CheckOneSequence<double>({Domain::kSphere, 2, SampleMode::kExact, GeneratorKind::kCounter}, 512,
                           options);
  options.exhaustion = Exhaustion::kWrap;
  options.partition = {3, 5};
  CheckOneSequence<float>({Domain::kHemisphere, 2, SampleMode::kMixture, GeneratorKind::kCounter},
                          2048, options);
}

// 2^20 samples of real probes through SampleParallel's blocks, pools holding 20 times the
// draws: not one direction twice, and a fit to the density the samples claim.
TEST(Streams, ParallelSamplesNeverRepeatAndFit) {
  struct Map {
    Domain domain;
    int degree;
    const char* map;
  };
  for (const Map p :
       {Map{Domain::kSphere, 2, "forest.exr"}, Map{Domain::kHemisphere, 6, "courtyard.exr"}}) {
    const std::vector<double> c = Probe(p.map, p.domain, p.degree);
    for (const SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
      SCOPED_TRACE(std::string(p.map) + " " + SampleModeName(mode));
      const size_t n = size_t{1} << 20;
      const auto set = PlannedSet(p.domain, p.degree, c, mode, n, 20);
      const Density density(set, c, mode);
      SamplerCounters counters;
      const auto samples = Parallel<double>(density, n, 5, 0, 0, {}, &counters);
      EXPECT_EQ(counters.wraps, 0u);
      EXPECT_EQ(Repeats(samples), 0u);
      EXPECT_GT(PValue(density, samples, mode == SampleMode::kMixture), test::kChiSquareAlpha);
    }
  }
}

// 64 partitions of one stream, 2^14 samples each: no direction twice in the union, which fits.
TEST(Streams, PartitionsNeverShareASample) {
  const Domain domain = Domain::kHemisphere;
  const std::vector<double> c = Probe("courtyard.exr", domain, 6);
  constexpr uint32_t kParts = 64;
  const size_t each = size_t{1} << 14;
  for (const SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
    SCOPED_TRACE(SampleModeName(mode));
    // Every lobe's segment holds about 4 times a partition's draws, and at least 16 samples.
    const auto set = PlannedSet(domain, 6, c, mode, double(kParts) * each, 4, 16 * kParts);
    const Density density(set, c, mode);
    std::vector<DirectionSample<double>> all;
    uint64_t wraps = 0;
    for (uint32_t i = 0; i < kParts; ++i) {
      SamplerOptions o;
      o.partition = {i, kParts};
      Sampler sampler(set, 9, o);
      std::vector<DirectionSample<double>> part(each);
      sampler.SampleParallel<double>(density, part);
      wraps += sampler.counters().wraps;
      EXPECT_EQ(sampler.partition().index, i);
      all.insert(all.end(), part.begin(), part.end());
    }
    EXPECT_EQ(wraps, 0u);
    EXPECT_EQ(Repeats(all), 0u);
    EXPECT_GT(PValue(density, all, mode == SampleMode::kMixture), test::kChiSquareAlpha);
  }
}

// One lobe (a constant density): a stream returns its S stored samples, each once, then the
// same S again in the same order; a partition of n does so with its S / n. Through
// SampleParallel's blocks.
TEST(Streams, RepeatOnlyAfterAFullTurn) {
  const auto set = peers::BakedSet(Domain::kSphere, 1, GeneratorKind::kCounter, 20000, 3);
  const Density density(set, std::vector<double>{1, 0, 0, 0}, SampleMode::kMixture);
  const uint64_t pool = set->lobe(static_cast<size_t>(set->Find({0, Sign::kPositive}))).samples;
  ASSERT_EQ(pool, 20000u);
  for (const uint32_t parts : {1u, 3u, 7u}) {
    SCOPED_TRACE(parts);
    SamplerOptions o;
    o.partition = {parts - 1, parts};
    const uint64_t segment = pool / parts;
    Sampler sampler(set, 2, o);
    std::vector<DirectionSample<double>> s(2 * segment + 5);
    sampler.SampleParallel<double>(density, s, 2);  // blocks of at least 4096 draws
    EXPECT_EQ(Repeats(std::vector(s.begin(), s.begin() + static_cast<long>(segment))), 0u);
    for (size_t k = segment; k < s.size(); ++k) {
      ASSERT_EQ(s[k].x, s[k - segment].x) << k;
      ASSERT_EQ(s[k].z, s[k - segment].z) << k;
    }
    const SamplerCounters c = sampler.counters();
    EXPECT_EQ(c.wraps, 2u);
    EXPECT_EQ(c.reused, segment + 5);
    const PoolUse busiest = sampler.BusiestPool();
    EXPECT_EQ(busiest.segment, segment);
    EXPECT_EQ(busiest.draws, s.size());
    EXPECT_GT(busiest.turns(), 2.0);
  }
}

// With many lobes: no repeat until some lobe's draws pass its pool; `fail` throws right there
// and `extend` never repeats.
TEST(Streams, ExhaustionIsCountedWhereAPoolEnds) {
  const auto set = peers::BakedSet(Domain::kSphere, 2, GeneratorKind::kCounter, 256, 3);
  const Density density(set, peers::RandomCoefficients(2, 8), SampleMode::kMixture);
  Sampler sampler(set, 4);
  std::vector<DirectionSample<double>> s(1);
  std::vector<DirectionSample<double>> seen;
  while (sampler.counters().wraps == 0) {
    sampler.Sample<double>(density, s);
    seen.push_back(s[0]);
  }
  // The last draw began the first reuse: everything before it was distinct.
  EXPECT_EQ(Repeats(std::vector(seen.begin(), seen.end() - 1)), 0u);
  EXPECT_EQ(Repeats(seen), 1u);
  const PoolUse busiest = sampler.BusiestPool();
  EXPECT_EQ(busiest.draws, busiest.segment + 1);
  // The same through SampleParallel's blocks, wraps included.
  SamplerCounters counters;
  EXPECT_TRUE(Same(seen, Parallel<double>(density, seen.size(), 4, 2, 1000, {}, &counters)));
  EXPECT_EQ(counters.wraps, 1u);

  SamplerOptions fail;
  fail.exhaustion = Exhaustion::kFail;
  Sampler failing(set, 4, fail);
  std::vector<DirectionSample<double>> until(seen.size() - 1);
  failing.Sample<double>(density, until);  // exactly up to the end of the busiest pool
  try {
    failing.Sample<double>(density, s);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kExhausted);
    EXPECT_NE(std::string(e.what()).find("ran out"), std::string::npos) << e.what();
  }

  SamplerOptions extend;
  extend.exhaustion = Exhaustion::kExtend;
  const auto extended = Parallel<double>(density, 20 * seen.size(), 4, 2, 0, extend);
  EXPECT_EQ(Repeats(extended), 0u);
}

// The stream cut into draw ranges as shs-mpi cuts it across ranks: each range's start found from
// the pick counts of the ranges before it (an exclusive scan), each range sampled by its own
// Sampler after Seek, the ranges' samples concatenated up to n. The same bytes as one Sample.
template <typename T>
std::vector<DirectionSample<T>> AcrossRanks(const Density& density, size_t n, int ranks,
                                            const SamplerOptions& options) {
  const auto& set = density.set_ptr();
  StreamPosition round{0, std::vector<uint64_t>(set->lobe_count(), 0)};
  std::vector<DirectionSample<T>> out;
  for (uint64_t draws = 997; out.size() < n; draws = draws * 2 + 13) {
    // Uneven ranges: rank r takes a share growing with r, rank 0 possibly none.
    std::vector<uint64_t> begin(ranks + 1, round.draw);
    for (int r = 1; r <= ranks; ++r) {
      begin[r] = round.draw + draws * static_cast<uint64_t>(r * r) / (ranks * ranks);
    }
    StreamPosition at = round;
    for (int r = 0; r < ranks; ++r) {
      Sampler sampler(set, 7, options);
      const auto counts = sampler.CountPicks(density, begin[r], begin[r + 1] - begin[r], 2);
      sampler.Seek(at);
      EXPECT_EQ(sampler.position().taken, at.taken);
      const size_t before = out.size();
      out.resize(before + begin[r + 1] - begin[r]);
      out.resize(before + sampler.SampleDraws<T>(density, begin[r + 1] - begin[r],
                                                 std::span(out).subspan(before), r % 2 + 1));
      for (size_t k = 0; k < counts.size(); ++k) at.taken[k] += counts[k];
      at.draw = begin[r + 1];
      EXPECT_EQ(sampler.position().draw, at.draw);
      EXPECT_EQ(sampler.position().taken, at.taken);
    }
    round = at;
  }
  out.resize(n);
  return out;
}

TEST(Streams, AreOneSequenceCutAcrossRanks) {
  struct Cut {
    Case c;
    uint64_t candidates;
    SamplerOptions options;
  };
  SamplerOptions partition;
  partition.partition = {2, 3};
  SamplerOptions extend;
  extend.exhaustion = Exhaustion::kExtend;
  const std::vector<Cut> cuts = {
      {{Domain::kSphere, 4, SampleMode::kExact, GeneratorKind::kCounter}, 1 << 14, {}},
      {{Domain::kHemisphere, 3, SampleMode::kMixture, GeneratorKind::kXorshiftJump}, 1 << 14, {}},
      {{Domain::kSphere, 2, SampleMode::kExact, GeneratorKind::kCounter}, 512, extend},
      {{Domain::kHemisphere, 2, SampleMode::kExact, GeneratorKind::kCounter}, 2048, partition},
      {{Domain::kSphere, 3, SampleMode::kPaper, GeneratorKind::kCounter}, 4096, {}},
  };
  for (const Cut& cut : cuts) {
    SCOPED_TRACE(Name(cut.c));
    const auto set =
        peers::BakedSet(cut.c.domain, cut.c.degree, cut.c.generator, cut.candidates, 3);
    const Density density(set, peers::RandomCoefficients(cut.c.degree, 31), cut.c.mode);
    const size_t n = 30011;
    const auto whole = Serial<double>(density, n, 7, cut.options);
    for (const int ranks : {1, 2, 3, 4}) {
      EXPECT_TRUE(Same(whole, AcrossRanks<double>(density, n, ranks, cut.options))) << ranks;
    }
    EXPECT_TRUE(Same(Serial<float>(density, n, 7, cut.options),
                     AcrossRanks<float>(density, n, 3, cut.options)));
  }
}

// A run of rejections that reaches max_draws_per_sample stops SampleParallel (blocks of 777
// draws, so that runs cross blocks) and SampleDraws (shs-mpi's path) as it stops Sample. The
// length reported is the run as far as each path had evaluated it (Sample: 11 here; the
// blocks: 12 or 17), at least the limit.
TEST(Streams, ParallelStopsAtARunOfRejectionsAsSampleDoes) {
  const auto set = peers::BakedSet(Domain::kSphere, 4, GeneratorKind::kCounter, 1 << 14, 3);
  const Density density(set, peers::RandomCoefficients(4, 8), SampleMode::kExact);
  SamplerOptions bounded;
  bounded.max_draws_per_sample = static_cast<uint64_t>(std::ceil(1 / density.Acceptance())) + 1;
  const auto expect_stop = [&](const auto& run, const std::string& where) {
    try {
      run();
      ADD_FAILURE() << where << ": no error";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kExhausted) << where;
      uint64_t length = 0;
      EXPECT_EQ(std::sscanf(e.what(), "Sampler: exact mode rejected %" SCNu64 " proposals in a row",
                            &length),
                1)
          << where << ": " << e.what();
      EXPECT_GE(length, bounded.max_draws_per_sample) << where << ": " << e.what();
    }
  };
  std::vector<DirectionSample<double>> out(1 << 14);
  expect_stop([&] { Sampler(set, 1, bounded).Sample<double>(density, out); }, "Sample");
  for (const int threads : {1, 2, 16}) {
    for (const size_t block : {size_t{0}, size_t{777}, size_t{4096}}) {
      SampleParallelOptions o;
      o.stream = 1;
      o.threads = threads;
      o.block = block;
      o.sampler = bounded;
      expect_stop([&] { SampleParallel<double>(density, out, o); },
                  "SampleParallel, " + std::to_string(threads) + " threads, block " +
                      std::to_string(block));
    }
    std::vector<DirectionSample<double>> range(1 << 17);
    expect_stop(
        [&] {
          Sampler(set, 1, bounded).SampleDraws<double>(density, range.size(), range, threads);
        },
        "SampleDraws, " + std::to_string(threads) + " threads");
  }
}

TEST(Streams, SeekRefusesAPositionOfAnotherSet) {
  const auto set = peers::BakedSet(Domain::kSphere, 1, GeneratorKind::kCounter, 1000, 3);
  Sampler sampler(set, 0);
  try {
    sampler.Seek({10, std::vector<uint64_t>(3, 0)});
    ADD_FAILURE() << "accepted 3 counts for " << set->lobe_count() << " lobes";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("3 lobe counts for a set of 7 lobes"), std::string::npos)
        << e.what();
  }
  std::vector<uint64_t> taken(set->lobe_count(), 0);
  taken[2] = 11;
  try {
    sampler.Seek({10, taken});
    ADD_FAILURE() << "accepted 11 picks before draw 10";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("more than draw 10"), std::string::npos) << e.what();
  }
}

TEST(Streams, BadPartitionsAreRefusedByValue) {
  const auto set = peers::BakedSet(Domain::kSphere, 1, GeneratorKind::kCounter, 1000, 3);
  const auto refused = [&](StreamPartition p, const std::string& what) {
    SamplerOptions o;
    o.partition = p;
    try {
      Sampler sampler(set, 0, o);
      ADD_FAILURE() << "accepted " << p.index << "/" << p.count;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refused({0, 0}, "partition count is 0");
  try {
    const Density density(set, std::vector<double>{1, 0, 0, 0});
    std::vector<DirectionSample<float>> out(1);
    SampleParallelOptions o;
    o.block = (size_t{1} << 24) + 1;
    SampleParallel<float>(density, out, o);
    ADD_FAILURE() << "accepted a block of 2^24 + 1";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("block 16777217 exceeds 16777216"), std::string::npos)
        << e.what();
  }
  refused({4, 4}, "partition index 4 is not below the partition count 4");
  // More partitions than a pool's samples: each has a segment of one.
  const Density density(set, std::vector<double>{1, 0, 0, 0}, SampleMode::kMixture);
  SamplerOptions o;
  o.partition = {1500, 2000};
  Sampler sampler(set, 0, o);
  std::vector<DirectionSample<float>> s(2);
  sampler.Sample<float>(density, s);
  EXPECT_EQ(s[0].x, s[1].x);
  EXPECT_EQ(sampler.counters().reused, 1u);
  EXPECT_EQ(sampler.BusiestPool().segment, 1u);
}

}  // namespace
}  // namespace shs
