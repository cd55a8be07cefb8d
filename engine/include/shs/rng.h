// Random number generators: seeded expansion, the paper's xorshift stepped one output at a
// time, the same xorshift with O(1) jump-ahead, and a counter-based generator.
//
// Streams: every generator is addressed by (seed, stream). Streams come in groups of 2^24;
// stream s of a group owns the block of 2^40 consecutive outputs that starts 2^40 (s mod 2^24)
// outputs after the group's base point, so streams within a group never overlap before 2^40
// outputs. Each group's base point is the (group+1)-th SplitMix64 output of the seed: groups
// start at effectively random points of the period.
#pragma once

#include <cstdint>

#include "shs/export.h"

namespace shs {

inline constexpr int kStreamBlockBits = 40;
inline constexpr int kStreamGroupBits = 24;

// SplitMix64's output function (Stafford's "Mix13" finalizer): a bijection of 64-bit words
// whose every output bit depends on every input bit.
constexpr uint64_t Mix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

inline constexpr uint64_t kGoldenGamma = 0x9E3779B97F4A7C15ull;

// The k-th output (k >= 1) of SplitMix64 seeded with `seed` (Steele, Lea, Flood 2014).
constexpr uint64_t SplitMix64(uint64_t seed, uint64_t k) { return Mix64(seed + k * kGoldenGamma); }

// Uniform floats from the top bits of a 64-bit output: [0, 1), never 1.
constexpr float UnitFloat(uint64_t bits) { return static_cast<float>(bits >> 40) * 0x1p-24f; }
constexpr double UnitDouble(uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1p-53; }

// xorshift64* (Marsaglia 2003; Vigna 2016): a 64-bit xorshift state (shifts 12, 25, 27, full
// period 2^64 - 1) whose output is multiplied by an odd constant.
//
// Why this variant: the state update is linear over GF(2), so jumping ahead n outputs is a
// fixed 64x64 bit matrix, and with a 64-bit state a matrix in nibble-table form is 2 KiB (a
// 256-bit state would need 32 KiB per matrix). The multiply scrambles the high bits, which are
// the ones UnitFloat/UnitDouble use. Known weaknesses: the low bits of the output keep the
// state's linear structure (xorshift64* fails BigCrush's MatrixRank and linear-complexity
// tests on them, so never use them alone); the period 2^64 - 1 is small by modern standards,
// hence the disjoint 2^40-output stream blocks above; and an all-zero state is a fixed point,
// which seeding through SplitMix64 avoids.
class SHS_API Xorshift64Star {
 public:
  Xorshift64Star(uint64_t seed, uint64_t stream);

  // A generator at an exact state (never 0), for replaying a stored checkpoint.
  static Xorshift64Star FromState(uint64_t state);

  uint64_t Next() {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    return state_ * 0x2545F4914F6CDD1Dull;
  }

  // Skips n outputs by stepping: O(n), the paper's baseline.
  void Discard(uint64_t n) {
    for (; n > 0; --n) Next();
  }

  // Skips n outputs with precomputed tables of T^(d 16^j): one 16-lookup matrix product per
  // non-zero hex digit of n (a single one for n < 16 and for any d 16^j; three for
  // n < 4096). Same result as Discard(n), bit for bit. The tables (480 KiB) are built on
  // first use, thread-safely.
  void Jump(uint64_t n);

  // The faster of the two for n: a step costs ~1.7 ns, a one-digit jump ~8 ns on the 2-core
  // AVX-512 machine (bench/rng_bench), so skips shorter than kJumpCrossover are stepped.
  static constexpr uint64_t kJumpCrossover = 5;
  void Advance(uint64_t n) {
    if (n < kJumpCrossover) {
      Discard(n);
    } else {
      Jump(n);
    }
  }

  uint64_t state() const { return state_; }

 private:
  explicit Xorshift64Star(uint64_t state) : state_(state) {}
  uint64_t state_;
};

// Counter-based: output k of a stream is Mix64(key + k * golden gamma), i.e. SplitMix64 from
// the stream's key, so skipping is an addition and SIMD lanes can be filled independently.
// Streams follow the same blocks as above (the block offset is added to the counter).
class SHS_API CounterRng {
 public:
  CounterRng(uint64_t seed, uint64_t stream);

  static constexpr uint64_t Hash(uint64_t key, uint64_t counter) {
    return Mix64(key + counter * kGoldenGamma);
  }

  uint64_t Next() { return Hash(key_, counter_++); }
  void Discard(uint64_t n) { counter_ += n; }

  uint64_t key() const { return key_; }
  uint64_t counter() const { return counter_; }

 private:
  uint64_t key_, counter_;
};

// Which generator a sequence set was baked with. The two xorshift kinds produce identical
// samples; they differ in how a stream skips.
enum class GeneratorKind : uint8_t { kXorshiftStep = 0, kXorshiftJump = 1, kCounter = 2 };

SHS_API const char* GeneratorKindName(GeneratorKind kind);

}  // namespace shs
