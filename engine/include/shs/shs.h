/* shs C API: sequence sets, densities and samplers behind opaque handles, for renderers in
 * any language (C, Rust, Python through ctypes, ...). The C++ API (shs/sampler.h) is the
 * reference; this is a thin, stable layer over it.
 *
 * Errors. Every call that can fail returns an shs_status; SHS_OK is 0. On failure the calling
 * thread's message (shs_last_error) names the function and the offending value, and the error
 * callback, if one is set, is called with both before the function returns. Output handles are
 * set to NULL on failure and output arrays are left in an unspecified state (but never hold
 * NaN). No C++ exception ever leaves these functions; running out of memory is
 * SHS_ERROR_OUT_OF_MEMORY.
 *
 * Thread-safety, per call:
 *   - shs_sequence_set_* and shs_density_* handles are immutable once created: every function
 *     that takes them as const may be called from any number of threads at once.
 *   - An shs_sampler is one thread's stream: calls on the same sampler must not overlap; use
 *     one sampler per thread, all sharing one set (that is what they are for).
 *   - Handles are reference counted: created holding one reference, shs_*_retain adds one and
 *     shs_*_release drops one; the last release frees the handle, and must come once no call
 *     on it is in flight. Retain and release may be called from any thread at once, on any
 *     handle (a sampler's count is not part of its stream). A density keeps its set alive,
 *     and a sampler its set, so handles can be released in any order.
 *   - shs_last_error is per thread. shs_set_error_callback may be called from any thread at
 *     any time; a failure reports to the callback set when it happened. The callback runs on
 *     the failing thread, possibly on several at once, and must not call back into shs.
 */
#ifndef SHS_SHS_H_
#define SHS_SHS_H_

#include <stddef.h>
#include <stdint.h>

#include "shs/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/* A C header: typedefs, not C++ aliases. NOLINTBEGIN(modernize-use-using) */

#define SHS_VERSION_MAJOR 2
#define SHS_VERSION_MINOR 0
#define SHS_VERSION_PATCH 0

/* In C++ (the library's side) the enums are fixed to int: any int a C caller passes is then a
 * value the library can check and refuse, where reading an out-of-range value of a plain C++
 * enum would be undefined behaviour. In C, an enum is an int-sized integer either way. */
#ifdef __cplusplus
#define SHS_ENUM(name) enum name : int
#else
#define SHS_ENUM(name) enum name
#endif

/* clang-format does not read SHS_ENUM as an enum. */
/* clang-format off */
typedef SHS_ENUM(shs_status) {
  SHS_OK = 0,
  SHS_ERROR_INVALID_ARGUMENT = 1, /* a value outside its documented range, or NULL */
  SHS_ERROR_UNSUPPORTED = 2,      /* valid in principle, beyond what this build supports */
  SHS_ERROR_IO = 3,               /* the operating system refused a read or a write */
  SHS_ERROR_CORRUPT = 4,          /* a file failed its own consistency checks */
  SHS_ERROR_EXHAUSTED = 5,        /* stored samples ran out under SHS_EXHAUSTION_FAIL */
  SHS_ERROR_CANCELLED = 6,        /* a bake's progress callback asked it to stop */
  SHS_ERROR_OUT_OF_MEMORY = 7,
  SHS_ERROR_INTERNAL = 8          /* a broken invariant inside shs: a bug */
} shs_status;

typedef SHS_ENUM(shs_domain) {
  SHS_DOMAIN_SPHERE = 0,
  SHS_DOMAIN_HEMISPHERE = 1
} shs_domain;

typedef SHS_ENUM(shs_mode) {
  SHS_MODE_MIXTURE = 0, /* samples g / W, the signed-lobe proposal; returns g / W */
  SHS_MODE_EXACT = 1,   /* samples f+ / Z+ by rejection; returns f+ / Z+ */
  SHS_MODE_PAPER = 2    /* the seed paper's sampler, for comparison: has no true pdf */
} shs_mode;

