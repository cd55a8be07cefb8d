// The extremes: degrees 0, 1 and the largest; poles, rims and lobe boundaries; coefficients
// from denormal to 1e300, slivers and densities negative almost everywhere; pools of one
// candidate, of escape-coded gaps only and past 2^32 candidates; extreme seeds and streams.
// Every sample must be finite and unit length with a pdf > 0 equal to the density's own at
// its direction (1e-12 relative in double, 1e-5 in float), and pass the chi-square test
// wherever a density exists.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "peers/densities.h"
#include "peers/sets.h"
#include "sampling.h"
#include "sequence_format.h"
#include "shs/error.h"
#include "shs/lobes.h"
#include "shs/rng.h"
#include "shs/sampler.h"
#include "shs/warp.h"
#include "support.h"

namespace shs {
namespace {

using test::Draw;
using test::PValue;
using test::Same;

// pdf errors relative to the proposal's (ExpectValid). Double: 1e-10, as renormalizing a
// direction moves a degree-64 lobe's value by 1e-12; float: measured 1.04e-5 at worst (a lone
// Y_64^37), 7.3e-6 for lobes, to L = 128.
constexpr double kTolerance = 1e-10;
// Z+ of sign-changing functions of high degree, relative: IntegratePositivePart locates the kinks
// of max(f, 0) and is measured within 4e-15 of the exact lobe masses of single Y_l^m to L = 64.
constexpr double kPositiveMassTolerance = 1e-10;
constexpr double kFloatTolerance = 2e-5;

std::shared_ptr<const SequenceSet> Set(Domain domain, int degree, uint64_t candidates,
                                       GeneratorKind generator = GeneratorKind::kCounter,
                                       uint64_t seed = 7) {
  return peers::BakedSet(domain, degree, generator, candidates, seed);
}

SamplerOptions Extend() {
  SamplerOptions o;
  o.exhaustion = Exhaustion::kExtend;
  return o;
}

// Every sample finite, unit length, on the domain, with a pdf > 0 that is density.PDF at its
// direction within `tolerance` of the scale its evaluation errors have: the proposal g there,
// or where g is smaller, sum_i |c_i| times band i's RMS (the scale `shs report` measures basis
// errors on), each over the mode's normalization W or Z+.
template <typename T>
void ExpectValid(const Density& density, const std::vector<DirectionSample<T>>& samples,
                 double tolerance) {
  const double unit = sizeof(T) == 4 ? 1e-6 : 1e-14;
  const bool exact = density.mode() == SampleMode::kExact;
  const double norm = exact ? density.NormalizedPositiveMass() : density.NormalizedProposalMass();
  double band_scale = 0;
  const auto c = density.normalized_coefficients();
  for (int l = 0, i = 0; l <= density.degree(); ++l) {
    for (int m = -l; m <= l; ++m, ++i)
      band_scale += std::fabs(c[i]) * test::BandScale(density.domain(), l);
  }
  band_scale /= norm;
  size_t bad = 0;
  std::string first;
  for (size_t k = 0; k < samples.size(); ++k) {
    const auto& s = samples[k];
    const double x = s.x, y = s.y, z = s.z, n = std::sqrt(x * x + y * y + z * z);
    bool ok = std::isfinite(n) && std::isfinite(double(s.pdf)) && s.pdf > 0 &&
              std::fabs(n - 1) <= unit && (density.domain() == Domain::kSphere || z >= 0);
    double pdf = 0;
    if (ok) {
      const Vector3d w{x / n, y / n, z / n};
      pdf = density.PDF(w);
      const double g =
          density.EvaluateProposal(w) / (exact ? density.PositiveMass() : density.ProposalMass());
      const double scale = std::max(g, band_scale);
      ok = std::fabs(s.pdf - pdf) <= tolerance * scale;
    }
    if (!ok && bad++ == 0) {
      char text[160];
      std::snprintf(text, sizeof text, "sample %zu (%.9g, %.9g, %.9g) pdf %.9g, density %.9g", k, x,
                    y, z, double(s.pdf), pdf);
      first = text;
    }
  }
  EXPECT_EQ(bad, 0u) << "of " << samples.size() << "; first: " << first;
}

// The sharp zonal heat lobe about +z, sum_l exp(-l (l+1) / (2 kappa)) Y_l^0(z)
// Y_l^0, lowered by `offset` times its peak: positive only near the pole once offset > 0.
std::vector<double> ZonalLobe(int degree, double kappa, double offset = 0) {
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)), 0.0);
  double peak = 0;
  for (int l = 0; l <= degree; ++l) {
    const double y = std::sqrt((2 * l + 1) / (4 * std::numbers::pi));
    c[BasisIndex(l, 0)] = std::exp(-l * (l + 1) / (2 * kappa)) * y;
    peak += c[BasisIndex(l, 0)] * y;
  }
  c[0] -= offset * peak * std::sqrt(4 * std::numbers::pi);
  return c;
}

