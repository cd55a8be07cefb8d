// The .shseq file layout, version 2. Little-endian, every section 64-byte aligned so that a
// memory-mapped file is used in place:
//
//   FileHeader        128 bytes at offset 0
//   LobeRecord[]      lobe_count x 64 bytes at lobe_offset
//   CheckpointRecord[] checkpoint_count x 24 bytes at checkpoint_offset
//   payload           skip bytes of every lobe, at payload_offset
//   checksum          the last 8 bytes: Checksum() of everything before them
//
// Version 2 adds LobeRecord::kind (it was an unused, zero byte in version 1): a record is a
// basis-function lobe (kind 0) or the zonal proposal kernel (kind 1, at most one,
// the last record; engine/src/proposal/kernel_grid.h). A set without a kernel lobe is written as
// version 1, so builds that predate kernels read it; version 1 files load as before.
#pragma once

#include <bit>
#include <cstdint>
#include <span>

#include "shs/lobes.h"

namespace shs::detail {

static_assert(std::endian::native == std::endian::little, "the .shseq format is little-endian");

inline constexpr char kMagic[8] = {'S', 'H', 'S', 'S', 'E', 'Q', '\x1a', '\n'};
inline constexpr uint32_t kFormatVersion = 2;
inline constexpr uint32_t kKernelFormatVersion = 2;  // the first version with kernel lobes

// LobeRecord::kind.
inline constexpr uint8_t kBasisLobe = 0;
inline constexpr uint8_t kKernelLobe = 1;
inline constexpr uint64_t kSectionAlignment = 64;

struct FileHeader {
  char magic[8];
  uint32_t version;
  uint32_t header_bytes;
  uint64_t file_bytes;
  uint8_t domain;
  uint8_t generator;
  uint16_t reserved;
  int32_t degree;
  uint64_t seed;
  uint32_t lobe_count;
  uint32_t checkpoint_interval;
  uint64_t lobe_offset;
  uint64_t checkpoint_offset;
  uint64_t checkpoint_count;
  uint64_t payload_offset;
  uint64_t payload_bytes;
  uint8_t unused[40];
};
static_assert(sizeof(FileHeader) == 128);

struct LobeRecord {
  int32_t index;  // basis index i = l(l+1) + m; for the kernel lobe, its root degree n
  uint8_t sign;   // 0 (+) or 1 (-); 0 for the kernel lobe
  uint8_t kind;   // kBasisLobe or kKernelLobe (version 2; zero in version 1)
  uint8_t unused[2];
  double mass;
  double bound;
  uint64_t candidates;
  uint64_t samples;
  uint64_t payload_begin;  // relative to payload_offset
  uint64_t payload_bytes;
  uint64_t first_checkpoint;
};
static_assert(sizeof(LobeRecord) == 64);

// Candidate stream ids (the threshold stream is the next one): 2 (2 i + sign) for a basis lobe,
// and for the kernel one past every basis lobe's of the largest degree.
inline constexpr uint64_t kKernelStream = 4 * uint64_t{kMaxLobeDegree + 1} * (kMaxLobeDegree + 1);

constexpr uint64_t LobeStream(const LobeRecord& r) {
  return r.kind == kKernelLobe ? kKernelStream : 2 * (2 * static_cast<uint64_t>(r.index) + r.sign);
}

struct CheckpointRecord {
  uint64_t byte;  // relative to the lobe's payload
  uint64_t candidate;
  uint64_t state;
};
static_assert(sizeof(CheckpointRecord) == 24);

// Four interleaved chains of Mix64 over 8-byte words (the tail zero-padded), joined with the
// length: one changed word changes its chain through a bijection, so any damage is caught
// but with probability 2^-64.
uint64_t Checksum(std::span<const uint8_t> bytes);

constexpr uint64_t AlignUp(uint64_t n) {
  return (n + kSectionAlignment - 1) / kSectionAlignment * kSectionAlignment;
}

}  // namespace shs::detail