typedef SHS_ENUM(shs_generator) {
  SHS_GENERATOR_XORSHIFT_STEP = 0,
  SHS_GENERATOR_XORSHIFT_JUMP = 1,
  SHS_GENERATOR_COUNTER = 2
} shs_generator;

typedef SHS_ENUM(shs_proposal) {
  SHS_PROPOSAL_LOBES = 0,   /* signed lobes of the basis functions */
  SHS_PROPOSAL_KERNELS = 1, /* the kernel mixture (sphere, degree <= 32, a set with its lobe) */
  SHS_PROPOSAL_AUTO = 2,    /* by the cost model, for expected_samples samples (density.h) */
  SHS_PROPOSAL_TENT = 3,    /* mixture mode: the bilinear interpolant of f+ on a (z, phi) grid */
  SHS_PROPOSAL_BOUND = 4    /* exact mode, L <= 64: a certified bound with a squeeze, (t, phi) grid */
} shs_proposal;

typedef SHS_ENUM(shs_exhaustion) {
  SHS_EXHAUSTION_WRAP = 0,   /* reuse a lobe's stored samples for another turn */
  SHS_EXHAUSTION_EXTEND = 1, /* filter fresh candidates on the fly (same distribution) */
  SHS_EXHAUSTION_FAIL = 2    /* SHS_ERROR_EXHAUSTED */
} shs_exhaustion;
/* clang-format on */

typedef struct shs_sequence_set shs_sequence_set;
typedef struct shs_density shs_density;
typedef struct shs_sampler shs_sampler;

/* One sample: a unit direction and the mode's density there, per steradian. */
typedef struct shs_sample {
  float x, y, z, pdf;
} shs_sample;
typedef struct shs_sample_d {
  double x, y, z, pdf;
} shs_sample_d;

/* The version of the library linked, which may differ from SHS_VERSION_* of the header. */
SHS_API void shs_version(int* major, int* minor, int* patch);
SHS_API const char* shs_status_name(shs_status status); /* "invalid argument", ... */

/* The calling thread's message for its last failed call ("" if none); valid until that
 * thread's next failing call. */
SHS_API const char* shs_last_error(void);

typedef void (*shs_error_callback)(shs_status status, const char* message, void* user);
/* NULL removes the callback. */
SHS_API void shs_set_error_callback(shs_error_callback callback, void* user);

/* ---- Sequence sets ---------------------------------------------------------------------- */

typedef struct shs_bake_options {
  shs_domain domain;
  int degree;
  uint64_t candidates; /* per lobe */
  uint64_t seed;
  shs_generator generator;
  int threads; /* 0: as many as the machine offers */
} shs_bake_options;

/* Defaults: sphere, degree 4, 2^20 candidates per lobe, seed 1, counter generator. */
SHS_API shs_bake_options shs_bake_options_default(void);

/* Bakes every lobe up to options->degree, in parallel. */
SHS_API shs_status shs_sequence_set_bake(const shs_bake_options* options, shs_sequence_set** out);
/* The same, plus the kernel-mixture proposal's lobe from kernel_candidates candidates (sphere,
 * degree <= 32; it accepts 1 / (ceil(degree / 2) + 1)^2 of them; 0: none). */
SHS_API shs_status shs_sequence_set_bake_with_kernel(const shs_bake_options* options,
                                                     uint64_t kernel_candidates,
                                                     shs_sequence_set** out);
/* Loads and validates a .shseq file; a damaged or truncated file is SHS_ERROR_CORRUPT. */
SHS_API shs_status shs_sequence_set_load(const char* path, shs_sequence_set** out);
/* Writes to a temporary name and renames: `path` is never left half-written. */
SHS_API shs_status shs_sequence_set_save(const shs_sequence_set* set, const char* path);
/* Retain adds a reference and returns `set`; release drops one, and the last frees the set.
 * NULL is returned by retain and ignored by release, as for the other handles. */
SHS_API shs_sequence_set* shs_sequence_set_retain(shs_sequence_set* set);
SHS_API void shs_sequence_set_release(shs_sequence_set* set);

