// Skip bytes read in bulk, for seeking a lobe's cursor to a stored sample: from a checkpoint,
// the position of sample j is the checkpoint's plus the count and sum of the skips between.
#pragma once

#include <cstddef>
#include <cstdint>

namespace shs::simd {

// The number r of leading bytes of p[0, n) that are not 255 (255 opens an escape: a varint
// follows), and in *sum the sum of those r bytes.
//   Lanes: uint8_t, summed in uint64_t lanes.
//   Error: none (integer arithmetic, bit-identical to SkipRunScalar).
//   Range: any bytes, any n, any alignment; reads no byte at or past p + n.
size_t SkipRun(const uint8_t* p, size_t n, uint64_t* sum);
// The scalar twin.
size_t SkipRunScalar(const uint8_t* p, size_t n, uint64_t* sum);

}  // namespace shs::simd