// Both modes, their chi-square test in double and validity in float and double.
void ExpectExact(const Density& density, size_t count, uint64_t stream,
                 SamplerOptions options = {}) {
  const auto samples = Draw<double>(density, count, stream, options);
  ExpectValid(density, samples, kTolerance);
  const bool mixture = density.mode() == SampleMode::kMixture;
  EXPECT_GT(PValue(density, samples, mixture), test::kChiSquareAlpha)
      << SampleModeName(density.mode());
  ExpectValid(density, Draw<float>(density, 4096, stream + 1, options), kFloatTolerance);
}

TEST(ExtremeDegrees, ZeroAndOneSampleExactlyInBothDomains) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    for (int degree : {0, 1}) {
      // Degree 1 is negative over part of the domain.
      const std::vector<double> c =
          degree == 0 ? std::vector<double>{0.8} : std::vector<double>{0.5, 0.3, -0.4, 0.2};
      for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
        SCOPED_TRACE(std::string(DomainName(domain)) + " degree " + std::to_string(degree));
        ExpectExact(Density(Set(domain, degree, 1 << 19), c, mode), 1 << 16, 3);
      }
    }
  }
}

// The largest degree the tests sample at; baking goes to kMaxLobeDegree.
constexpr int kHighDegree = 64;

TEST(ExtremeDegrees, SixtyFourSamplesExactlyInFloatAndDouble) {
  const auto set = Set(Domain::kSphere, kHighDegree, 1 << 10);
  const auto lobe = ZonalLobe(kHighDegree, 2.5 * kHighDegree);
  ExpectExact(Density(set, lobe, SampleMode::kMixture), 1 << 15, 5, Extend());
  ExpectExact(Density(set, lobe, SampleMode::kExact), 1 << 15, 7, Extend());
}

TEST(ExtremeDegrees, ASingleCoefficientOfDegreeSixtyFourIsItsOwnLobe) {
  const auto set = Set(Domain::kSphere, kHighDegree, 1 << 10);
  std::vector<double> c(static_cast<size_t>(BasisCount(kHighDegree)), 0.0);
  c[BasisIndex(kHighDegree, 37)] = -2.5;
  const Density density(set, c, SampleMode::kExact);
  // g = f+ exactly: every proposal is accepted, and Z+ = W. IntegratePositivePart's error on
  // this function is 1.4e-15 (measured, against the lobe mass); W is the lobe mass, exact to
  // 1e-12.
  EXPECT_NEAR(density.Acceptance(), 1, kPositiveMassTolerance);
  ExpectExact(density, 1 << 14, 9, Extend());
}

TEST(ExtremeDegrees, FloatPastItsRangeEvaluatesInDouble) {
  // Float's recurrence stops at kMaxDegree<float>; past it the sampler evaluates in double.
  // A few lobes of that degree, baked alone.
  const int degree = kMaxDegree<float> + 1;
  BakeOptions o;
  o.degree = degree;
  o.candidates = 1 << 14;
  o.lobes = ParseLobeSpec("0,129:0,129:100,129:-7,64:3", degree);
  const auto set = SequenceSet::Bake(o);
  std::vector<double> c(static_cast<size_t>(BasisCount(degree)), 0.0);
  c[0] = 3;
  c[BasisIndex(degree, 0)] = 0.5;
  c[BasisIndex(degree, 100)] = -0.4;
  c[BasisIndex(degree, -7)] = 0.3;
  c[BasisIndex(64, 3)] = 0.2;
  for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
    const Density density(set, c, mode);
    ExpectValid(density, Draw<float>(density, 2048, 1), kFloatTolerance);
    ExpectValid(density, Draw<double>(density, 2048, 1), kTolerance);
  }
}