SHS_API shs_status shs_sequence_set_info(const shs_sequence_set* set, shs_domain* domain,
                                         int* degree, uint64_t* stored_samples);

/* ---- Densities -------------------------------------------------------------------------- */

/* A coefficient vector of (degree + 1)^2 values (index l (l + 1) + m) for the set's degree,
 * with a sampling mode. prune in [0, 1) drops lobes below that share of the proposal mass
 * (0: none). Signed lobes are the proposal. Z+ is computed when first needed (a pdf of exact
 * mode, shs_density_masses), or here when c_0 <= 0. */
SHS_API shs_status shs_density_create(const shs_sequence_set* set, const double* coeffs,
                                      size_t count, shs_mode mode, double prune, shs_density** out);
/* The same with a proposal: SHS_PROPOSAL_KERNELS is SHS_ERROR_UNSUPPORTED where the set has no
 * kernel lobe, on the hemisphere, above degree 32 and in paper mode; SHS_PROPOSAL_AUTO weighs
 * the tent's setup (mixture mode) and the kernels' against expected_samples (>= 1) samples of
 * this vector, as Proposal::kAuto in shs/density.h. */
SHS_API shs_status shs_density_create_with_proposal(const shs_sequence_set* set,
                                                    const double* coeffs, size_t count,
                                                    shs_mode mode, double prune,
                                                    shs_proposal proposal, double expected_samples,
                                                    shs_density** out);
/* Everything a density takes beyond the set and the coefficients, as shs::DensityOptions.
 * tent_rings: the tent's ring count R (0: max(10, ceil(1.25 (L + 1))); else 2 .. 1024, only
 * with SHS_PROPOSAL_TENT). caller_ns: what the caller spends on this vector and its
 * expected_samples samples beyond the engine (building the vector, tracing the samples), in ns,
 * >= 0: SHS_PROPOSAL_AUTO weighs variance against the whole cost, and a renderer that says
 * what its samples cost gets the lower-variance tent for few samples. bound_rings: the bound's
 * ring count R (0: max(ceil(pi L), k (L + 1)), k = 10 up to L = 16 and 12 above; else
 * ceil(pi L) .. 1448, only with SHS_PROPOSAL_BOUND). */
typedef struct shs_density_options {
  shs_mode mode;
  double prune;
  shs_proposal proposal;
  double expected_samples;
  int tent_rings;
  double caller_ns;
  int bound_rings;
} shs_density_options;

/* Defaults: mixture mode, no pruning, the signed lobes, 256 expected samples, the default R,
 * caller_ns 0. shs_density_create_with_options needs options (NULL is
 * SHS_ERROR_INVALID_ARGUMENT); start from the defaults and set what differs. */
SHS_API shs_density_options shs_density_options_default(void);
SHS_API shs_status shs_density_create_with_options(const shs_sequence_set* set,
                                                   const double* coeffs, size_t count,
                                                   const shs_density_options* options,
                                                   shs_density** out);
/* The proposal a density uses (SHS_PROPOSAL_AUTO resolved). */
SHS_API shs_status shs_density_proposal(const shs_density* density, shs_proposal* proposal);
/* Adds a reference and returns `density`; release drops one, and the last frees it. */
SHS_API shs_density* shs_density_retain(shs_density* density);
SHS_API void shs_density_release(shs_density* density);

/* W (the proposal's mass) and Z+ (the integral of max(f, 0)); either pointer may be NULL. */
SHS_API shs_status shs_density_masses(const shs_density* density, double* proposal_mass,
                                      double* positive_mass);

/* The mode's pdf at n unit directions (x, y, z arrays; lengths within 1e-6 of 1), evaluated
 * direction by direction. */
SHS_API shs_status shs_density_pdf(const shs_density* density, size_t n, const double* x,
                                   const double* y, const double* z, double* pdf);
/* The same values to rounding (within 1e-14 of the terms' magnitudes: the two sum in different
 * orders), evaluated in batches by the SIMD kernels: the entry for many directions. Every
 * direction is checked
 * (SHS_ERROR_INVALID_ARGUMENT names the first that is not of unit length) before paper mode is
 * refused (SHS_ERROR_UNSUPPORTED). */
