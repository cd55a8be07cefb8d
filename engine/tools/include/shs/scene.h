// Scene files: many coefficient vectors of one domain and degree (light probes, irradiance
// caches, guiding records), read one vector at a time so that a scene never has to fit in
// memory.
//
// Binary layout (.shscene, little-endian):
//   0   magic "SHSSCENE"
//   8   u32 version (1)
//   12  u8 domain (0 sphere, 1 hemisphere), 3 zero bytes
//   16  u32 degree L
//   20  u32 zero
//   24  u64 count, the number of vectors
//   32  u64 checksum of bytes 0..31
//   40  24 zero bytes
//   64  count records: (L+1)^2 doubles in index order i = l(l+1) + m, then the u64 checksum of
//       those bytes
// The file size must be 64 + count ((L+1)^2 8 + 8) exactly, which Open checks before reading
// a vector; each record's checksum and values are checked before it is returned.
//
// Text form: a first line "shs-scene DOMAIN DEGREE" ("shs-scene sphere 2"), then one vector
// per line, (L+1)^2 numbers separated by spaces or commas; '#' starts a comment, blank lines
// are skipped.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "shs/basis.h"
#include "shs/export.h"

namespace shs {

class SHS_API SceneReader {
 public:
  // Opens either form; throws shs::Error (kIo, kCorrupt, kInvalidArgument) naming the path.
  static SceneReader Open(const std::string& path);
  ~SceneReader();
  SceneReader(SceneReader&&) noexcept;
  SceneReader& operator=(SceneReader&&) noexcept;

  Domain domain() const;
  int degree() const;
  // The vector count from the header (binary), or -1 for text until the end is reached.
  int64_t count() const;

  // The next vector into `out` ((L+1)^2 values); false at the end. Throws shs::Error naming
  // the path and the vector (or line) for a damaged record, a bad number or a wrong count.
  bool Next(std::vector<double>& out);

 private:
  struct State;
  explicit SceneReader(std::unique_ptr<State> state);
  std::unique_ptr<State> state_;
};

enum class SceneFormat : uint8_t { kBinary, kText };

// Writes a scene to a temporary name and renames it into place on Commit (shs::AtomicFile):
// an interrupted write leaves no file, and never a half-written one.
class SHS_API SceneWriter {
 public:
  SceneWriter(const std::string& path, Domain domain, int degree,
              SceneFormat format = SceneFormat::kBinary);
  ~SceneWriter();
  SceneWriter(const SceneWriter&) = delete;
  SceneWriter& operator=(const SceneWriter&) = delete;

  // Validates (size (L+1)^2, finite) and appends one vector.
  void Add(std::span<const double> coeffs);
  void Commit();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace shs