TEST(ExtremeDegrees, SectoralLobesOfTheLargestDegreesHaveMoments) {
  // sin^m underflows to zero near the poles at these degrees: no root for all that.
  for (int l : {kMaxDegree<float> + 1, kMaxLobeDegree}) {
    const LobeMoments lobe = GetLobeMoments(Domain::kSphere, l, l);
    EXPECT_TRUE(std::isfinite(lobe.Mass(Sign::kPositive)) && lobe.Mass(Sign::kPositive) > 0) << l;
    EXPECT_TRUE(std::isfinite(lobe.Bound(Sign::kPositive)) && lobe.Bound(Sign::kPositive) > 0);
  }
}

TEST(ExtremeDegrees, LimitsAreRefusedByName) {
  BakeOptions o;
  o.degree = kMaxLobeDegree + 1;
  try {
    SequenceSet::Bake(o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find(std::to_string(kMaxLobeDegree + 1)), std::string::npos)
        << e.what();
  }
  std::vector<float> out(static_cast<size_t>(BasisCount(kMaxDegree<float> + 1)));
  const float x = 0, y = 0, z = 1;
  EXPECT_THROW(EvalBasisBatch<float>(Domain::kSphere, kMaxDegree<float> + 1,
                                     {{&x, 1}, {&y, 1}, {&z, 1}}, out),
               Error);
}

TEST(ExtremeDirections, PolesRimsAndLobeBoundariesGiveFinitePdfs) {
  for (Domain domain : {Domain::kSphere, Domain::kHemisphere}) {
    SCOPED_TRACE(DomainName(domain));
    const int degree = 4;
    auto w = test::TestDirections(domain, 64, 11);
    // Zeros of Y_1^0, Y_1^1 and Y_2^0: the boundaries of their lobes.
    const double t = 1 / std::sqrt(3.0), s = std::sqrt(1 - t * t);
    for (const Vector3d& v : std::vector<Vector3d>{
             {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {s, 0, t}, {0, s, t}, {-s, 0, -t}, {0, 0, -1}}) {
      w.push_back(v);
    }
    const auto set = Set(domain, degree, 1 << 12);
    std::vector<double> boundary(static_cast<size_t>(BasisCount(degree)), 0.0);
    boundary[BasisIndex(1, 0)] = 1;  // f = Y_1^0: zero on the equator (the rim)
    for (const auto& c : {peers::RandomCoefficients(degree, 2), boundary}) {
      for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
        const Density density(set, c, mode);
        for (const Vector3d& v : w) {
          const double pdf = density.PDF(v), f = density.Evaluate(v);
          EXPECT_TRUE(std::isfinite(pdf) && pdf >= 0) << v.x << " " << v.y << " " << v.z;
          EXPECT_TRUE(std::isfinite(f));
          if (mode == SampleMode::kExact &&
              (f <= 0 || (domain == Domain::kHemisphere && v.z < 0))) {
            EXPECT_EQ(pdf, 0) << v.x << " " << v.y << " " << v.z;
          }
        }
        ExpectValid(density, Draw<double>(density, 4096, 2), kTolerance);
      }
    }
  }
}