SHS_API shs_status shs_density_pdf_batch(const shs_density* density, size_t n, const double* x,
                                         const double* y, const double* z, double* pdf);

/* ---- Samplers --------------------------------------------------------------------------- */

typedef struct shs_sampler_options {
  shs_exhaustion exhaustion;
  uint64_t max_draws_per_sample; /* exact mode gives up after this many rejections in a row */
} shs_sampler_options;

SHS_API shs_sampler_options shs_sampler_options_default(void);

/* Stream `stream` of the set: one deterministic sequence of samples (shs/sampler.h), the same
 * however it is cut into calls and on however many threads; no stored sample of a lobe is
 * returned twice before the stream has used all of that lobe's. options may be NULL. */
SHS_API shs_status shs_sampler_create(const shs_sequence_set* set, uint64_t stream,
                                      const shs_sampler_options* options, shs_sampler** out);
/* Partition `index` (< count) of `count` of stream `stream`: its own disjoint share of every
 * lobe's pool, for one of `count` independent consumers (threads, tiles, processes) of one
 * run. Distinct partitions of one stream never return the same stored sample. */
SHS_API shs_status shs_sampler_create_partition(const shs_sequence_set* set, uint64_t stream,
                                                uint32_t index, uint32_t count,
                                                const shs_sampler_options* options,
                                                shs_sampler** out);
/* Adds a reference and returns `sampler`; release drops one, and the last frees it. */
SHS_API shs_sampler* shs_sampler_retain(shs_sampler* sampler);
SHS_API void shs_sampler_release(shs_sampler* sampler);

/* n samples of `density` (built on the sampler's set) into caller-owned memory, written there
 * directly: no copy, no allocation by this layer. On failure out holds some of the samples. */
SHS_API shs_status shs_sampler_sample(shs_sampler* sampler, const shs_density* density, size_t n,
                                      shs_sample* out);
SHS_API shs_status shs_sampler_sample_d(shs_sampler* sampler, const shs_density* density, size_t n,
                                        shs_sample_d* out);
/* The same samples as shs_sampler_sample(_d), bit for bit, computed on `threads` threads
 * (0: all the machine offers); the sampler's stream then stands where it would. */
SHS_API shs_status shs_sampler_sample_parallel(shs_sampler* sampler, const shs_density* density,
                                               size_t n, shs_sample* out, int threads);
SHS_API shs_status shs_sampler_sample_parallel_d(shs_sampler* sampler, const shs_density* density,
                                                 size_t n, shs_sample_d* out, int threads);
/* Structure of arrays; pdf may be NULL for directions only (cheaper in mixture mode). The
 * samples pass through a buffer the sampler keeps, which grows to the largest n asked: once
 * it has, calls allocate nothing. */
SHS_API shs_status shs_sampler_sample_soa(shs_sampler* sampler, const shs_density* density,
                                          size_t n, float* x, float* y, float* z, float* pdf);

/* Fields are only ever appended. All but `discarded` depend only on the samples taken:
 *   samples     returned
 *   draws       proposal draws taken from the stream: samples + rejections
 *   rejections  exact mode's rejected draws
 *   candidates  stored candidates stepped over, accepted ones included
 *   wraps       turns of reuse begun (SHS_EXHAUSTION_WRAP)
 *   extended    draws filtered on the fly past the stored samples (SHS_EXHAUSTION_EXTEND)
 *   discarded   exact mode's draws evaluated past a call's last sample and given back to the
 *               stream (they are its next ones): depends on how the samples were cut into
 *               calls */
typedef struct shs_sampler_counters {
  uint64_t samples, draws, rejections, candidates, wraps, extended;
  uint64_t discarded;
} shs_sampler_counters;

SHS_API shs_status shs_sampler_counters_get(const shs_sampler* sampler, shs_sampler_counters* out);

/* NOLINTEND(modernize-use-using) */

#ifdef __cplusplus
}
#endif

#endif /* SHS_SHS_H_ */
