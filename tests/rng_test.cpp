// Generators: jump-ahead against stepping bit for bit, an independent matrix-power check,
// the full period, stream layout, and chi-square uniformity that rejects broken generators.
#include "shs/rng.h"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <random>
#include <vector>

#include "shs/error.h"
#include "shs/stats.h"
#include "support.h"

namespace shs {
namespace {

TEST(Xorshift, JumpEqualsSteppingBitForBit) {
  std::mt19937_64 pick(1);
  std::vector<uint64_t> lengths = {0,   1,    2,    3,    15,    16,    17,    31,    255,     256,
                                   257, 4095, 4096, 4097, 65535, 65536, 65537, 99991, 1u << 20};
  for (int i = 0; i < 40; ++i) lengths.push_back(pick() % (1u << 18));
  for (uint64_t n : lengths) {
    Xorshift64Star stepped(42, 7), jumped(42, 7), advanced(42, 7);
    stepped.Discard(n);
    jumped.Jump(n);
    advanced.Advance(n);
    ASSERT_EQ(stepped.state(), jumped.state()) << "n = " << n;
    ASSERT_EQ(stepped.state(), advanced.state()) << "n = " << n;
    ASSERT_EQ(stepped.Next(), jumped.Next()) << "n = " << n;
  }
}

// T^n by square-and-multiply on explicit bit matrices: shares no code with the jump tables.
uint64_t JumpByMatrixPower(uint64_t state, uint64_t n) {
  using Matrix = std::array<uint64_t, 64>;  // columns
  const auto apply = [](const Matrix& a, uint64_t v) {
    uint64_t r = 0;
    for (int b = 0; b < 64; ++b) r ^= ((v >> b) & 1) ? a[b] : 0;
    return r;
  };
  Matrix power;
  for (int b = 0; b < 64; ++b) {
    Xorshift64Star g = Xorshift64Star::FromState(uint64_t{1} << b);
    g.Next();
    power[b] = g.state();
  }
  for (; n != 0; n >>= 1) {
    if (n & 1) state = apply(power, state);
    Matrix square;
    for (int b = 0; b < 64; ++b) square[b] = apply(power, power[b]);
    power = square;
  }
  return state;
}

TEST(Xorshift, LargeJumpsMatchMatrixPowers) {
  std::mt19937_64 pick(2);
  for (int i = 0; i < 50; ++i) {
    const uint64_t n = pick();
    Xorshift64Star g(pick(), 0);
    const uint64_t start = g.state();
    g.Jump(n);
    ASSERT_EQ(g.state(), JumpByMatrixPower(start, n)) << "n = " << n;
  }
}

TEST(Xorshift, JumpsCompose) {
  std::mt19937_64 pick(3);
  for (int i = 0; i < 50; ++i) {
    const uint64_t a = pick() >> 1, b = pick() >> 1;  // a + b does not wrap
    Xorshift64Star once(9, 1), twice(9, 1);
    once.Jump(a + b);
    twice.Jump(a);
    twice.Jump(b);
    ASSERT_EQ(once.state(), twice.state());
  }
}

TEST(Xorshift, PeriodIsTwoToTheSixtyFourMinusOne) {
  // A maximal-length xorshift visits every non-zero state once per period.
  Xorshift64Star g(5, 0);
  const uint64_t start = g.state();
  g.Jump(~uint64_t{0});
  EXPECT_EQ(g.state(), start);
  g.Jump((~uint64_t{0}) / 3);  // a proper divisor: not back yet
  EXPECT_NE(g.state(), start);
}

TEST(Xorshift, StreamsAreDisjointBlocksOfOneGroup) {
  const uint64_t seed = 77;
  for (uint64_t stream : {uint64_t{1}, uint64_t{2}, uint64_t{1000}, (uint64_t{1} << 24) - 1}) {
    Xorshift64Star base(seed, 0);
    base.Jump(stream << kStreamBlockBits);
    EXPECT_EQ(Xorshift64Star(seed, stream).state(), base.state()) << "stream " << stream;
  }
  // Another group starts from an unrelated base; streams beyond 2^32 work.
  const uint64_t far = (uint64_t{1} << 33) + 5;
  EXPECT_NE(Xorshift64Star(seed, far).state(), Xorshift64Star(seed, 5).state());
  EXPECT_NE(Xorshift64Star(seed, 0).state(), Xorshift64Star(seed + 1, 0).state());
}

TEST(Xorshift, ZeroStateIsRefused) {
  EXPECT_THROW(Xorshift64Star::FromState(0), Error);
  for (uint64_t seed : {uint64_t{0}, ~uint64_t{0}}) {
    EXPECT_NE(Xorshift64Star(seed, 0).state(), 0u);
    EXPECT_NE(Xorshift64Star(seed, ~uint64_t{0}).state(), 0u);
  }
}

TEST(CounterRng, SkipIsAnAdditionAndStreamsAreBlocks) {
  CounterRng a(3, 5), b(3, 5);
  EXPECT_EQ(a.counter(), uint64_t{5} << kStreamBlockBits);
  for (int i = 0; i < 1000; ++i) a.Next();
  b.Discard(1000);
  EXPECT_EQ(a.Next(), b.Next());
  EXPECT_EQ(CounterRng(3, 5).key(), CounterRng(3, 6).key());  // one group, one key
  EXPECT_NE(CounterRng(3, 5).key(), CounterRng(3, uint64_t{1} << 40).key());
}

TEST(UnitFloats, AreInTheHalfOpenUnitInterval) {
  EXPECT_EQ(UnitFloat(0), 0.0f);
  EXPECT_EQ(UnitDouble(0), 0.0);
  EXPECT_LT(UnitFloat(~uint64_t{0}), 1.0f);
  EXPECT_EQ(UnitFloat(~uint64_t{0}), 1.0f - 0x1p-24f);
  EXPECT_LT(UnitDouble(~uint64_t{0}), 1.0);
  EXPECT_EQ(UnitDouble(~uint64_t{0}), 1.0 - 0x1p-53);
}

// Chi-square tests of a generator's floats: 1-D over 1024 cells and consecutive pairs over
// 32 x 32 cells (the sampler maps pairs to directions), 2^20 draws each.
struct Uniformity {
  double p_1d, p_2d;
};

template <class Next>
Uniformity TestUniformity(Next&& next) {
  constexpr int kDraws = 1 << 20, kCells = 1024, kSide = 32;
  std::vector<double> cells(kCells, 0), pairs(kSide * kSide, 0);
  for (int i = 0; i < kDraws; ++i) cells[static_cast<size_t>(UnitDouble(next()) * kCells)] += 1;
  for (int i = 0; i < kDraws; ++i) {
    const auto a = static_cast<size_t>(UnitDouble(next()) * kSide);
    const auto b = static_cast<size_t>(UnitDouble(next()) * kSide);
    pairs[a * kSide + b] += 1;
  }
  const std::vector<double> e1(kCells, double(kDraws) / kCells);
  const std::vector<double> e2(kSide * kSide, double(kDraws) / (kSide * kSide));
  return {PearsonChiSquare(cells, e1).p_value, PearsonChiSquare(pairs, e2).p_value};
}

TEST(Uniformity, XorshiftPassesForOrdinaryAndExtremeSeeds) {
  for (uint64_t seed : {uint64_t{12345}, ~uint64_t{0}}) {
    Xorshift64Star g(seed, (uint64_t{1} << 33) + 1);
    const Uniformity u = TestUniformity([&] { return g.Next(); });
    EXPECT_GT(u.p_1d, test::kChiSquareAlpha) << "seed " << seed;
    EXPECT_GT(u.p_2d, test::kChiSquareAlpha) << "seed " << seed;
  }
}

TEST(Uniformity, CounterPassesForOrdinaryAndExtremeSeeds) {
  for (uint64_t seed : {uint64_t{0}, uint64_t{999}}) {
    CounterRng g(seed, 3);
    const Uniformity u = TestUniformity([&] { return g.Next(); });
    EXPECT_GT(u.p_1d, test::kChiSquareAlpha) << "seed " << seed;
    EXPECT_GT(u.p_2d, test::kChiSquareAlpha) << "seed " << seed;
  }
}

// The same tests must reject deliberately broken generators, or they prove nothing.
TEST(Uniformity, RejectsBrokenGenerators) {
  // xorshift with a bad shift triple (1, 1, 1) and no output scrambling: consecutive
  // outputs share most of their high bits.
  uint64_t x = 0x9E3779B97F4A7C15ull;
  const Uniformity bad_xorshift = TestUniformity([&] {
    x ^= x >> 1;
    x ^= x << 1;
    x ^= x >> 1;
    return x;
  });
  EXPECT_LT(bad_xorshift.p_2d, test::kChiSquareAlpha);
  // The counter generator with its hash removed: a Weyl sequence, perfectly even in 1-D and
  // on a lattice in 2-D.
  uint64_t counter = 0;
  const Uniformity bad_counter = TestUniformity([&] { return (counter++) * kGoldenGamma; });
  EXPECT_LT(bad_counter.p_2d, test::kChiSquareAlpha);
  // A generator biased towards 0 by 3%.
  std::mt19937_64 mt(1);
  const Uniformity biased = TestUniformity([&] {
    const double u = std::pow(UnitDouble(mt()), 1.03);
    return static_cast<uint64_t>(u * 0x1p64);
  });
  EXPECT_LT(biased.p_1d, test::kChiSquareAlpha);
}

// Two streams drawn side by side: their joint distribution over 32 x 32 cells.
template <class NextA, class NextB>
double JointUniformity(NextA&& a, NextB&& b) {
  constexpr int kDraws = 1 << 20, kSide = 32;
  std::vector<double> pairs(kSide * kSide, 0);
  for (int i = 0; i < kDraws; ++i) {
    const auto u = static_cast<size_t>(UnitDouble(a()) * kSide);
    const auto v = static_cast<size_t>(UnitDouble(b()) * kSide);
    pairs[u * kSide + v] += 1;
  }
  const std::vector<double> expected(kSide * kSide, double(kDraws) / (kSide * kSide));
  return PearsonChiSquare(pairs, expected).p_value;
}

TEST(Uniformity, NeighbouringStreamsAreIndependent) {
  Xorshift64Star a(8, 41), b(8, 42);
  EXPECT_GT(JointUniformity([&] { return a.Next(); }, [&] { return b.Next(); }),
            test::kChiSquareAlpha);
  CounterRng c(8, 41), d(8, 42);
  EXPECT_GT(JointUniformity([&] { return c.Next(); }, [&] { return d.Next(); }),
            test::kChiSquareAlpha);
  // What the test catches: a stream that is a copy of another.
  Xorshift64Star e(8, 41), f(8, 41);
  EXPECT_LT(JointUniformity([&] { return e.Next(); }, [&] { return f.Next(); }),
            test::kChiSquareAlpha);
}

}  // namespace
}  // namespace shs