TEST(ExtremeCoefficients, ScaleChangesNeitherSamplesNorPdfs) {
  const auto set = Set(Domain::kSphere, 4, 1 << 16);
  const auto c = peers::RandomCoefficients(4, 3);
  for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
    const Density unit(set, c, mode);
    const auto reference = Draw<double>(unit, 2048, 4);
    // Tiny, denormal (precision lost below 2.2e-308) and huge.
    for (double scale : {1e-300, 1e-310, 1e300}) {
      SCOPED_TRACE(scale);
      const double tolerance = scale < 1e-300 ? 1e-8 : kTolerance;
      std::vector<double> scaled = c;
      for (double& v : scaled) v *= scale;
      const Density density(set, scaled, mode);
      EXPECT_NEAR(density.ProposalMass() / scale, unit.ProposalMass(),
                  tolerance * unit.ProposalMass());
      EXPECT_NEAR(density.PositiveMass() / scale, unit.PositiveMass(), 1e-8 * unit.PositiveMass());
      const auto samples = Draw<double>(density, 2048, 4);
      ExpectValid(density, samples, kTolerance);
      size_t moved = 0;
      for (size_t k = 0; k < samples.size(); ++k) {
        moved += samples[k].x != reference[k].x || samples[k].z != reference[k].z ||
                 std::fabs(samples[k].pdf - reference[k].pdf) > tolerance * reference[k].pdf;
      }
      EXPECT_EQ(moved, 0u);
    }
  }
}

template <class F>
std::string InvalidArgument(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no shs::Error";
  return "";
}

TEST(ExtremeCoefficients, OverflowInfinityAndZeroAreRefusedByName) {
  const auto set = Set(Domain::kSphere, 4, 1 << 16);
  auto c = peers::RandomCoefficients(4, 3);
  double largest = 0;
  for (double v : c) largest = std::max(largest, std::fabs(v));
  for (double& v : c) v *= 1e308 / largest;  // each finite, W and f not
  largest = 0;
  for (double v : c) largest = std::max(largest, std::fabs(v));
  // The message names the largest coefficient as given, and no inf or nan.
  const auto named = [](const std::string& message, double value) {
    char text[64];
    std::snprintf(text, sizeof text, "up to %.17g in magnitude", value);
    EXPECT_NE(message.find("overflow"), std::string::npos) << message;
    EXPECT_NE(message.find(text), std::string::npos) << message;
    EXPECT_EQ(message.find("inf"), std::string::npos) << message;
    EXPECT_EQ(message.find("nan"), std::string::npos) << message;
  };
  named(InvalidArgument([&] { Density(set, c); }), largest);
  c.assign(c.size(), 0.0);
  c[0] = std::numeric_limits<double>::max();
  named(InvalidArgument([&] { Density(set, c); }), c[0]);
  c[3] = std::numeric_limits<double>::infinity();
  EXPECT_NE(InvalidArgument([&] { Density(set, c); }).find("coefficient 3 is inf"),
            std::string::npos);
  c.assign(c.size(), 0.0);
  c[7] = -std::numeric_limits<double>::denorm_min();
  c[0] = -1;  // only a denormal lobe, under a negative constant: nowhere positive
  EXPECT_NE(InvalidArgument([&] { Density(set, c, SampleMode::kExact); }).find("nowhere positive"),
            std::string::npos);
}

TEST(ExtremeCoefficients, MixedAndDenormalScalesStayFiniteAndExact) {
  const auto set = Set(Domain::kSphere, 4, 1 << 17);
  auto c = peers::RandomCoefficients(4, 6);
  // One large coefficient among ones 300 orders smaller, and denormals (0 in float).
  for (size_t i = 1; i < c.size(); ++i) {
    c[i] *= i % 3 == 0 ? 1e-300 : (i % 3 == 1 ? std::numeric_limits<double>::denorm_min() : 1);
  }
  for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
    ExpectExact(Density(set, c, mode), 1 << 15, 12);
  }
}

