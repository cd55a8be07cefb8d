#include "shs/rng.h"

#include <array>
#include <string>
#include <vector>

#include "shs/error.h"

namespace shs {
namespace {

// A 64x64 matrix over GF(2) by columns: M v = XOR of column[b] for every set bit b of v.
using BitMatrix = std::array<uint64_t, 64>;

uint64_t Apply(const BitMatrix& a, uint64_t v) {
  uint64_t r = 0;
  for (int b = 0; b < 64; ++b) {
    if ((v >> b) & 1) r ^= a[b];
  }
  return r;
}

BitMatrix Multiply(const BitMatrix& a, const BitMatrix& b) {
  BitMatrix c;
  for (int k = 0; k < 64; ++k) c[k] = Apply(a, b[k]);
  return c;
}

// T, the xorshift state update (without the output multiply), applied to each unit vector.
BitMatrix StepMatrix() {
  BitMatrix t;
  for (int b = 0; b < 64; ++b) {
    uint64_t x = uint64_t{1} << b;
    x ^= x >> 12;
    x ^= x << 25;
    x ^= x >> 27;
    t[b] = x;
  }
  return t;
}

// For every hex digit position j and value d = 1..15, T^(d 16^j) in nibble form: entry
// [p][v] is the matrix applied to nibble value v at nibble position p, so a product is 16
// lookups and 15 XORs.
class JumpTables {
 public:
  static const JumpTables& Instance() {
    static const JumpTables tables;
    return tables;
  }

  uint64_t Jump(uint64_t state, uint64_t n) const {
    for (int j = 0; n != 0; ++j, n >>= 4) {
      const uint64_t d = n & 15;
      if (d == 0) continue;
      const uint64_t* table = &nibbles_[(static_cast<size_t>(j) * 15 + (d - 1)) * 256];
      uint64_t r = 0;
      for (int p = 0; p < 16; ++p) r ^= table[p * 16 + ((state >> (4 * p)) & 15)];
      state = r;
    }
    return state;
  }

 private:
  JumpTables() : nibbles_(16 * 15 * 256) {
    BitMatrix power = StepMatrix();  // T^(16^j)
    for (int j = 0; j < 16; ++j) {
      BitMatrix multiple = power;  // T^(d 16^j)
      for (int d = 1; d <= 15; ++d) {
        uint64_t* table = &nibbles_[(static_cast<size_t>(j) * 15 + (d - 1)) * 256];
        for (int p = 0; p < 16; ++p) {
          for (int v = 0; v < 16; ++v) {
            uint64_t r = 0;
            for (int bit = 0; bit < 4; ++bit) {
              if ((v >> bit) & 1) r ^= multiple[4 * p + bit];
            }
            table[p * 16 + v] = r;
          }
        }
        multiple = Multiply(multiple, power);
      }
      power = multiple;  // after d = 15 the loop multiplied once more: T^(16^(j+1))
    }
  }

  std::vector<uint64_t> nibbles_;
};

uint64_t GroupBase(uint64_t seed, uint64_t stream) {
  return SplitMix64(seed, (stream >> kStreamGroupBits) + 1);
}

uint64_t BlockOffset(uint64_t stream) {
  const uint64_t block = stream & ((uint64_t{1} << kStreamGroupBits) - 1);
  return block << kStreamBlockBits;
}

}  // namespace

Xorshift64Star::Xorshift64Star(uint64_t seed, uint64_t stream) : state_(GroupBase(seed, stream)) {
  if (state_ == 0) state_ = kGoldenGamma;  // the one fixed point of xorshift
  Jump(BlockOffset(stream));
}

Xorshift64Star Xorshift64Star::FromState(uint64_t state) {
  if (state == 0) {
    throw Error(ErrorCode::kInvalidArgument,
                "Xorshift64Star::FromState: state 0 is the generator's fixed point");
  }
  return Xorshift64Star(state);
}

void Xorshift64Star::Jump(uint64_t n) { state_ = JumpTables::Instance().Jump(state_, n); }

CounterRng::CounterRng(uint64_t seed, uint64_t stream)
    : key_(GroupBase(seed, stream)), counter_(BlockOffset(stream)) {}

}  // namespace shs