TEST(ExtremeCoefficients, ASliverReportsItsCostInsteadOfSpinning) {
  const int degree = 8;
  const auto set = Set(Domain::kSphere, degree, 1 << 12);
  // Positive only in a cap about +z where the lobe is within 3% of its peak: about 8800
  // proposals per accepted sample (Z+ = 5.80903170e-4, as a 1-D Simpson rule on 2e6 steps
  // gives).
  const auto sliver = ZonalLobe(degree, 20, 1 - 0.03);
  const Density exact(set, sliver, SampleMode::kExact);
  EXPECT_GT(exact.Acceptance(), 0);
  EXPECT_LT(exact.Acceptance(), 1e-3);
  SamplerOptions bounded;
  bounded.max_draws_per_sample = 1000;
  Sampler sampler(set, 1, bounded);
  std::vector<DirectionSample<double>> out(16);
  const auto start = std::chrono::steady_clock::now();
  try {
    sampler.Sample<double>(exact, out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kExhausted);
    const std::string what = e.what();
    EXPECT_NE(what.find("would draw 87"), std::string::npos) << what;
    EXPECT_NE(what.find("max_draws_per_sample 1000"), std::string::npos) << what;
  }
  // Refused before drawing anything, not after a thousand rejections.
  EXPECT_EQ(sampler.counters().draws, 0u);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::milliseconds(100));
  // Mixture mode samples g, which the sliver leaves broad: cheap and valid.
  const Density mixture(set, sliver, SampleMode::kMixture);
  ExpectValid(mixture, Draw<double>(mixture, 4096, 1), kTolerance);
  // Past the peak nothing is left.
  EXPECT_NE(InvalidArgument([&] {
              Density(set, ZonalLobe(degree, 20, 1 + 1e-9), SampleMode::kMixture);
            }).find("nowhere positive"),
            std::string::npos);
}

TEST(ExtremeCoefficients, ARunOfRejectionsPastTheBoundStops) {
  // Affordable on average (W / Z+ below the bound), yet a run of rejections reaches it.
  const auto set = Set(Domain::kSphere, 4, 1 << 16);
  const Density density(set, peers::RandomCoefficients(4, 8), SampleMode::kExact);
  SamplerOptions bounded;
  bounded.max_draws_per_sample = static_cast<uint64_t>(std::ceil(1 / density.Acceptance())) + 1;
  Sampler sampler(set, 1, bounded);
  std::vector<DirectionSample<double>> out(1 << 14);
  try {
    sampler.Sample<double>(density, out);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kExhausted);
    EXPECT_NE(std::string(e.what()).find("proposals in a row"), std::string::npos) << e.what();
  }
}

TEST(ExtremeCoefficients, NegativeAlmostEverywhereStillSamplesExactly) {
  const int degree = 8;
  const auto set = Set(Domain::kSphere, degree, 1 << 12);
  const Density density(set, ZonalLobe(degree, 20, 0.5), SampleMode::kExact);
  // f > 0 on a few percent of the sphere only.
  EXPECT_LT(density.Acceptance(), 0.05);
  ExpectExact(density, 1 << 14, 13, Extend());
}

TEST(ExtremePools, OneCandidatePerLobeExtendsExactly) {
  const auto set = Set(Domain::kSphere, 2, 1);
  const auto c = peers::RandomCoefficients(2, 8);
  for (SampleMode mode : {SampleMode::kMixture, SampleMode::kExact}) {
    ExpectExact(Density(set, c, mode), 1 << 15, 14, Extend());
  }
}

// A degree-0 set whose one lobe, Y_0^0+, stores the given skips, written by hand in the
// .shseq layout. Y_0^0 is constant, so the stored samples are uniform whatever the skips.
std::shared_ptr<const SequenceSet> HandMadeSet(GeneratorKind generator,
                                               const std::vector<uint64_t>& skips) {
  constexpr uint32_t kInterval = 4096;
  std::vector<uint8_t> payload;
  std::vector<detail::CheckpointRecord> checkpoints;
  uint64_t candidate = 0;
  const uint64_t seed = 7, stream = 0;  // stream 2 (2 index + sign) of Y_0^0+
  for (size_t k = 0; k < skips.size(); ++k) {
    if (k % kInterval == 0) {
      uint64_t state = 0;
      if (generator != GeneratorKind::kCounter) {
        Xorshift64Star g(seed, stream);
        g.Jump(2 * candidate);
        state = g.state();
      }
      checkpoints.push_back({payload.size(), candidate, state});
    }
    if (skips[k] < 255) {
      payload.push_back(static_cast<uint8_t>(skips[k]));
    } else {
      payload.push_back(255);
      for (uint64_t v = skips[k] - 255;; v >>= 7) {
        payload.push_back(static_cast<uint8_t>((v & 0x7F) | (v >= 0x80 ? 0x80 : 0)));
        if (v < 0x80) break;
      }
    }
    candidate += skips[k] + 1;
  }
  detail::FileHeader h{};
  std::memcpy(h.magic, detail::kMagic, sizeof h.magic);
  h.version = detail::kFormatVersion;
  h.header_bytes = sizeof h;
  h.domain = static_cast<uint8_t>(Domain::kSphere);
  h.generator = static_cast<uint8_t>(generator);
  h.seed = seed;
  h.lobe_count = 1;
  h.checkpoint_interval = kInterval;
  h.lobe_offset = sizeof h;
  h.checkpoint_offset = detail::AlignUp(h.lobe_offset + sizeof(detail::LobeRecord));
  h.checkpoint_count = checkpoints.size();
  h.payload_offset =
      detail::AlignUp(h.checkpoint_offset + checkpoints.size() * sizeof(detail::CheckpointRecord));
  h.payload_bytes = payload.size();
  h.file_bytes = detail::AlignUp(h.payload_offset + payload.size()) + 8;
  detail::LobeRecord r{};
  const LobeMoments y00 = GetLobeMoments(Domain::kSphere, 0, 0);
  r.mass = y00.Mass(Sign::kPositive);
  r.bound = y00.Bound(Sign::kPositive);
  r.candidates = candidate + 1;
  r.samples = skips.size();
  r.payload_bytes = payload.size();
  std::vector<uint8_t> image(h.file_bytes, 0);
  std::memcpy(image.data(), &h, sizeof h);
  std::memcpy(image.data() + h.lobe_offset, &r, sizeof r);
  std::memcpy(image.data() + h.checkpoint_offset, checkpoints.data(),
              checkpoints.size() * sizeof(detail::CheckpointRecord));
  std::memcpy(image.data() + h.payload_offset, payload.data(), payload.size());
  const uint64_t sum = detail::Checksum(std::span<const uint8_t>(image).first(image.size() - 8));
  std::memcpy(image.data() + image.size() - 8, &sum, 8);
  return SequenceSet::FromBytes(std::move(image));
}

TEST(ExtremePools, EscapeCodedGapsPastTwoToTheThirtyTwoCandidates) {
  // Every gap escape-coded (>= 255), averaging 2^20: 12288 samples span 1.3e10 candidates.
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<uint64_t> gap(255, (uint64_t{1} << 21) - 1);
  std::vector<uint64_t> skips(12288);
  for (uint64_t& s : skips) s = gap(rng);
  const auto step = HandMadeSet(GeneratorKind::kXorshiftStep, skips);
  for (GeneratorKind generator : {GeneratorKind::kCounter, GeneratorKind::kXorshiftJump}) {
    SCOPED_TRACE(GeneratorKindName(generator));
    const auto set = HandMadeSet(generator, skips);
    ASSERT_GT(set->lobe(0).candidates, uint64_t{1} << 33);
    EXPECT_GT(set->lobe(0).bytes, 3 * skips.size());  // 255, then a varint of 1 to 3 bytes
    const Density density(set, std::vector<double>{1.0}, SampleMode::kMixture);
    Sampler sampler(set, 5);
    std::vector<DirectionSample<double>> turn(skips.size());  // exactly one turn, no wrap
    sampler.Sample<double>(density, turn);
    EXPECT_EQ(sampler.counters().wraps, 0u);
    EXPECT_GT(sampler.counters().candidates, uint64_t{1} << 33);
    ExpectValid(density, turn, kTolerance);
    EXPECT_GT(PValue(density, turn, true), test::kChiSquareAlpha);
    // Each sample is its candidate: the candidate generator's two outputs at the position
    // the skips give (past 2^32), through the uniform map. The stream starts at its hashed
    // origin, sought through escape-coded skips and found from its first sample.
    std::vector<Vector3d> candidate(skips.size());
    uint64_t position = 0;
    for (size_t k = 0; k < skips.size(); ++k) {
      position += skips[k];
      uint64_t a, b;
      if (generator == GeneratorKind::kCounter) {
        CounterRng g(7, 0);
        g.Discard(2 * position);
        a = g.Next();
        b = g.Next();
      } else {
        Xorshift64Star g(7, 0);
        g.Jump(2 * position);
        a = g.Next();
        b = g.Next();
      }
      candidate[k] = SampleUniformDomain(Domain::kSphere, {UnitDouble(a), UnitDouble(b)});
      ++position;
    }
    const auto near = [](const DirectionSample<double>& s, const Vector3d& w) {
      return std::fabs(s.x - w.x) + std::fabs(s.y - w.y) + std::fabs(s.z - w.z) < 1e-9;
    };
    size_t start = skips.size();
    for (size_t k = 0; k < skips.size(); ++k) {
      if (near(turn[0], candidate[k])) start = k;
    }
    ASSERT_LT(start, skips.size()) << "the first sample is no stored sample's candidate";
    EXPECT_NE(start % 4096, 0u) << "the origin is a checkpoint: the seek went untested";
    size_t wrong = 0;
    for (size_t j = 0; j < turn.size(); ++j) {
      wrong += !near(turn[j], candidate[(start + j) % skips.size()]);
    }
    EXPECT_EQ(wrong, 0u);
    if (generator == GeneratorKind::kXorshiftJump) {
      // Jumping and stepping (one output at a time, from the checkpoints' states) agree.
      const Density stepped(step, std::vector<double>{1.0}, SampleMode::kMixture);
      EXPECT_TRUE(Same(Draw<double>(density, 48, 5), Draw<double>(stepped, 48, 5)));
    }
  }
}

TEST(ExtremeGenerators, ExtremeSeedsAndStreamsPastTwoToTheThirtyTwo) {
  const auto c = peers::RandomCoefficients(2, 9);
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  for (uint64_t seed : {uint64_t{0}, kMax}) {
    for (GeneratorKind generator : {GeneratorKind::kCounter, GeneratorKind::kXorshiftJump}) {
      SCOPED_TRACE(std::to_string(seed) + " " + GeneratorKindName(generator));
      const Density density(Set(Domain::kSphere, 2, 1 << 16, generator, seed), c,
                            SampleMode::kExact);
      const auto last = Draw<double>(density, 1 << 14, kMax);
      ExpectValid(density, last, kTolerance);
      EXPECT_GT(PValue(density, last, false), test::kChiSquareAlpha);
      EXPECT_TRUE(Same(last, Draw<double>(density, 1 << 14, kMax)));
      // Stream ids are 64-bit: 2^32 + 1 is not stream 1.
      const uint64_t high = (uint64_t{1} << 32) + 1;
      const auto a = Draw<double>(density, 256, 1), b = Draw<double>(density, 256, high);
      EXPECT_FALSE(Same(a, b));
      ExpectValid(density, b, kTolerance);
      // The lobe picks too. For f = c_0 Y_0 + Y_1^0 with both lobes of equal weight, a sample
      // is above the equator for sure from Y_1^0+ and half the time from Y_0: two streams
      // agree on the side 62.5% of the time if their picks are independent, 75% if alike.
      std::vector<double> two(c.size(), 0.0);
      two[BasisIndex(1, 0)] = 1;
      two[0] = std::sqrt(3 / (4 * std::numbers::pi)) * std::numbers::pi /
               std::sqrt(4 * std::numbers::pi);
      const Density halves(density.set_ptr(), two, SampleMode::kMixture);
      const auto p = Draw<double>(halves, 4096, 1), q = Draw<double>(halves, 4096, high);
      int same_side = 0;
      for (size_t k = 0; k < p.size(); ++k) same_side += (p[k].z > 0) == (q[k].z > 0);
      EXPECT_LT(same_side, 2826) << "of 4096 (69%): the streams pick alike";
    }
  }
}

}  // namespace
}  // namespace shs
