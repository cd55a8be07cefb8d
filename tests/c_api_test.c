/* The C API, from C: lifetimes, errors (status, per-thread message, callback), the samples'
 * distribution and pdfs, the batch pdf, determinism, files, exhaustion. Exits non-zero on any
 * failure. */
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shs/shs.h"

static const double kPi = 3.14159265358979323846;

static int failures = 0;
#define CHECK(condition)                                                            \
  do {                                                                              \
    if (!(condition)) {                                                             \
      fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #condition); \
      ++failures;                                                                   \
    }                                                                               \
  } while (0)

static int callback_calls = 0;
static shs_status callback_status = SHS_OK;
static char callback_message[512];
static void OnError(shs_status status, const char* message, void* user) {
  ++*(int*)user;
  callback_status = status;
  snprintf(callback_message, sizeof callback_message, "%s", message);
}

static void* FailInAnotherThread(void* unused) {
  (void)unused;
  shs_sequence_set* set = NULL;
  CHECK(shs_sequence_set_load("/nonexistent/other-thread.shseq", &set) == SHS_ERROR_IO);
  CHECK(strstr(shs_last_error(), "other-thread") != NULL);
  return NULL;
}

static shs_sequence_set* Bake(int degree, uint64_t candidates) {
  shs_bake_options options = shs_bake_options_default();
  options.degree = degree;
  options.candidates = candidates;
  shs_sequence_set* set = NULL;
  CHECK(shs_sequence_set_bake(&options, &set) == SHS_OK);
  CHECK(set != NULL);
  return set;
}

static void Errors(void) {
  int major = 0, minor = -1, patch = -1;
  shs_version(&major, &minor, &patch);
  CHECK(major == SHS_VERSION_MAJOR && minor == SHS_VERSION_MINOR && patch == SHS_VERSION_PATCH);
  CHECK(strcmp(shs_status_name(SHS_ERROR_CORRUPT), "corrupt data") == 0);

  shs_set_error_callback(OnError, &callback_calls);
  shs_bake_options options = shs_bake_options_default();
  options.degree = -3;
  shs_sequence_set* set = (shs_sequence_set*)&options; /* must come back NULL */
  CHECK(shs_sequence_set_bake(&options, &set) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(set == NULL);
  CHECK(strstr(shs_last_error(), "degree -3") != NULL);
  CHECK(callback_calls == 1 && callback_status == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strcmp(callback_message, shs_last_error()) == 0);

  options = shs_bake_options_default();
  options.domain = (shs_domain)7;
  CHECK(shs_sequence_set_bake(&options, &set) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "domain 7") != NULL);
  CHECK(shs_sequence_set_bake(NULL, &set) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "options is NULL") != NULL);
  CHECK(shs_density_create(NULL, NULL, 0, SHS_MODE_EXACT, 0, NULL) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(callback_calls == 4);
  shs_set_error_callback(NULL, NULL);
  CHECK(shs_sampler_sample(NULL, NULL, 0, NULL) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(callback_calls == 4);

  /* The message is the calling thread's. */
  pthread_t thread;
  CHECK(pthread_create(&thread, NULL, FailInAnotherThread, NULL) == 0);
  CHECK(pthread_join(thread, NULL) == 0);
  CHECK(strstr(shs_last_error(), "sampler is NULL") != NULL);

  /* Coefficients: a wrong count, NaN, nowhere positive; the set is unharmed. */
  set = Bake(1, 1 << 12);
  shs_density* density = (shs_density*)set;
  const double three[3] = {1, 0, 0};
  CHECK(shs_density_create(set, three, 3, SHS_MODE_EXACT, 0, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  CHECK(density == NULL);
  const double nan_coeffs[4] = {1, NAN, 0, 0};
  CHECK(shs_density_create(set, nan_coeffs, 4, SHS_MODE_EXACT, 0, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  const double negative[4] = {-1, 0, 0.1, 0};
  CHECK(shs_density_create(set, negative, 4, SHS_MODE_EXACT, 0, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  CHECK(shs_density_create(set, negative, 4, (shs_mode)9, 0, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "mode 9") != NULL);

  /* The paper's sampler has no pdf to evaluate. */
  const double fine[4] = {1, 0, 0.2, 0};
  CHECK(shs_density_create(set, fine, 4, SHS_MODE_PAPER, 0, &density) == SHS_OK);
  const double x = 0, y = 0, z = 1;
  double pdf = -1;
  CHECK(shs_density_pdf(density, 1, &x, &y, &z, &pdf) == SHS_ERROR_UNSUPPORTED);
  shs_density_release(density);
  CHECK(shs_density_create(set, fine, 4, SHS_MODE_MIXTURE, 0, &density) == SHS_OK);
  const double long_z = 1.5;
  CHECK(shs_density_pdf(density, 1, &x, &y, &long_z, &pdf) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "unit length") != NULL);
  shs_density_release(density);
  shs_sequence_set_release(set);
  shs_sequence_set_release(NULL);
}

/* f = Y_0^0 + 0.5 Y_1^0 is positive everywhere: exact samples have E[z] = 0.5 / sqrt(3)
 * and, as the pdf is f / Z+, E[1 / pdf] = 4 pi. Each is checked to 5 standard errors. */
static void Distribution(void) {
  shs_sequence_set* set = Bake(1, 1 << 16);
  const double coeffs[4] = {1, 0, 0.5, 0};
  shs_density* density = NULL;
  CHECK(shs_density_create(set, coeffs, 4, SHS_MODE_EXACT, 0, &density) == SHS_OK);
  double w = 0, z_plus = 0;
  CHECK(shs_density_masses(density, &w, &z_plus) == SHS_OK);
  CHECK(fabs(z_plus - sqrt(4 * kPi)) < 1e-9); /* integral of Y_0^0 */
  CHECK(w >= z_plus);

  shs_sampler* sampler = NULL;
  CHECK(shs_sampler_create(set, 11, NULL, &sampler) == SHS_OK);
  enum { kCount = 200000 };
  shs_sample_d* samples = malloc(kCount * sizeof *samples);
  CHECK(shs_sampler_sample_d(sampler, density, kCount, samples) == SHS_OK);
  double sum_z = 0, sum_z2 = 0, sum_r = 0, sum_r2 = 0, worst = 0;
  for (int k = 0; k < kCount; ++k) {
    const shs_sample_d s = samples[k];
    sum_z += s.z, sum_z2 += s.z * s.z;
    sum_r += 1 / s.pdf, sum_r2 += 1 / (s.pdf * s.pdf);
    double pdf = 0;
    if (k < 1000) {
      CHECK(shs_density_pdf(density, 1, &s.x, &s.y, &s.z, &pdf) == SHS_OK);
      const double error = fabs(pdf - s.pdf) / pdf;
      worst = error > worst ? error : worst;
    }
  }
  const double mean_z = sum_z / kCount, se_z = sqrt((sum_z2 / kCount - mean_z * mean_z) / kCount);
  const double mean_r = sum_r / kCount, se_r = sqrt((sum_r2 / kCount - mean_r * mean_r) / kCount);
  printf("E[z] %.5f (want %.5f, se %.5f), E[1/pdf] %.4f (want %.4f, se %.4f), pdf error %.1e\n",
         mean_z, 0.5 / sqrt(3), se_z, mean_r, 4 * kPi, se_r, worst);
  CHECK(fabs(mean_z - 0.5 / sqrt(3)) < 5 * se_z);
  CHECK(fabs(mean_r - 4 * kPi) < 5 * se_r);
  CHECK(worst < 1e-12);

  shs_sampler_counters counters;
  CHECK(shs_sampler_counters_get(sampler, &counters) == SHS_OK);
  CHECK(counters.samples == kCount && counters.draws >= kCount);
  free(samples);
  shs_sampler_release(sampler);
  shs_density_release(density);
  shs_sequence_set_release(set);
}

/* The kernel-mixture proposal: baked with its lobe, forced or chosen, and exact for the same
 * density as above; refused by value where it cannot serve. */
static void Kernels(void) {
  shs_bake_options options = shs_bake_options_default();
  options.degree = 4;
  options.candidates = 1 << 12;
  shs_sequence_set* set = NULL;
  CHECK(shs_sequence_set_bake_with_kernel(&options, 1 << 22, &set) == SHS_OK);
  double coeffs[25] = {0};
  coeffs[0] = 1, coeffs[2] = 0.5;
  shs_density* density = NULL;
  CHECK(shs_density_create_with_proposal(set, coeffs, 25, SHS_MODE_EXACT, 0, SHS_PROPOSAL_KERNELS,
                                         1, &density) == SHS_OK);
  shs_proposal proposal = SHS_PROPOSAL_AUTO;
  CHECK(shs_density_proposal(density, &proposal) == SHS_OK && proposal == SHS_PROPOSAL_KERNELS);
  shs_sampler* sampler = NULL;
  CHECK(shs_sampler_create(set, 3, NULL, &sampler) == SHS_OK);
  enum { kCount = 100000 };
  shs_sample_d* samples = malloc(kCount * sizeof *samples);
  CHECK(shs_sampler_sample_d(sampler, density, kCount, samples) == SHS_OK);
  double sum_z = 0, sum_z2 = 0;
  for (int k = 0; k < kCount; ++k) sum_z += samples[k].z, sum_z2 += samples[k].z * samples[k].z;
  const double mean_z = sum_z / kCount, se_z = sqrt((sum_z2 / kCount - mean_z * mean_z) / kCount);
  printf("kernels: E[z] %.5f (want %.5f, se %.5f)\n", mean_z, 0.5 / sqrt(3), se_z);
  CHECK(fabs(mean_z - 0.5 / sqrt(3)) < 5 * se_z);
  free(samples);
  shs_sampler_release(sampler);
  shs_density_release(density);
  /* Mixture mode: the lobes, which need no setup, for one sample (for many samples of a vector
   * whose lobes cancel, the tent: tent_test.cpp). */
  CHECK(shs_density_create_with_proposal(set, coeffs, 25, SHS_MODE_MIXTURE, 0, SHS_PROPOSAL_AUTO, 1,
                                         &density) == SHS_OK);
  CHECK(shs_density_proposal(density, &proposal) == SHS_OK && proposal == SHS_PROPOSAL_LOBES);
  shs_density_release(density);
  CHECK(shs_density_create_with_proposal(set, coeffs, 25, SHS_MODE_EXACT, 0, (shs_proposal)5, 1,
                                         &density) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "proposal 5") != NULL);
  CHECK(shs_density_create_with_proposal(set, coeffs, 25, SHS_MODE_EXACT, 0, SHS_PROPOSAL_AUTO, 0,
                                         &density) == SHS_ERROR_INVALID_ARGUMENT);
  shs_sequence_set_release(set);
  shs_sequence_set* plain = Bake(4, 1 << 10);
  CHECK(shs_density_create_with_proposal(plain, coeffs, 25, SHS_MODE_EXACT, 0, SHS_PROPOSAL_KERNELS,
                                         1, &density) == SHS_ERROR_UNSUPPORTED);
  CHECK(strstr(shs_last_error(), "no kernel lobe") != NULL);
  CHECK(density == NULL);
  shs_sequence_set_release(plain);
  options.domain = SHS_DOMAIN_HEMISPHERE;
  CHECK(shs_sequence_set_bake_with_kernel(&options, 1000, &set) == SHS_ERROR_UNSUPPORTED);
}

/* The same stream gives the same samples through every layout; pdf NULL gives directions. */
static void Layouts(void) {
  shs_sequence_set* set = Bake(2, 1 << 14);
  const double coeffs[9] = {1, 0.3, -0.2, 0.4, 0.1, 0, -0.3, 0.2, 0.1};
  shs_density* density = NULL;
  CHECK(shs_density_create(set, coeffs, 9, SHS_MODE_MIXTURE, 0, &density) == SHS_OK);
  enum { kCount = 500 };
  shs_sample aos[kCount];
  float x[kCount], y[kCount], z[kCount], pdf[kCount], dx[kCount], dy[kCount], dz[kCount];
  shs_sampler *a = NULL, *b = NULL, *c = NULL;
  CHECK(shs_sampler_create(set, 3, NULL, &a) == SHS_OK);
  CHECK(shs_sampler_create(set, 3, NULL, &b) == SHS_OK);
  CHECK(shs_sampler_create(set, 3, NULL, &c) == SHS_OK);
  CHECK(shs_sampler_sample(a, density, kCount, aos) == SHS_OK);
  CHECK(shs_sampler_sample_soa(b, density, kCount, x, y, z, pdf) == SHS_OK);
  CHECK(shs_sampler_sample_soa(c, density, kCount, dx, dy, dz, NULL) == SHS_OK);
  int same = 1;
  for (int k = 0; k < kCount; ++k) {
    same &= aos[k].x == x[k] && aos[k].y == y[k] && aos[k].z == z[k] && aos[k].pdf == pdf[k];
    same &= dx[k] == x[k] && dy[k] == y[k] && dz[k] == z[k];
  }
  CHECK(same);
  /* Another stream differs. */
  shs_sampler* d = NULL;
  CHECK(shs_sampler_create(set, 4, NULL, &d) == SHS_OK);
  CHECK(shs_sampler_sample(d, density, kCount, aos) == SHS_OK);
  CHECK(aos[0].x != x[0] || aos[1].x != x[1]);
  /* A density of another set is refused. */
  shs_sequence_set* other = Bake(2, 1 << 10);
  shs_sampler* e = NULL;
  CHECK(shs_sampler_create(other, 1, NULL, &e) == SHS_OK);
  CHECK(shs_sampler_sample(e, density, 1, aos) == SHS_ERROR_INVALID_ARGUMENT);
  shs_sampler_release(e);
  shs_sequence_set_release(other);
  /* Handles are released in any order: the density and samplers keep the set alive. */
  shs_sequence_set_release(set);
  CHECK(shs_sampler_sample(a, density, kCount, aos) == SHS_OK);
  shs_density_release(density);
  shs_sampler_release(a);
  shs_sampler_release(b);
  shs_sampler_release(c);
  shs_sampler_release(d);
}

/* One stream in pieces, serial or parallel, gives the same samples; partitions share none. */
static void Streams(void) {
  shs_sequence_set* set = Bake(2, 1 << 14);
  const double coeffs[9] = {1, 0.3, -0.2, 0.4, 0.1, 0, -0.3, 0.2, 0.1};
  shs_density* density = NULL;
  CHECK(shs_density_create(set, coeffs, 9, SHS_MODE_EXACT, 0, &density) == SHS_OK);
  enum { kCount = 3000 };
  static shs_sample_d whole[kCount], pieces[kCount];
  shs_sampler *a = NULL, *b = NULL;
  CHECK(shs_sampler_create(set, 8, NULL, &a) == SHS_OK);
  CHECK(shs_sampler_create(set, 8, NULL, &b) == SHS_OK);
  CHECK(shs_sampler_sample_d(a, density, kCount, whole) == SHS_OK);
  CHECK(shs_sampler_sample_d(b, density, 1000, pieces) == SHS_OK);
  CHECK(shs_sampler_sample_parallel_d(b, density, kCount - 1000, pieces + 1000, 2) == SHS_OK);
  // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison): the same bits, not equal values
  CHECK(memcmp(whole, pieces, sizeof whole) == 0);
  CHECK(shs_sampler_sample_parallel(b, density, 1, NULL, -1) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "threads -1") != NULL);

  /* Two partitions of stream 8 never return the same direction. */
  static shs_sample left[kCount], right[kCount];
  shs_sampler *p0 = NULL, *p1 = NULL, *bad = NULL;
  CHECK(shs_sampler_create_partition(set, 8, 0, 2, NULL, &p0) == SHS_OK);
  CHECK(shs_sampler_create_partition(set, 8, 1, 2, NULL, &p1) == SHS_OK);
  CHECK(shs_sampler_sample_parallel(p0, density, kCount, left, 0) == SHS_OK);
  CHECK(shs_sampler_sample(p1, density, kCount, right) == SHS_OK);
  int shared = 0;
  for (int i = 0; i < kCount; ++i) {
    for (int j = 0; j < kCount; ++j) {
      shared += left[i].x == right[j].x && left[i].y == right[j].y && left[i].z == right[j].z;
    }
  }
  CHECK(shared == 0);
  CHECK(shs_sampler_create_partition(set, 8, 2, 2, NULL, &bad) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(bad == NULL);
  CHECK(strstr(shs_last_error(), "partition index 2 is not below the partition count 2") != NULL);
  CHECK(shs_sampler_create_partition(set, 8, 0, 0, NULL, &bad) == SHS_ERROR_INVALID_ARGUMENT);
  shs_sampler_release(a);
  shs_sampler_release(b);
  shs_sampler_release(p0);
  shs_sampler_release(p1);
  shs_density_release(density);
  shs_sequence_set_release(set);
}

/* Retain adds a reference: a handle released once after a retain is still usable. */
static void References(void) {
  shs_sequence_set* set = Bake(1, 1 << 12);
  CHECK(shs_sequence_set_retain(set) == set);
  shs_sequence_set_release(set);
  int degree = -1;
  CHECK(shs_sequence_set_info(set, NULL, &degree, NULL) == SHS_OK && degree == 1);
  const double coeffs[4] = {1, 0, 0.5, 0};
  shs_density* density = NULL;
  CHECK(shs_density_create(set, coeffs, 4, SHS_MODE_EXACT, 0, &density) == SHS_OK);
  shs_sampler* sampler = NULL;
  CHECK(shs_sampler_create(set, 5, NULL, &sampler) == SHS_OK);
  shs_sequence_set_release(set); /* the density and the sampler hold it */
  CHECK(shs_density_retain(density) == density);
  CHECK(shs_sampler_retain(sampler) == sampler);
  CHECK(shs_sampler_retain(sampler) == sampler);
  shs_density_release(density);
  shs_sampler_release(sampler);
  shs_sampler_release(sampler);
  shs_sample samples[64];
  CHECK(shs_sampler_sample(sampler, density, 64, samples) == SHS_OK);
  const double x = 0, y = 0, z = 1;
  double pdf = 0;
  CHECK(shs_density_pdf(density, 1, &x, &y, &z, &pdf) == SHS_OK && pdf > 0);
  shs_sampler_release(sampler);
  shs_density_release(density);
  CHECK(shs_sequence_set_retain(NULL) == NULL);
  CHECK(shs_density_retain(NULL) == NULL);
  CHECK(shs_sampler_retain(NULL) == NULL);
  shs_density_release(NULL);
  shs_sampler_release(NULL);
}

/* The counters, discarded included: exact mode's draws are samples + rejections. */
static void Counters(void) {
  shs_sequence_set* set = Bake(2, 1 << 12);
  const double coeffs[9] = {1, 0.3, -0.2, 0.4, 0.1, 0, -0.3, 0.2, 0.1};
  shs_density* density = NULL;
  CHECK(shs_density_create(set, coeffs, 9, SHS_MODE_EXACT, 0, &density) == SHS_OK);
  shs_sampler* sampler = NULL;
  CHECK(shs_sampler_create(set, 2, NULL, &sampler) == SHS_OK);
  static shs_sample samples[1000];
  for (int call = 0; call < 10; ++call) {
    CHECK(shs_sampler_sample(sampler, density, 1 + 97 * call, samples) == SHS_OK);
  }
  shs_sampler_counters c;
  memset(&c, 0xff, sizeof c);
  CHECK(shs_sampler_counters_get(sampler, &c) == SHS_OK);
  CHECK(c.samples == 4375 && c.draws == c.samples + c.rejections && c.rejections > 0);
  CHECK(c.discarded > 0 && c.discarded < c.draws);
  shs_sampler_release(sampler);
  shs_density_release(density);
  shs_sequence_set_release(set);
}

/* Directions on the sphere from a fixed sequence, some of them off unit length by up to 1e-7
 * (which both pdf entries rescale). */
static void Directions(size_t n, double* x, double* y, double* z) {
  uint64_t state = 0x9e3779b97f4a7c15u;
  for (size_t k = 0; k < n; ++k) {
    state = state * 6364136223846793005u + 1442695040888963407u;
    const double u = (double)(state >> 11) * 0x1p-53;
    state = state * 6364136223846793005u + 1442695040888963407u;
    const double v = (double)(state >> 11) * 0x1p-53;
    const double c = 2 * u - 1, s = sqrt(1 - c * c), scale = k % 3 == 0 ? 1 + 1e-7 : 1;
    x[k] = scale * s * cos(2 * kPi * v), y[k] = scale * s * sin(2 * kPi * v), z[k] = scale * c;
  }
}

/* shs_density_pdf_batch against shs_density_pdf, which sums each direction in an order of its
   own: equal to rounding, 1e-12 of the largest pdf. */
static int SameBatchPdf(const shs_density* density) {
  enum { kCount = 1237 }; /* several batches and a partial one */
  static double x[kCount], y[kCount], z[kCount], one[kCount], batch[kCount];
  Directions(kCount, x, y, z);
  for (size_t k = 0; k < kCount; ++k) one[k] = -1, batch[k] = -2;
  if (shs_density_pdf(density, kCount, x, y, z, one) != SHS_OK ||
      shs_density_pdf_batch(density, kCount, x, y, z, batch) != SHS_OK) {
    return 0;
  }
  double largest = 0;
  for (size_t k = 0; k < kCount; ++k) largest = batch[k] > largest ? batch[k] : largest;
  for (size_t k = 0; k < kCount; ++k) {
    if (!(fabs(one[k] - batch[k]) <= 1e-12 * largest)) return 0;
  }
  return largest > 0;
}

/* The batch pdf over both domains, mixture and exact, lobes and kernels; its errors. */
static void BatchPdf(void) {
  double coeffs[25] = {1, 0.3, -0.2, 0.4, 0.1, 0, -0.3, 0.2, 0.1, 0.05, -0.1, 0.2};
  shs_bake_options options = shs_bake_options_default();
  options.degree = 4;
  options.candidates = 1 << 10;
  shs_sequence_set *sphere = NULL, *hemisphere = NULL;
  CHECK(shs_sequence_set_bake_with_kernel(&options, 1 << 12, &sphere) == SHS_OK);
  options.domain = SHS_DOMAIN_HEMISPHERE;
  CHECK(shs_sequence_set_bake(&options, &hemisphere) == SHS_OK);
  for (int mode = SHS_MODE_MIXTURE; mode <= SHS_MODE_EXACT; ++mode) {
    for (int proposal = SHS_PROPOSAL_LOBES; proposal <= SHS_PROPOSAL_KERNELS; ++proposal) {
      shs_density* density = NULL;
      CHECK(shs_density_create_with_proposal(sphere, coeffs, 25, (shs_mode)mode, 0,
                                             (shs_proposal)proposal, 1, &density) == SHS_OK);
      CHECK(SameBatchPdf(density));
      shs_density_release(density);
    }
    shs_density* density = NULL;
    CHECK(shs_density_create(hemisphere, coeffs, 25, (shs_mode)mode, 0, &density) == SHS_OK);
    CHECK(SameBatchPdf(density));
    shs_density_release(density);
  }

  shs_density* density = NULL;
  CHECK(shs_density_create(sphere, coeffs, 25, SHS_MODE_EXACT, 0, &density) == SHS_OK);
  double x[3] = {0, 1, 0}, y[3] = {0, 0, 1}, z[3] = {1, 0, 0}, pdf[3];
  CHECK(shs_density_pdf_batch(density, 0, NULL, NULL, NULL, NULL) == SHS_OK);
  CHECK(shs_density_pdf_batch(NULL, 3, x, y, z, pdf) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "shs_density_pdf_batch: density is NULL") != NULL);
  CHECK(shs_density_pdf_batch(density, 3, x, NULL, z, pdf) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(shs_density_pdf_batch(density, 3, x, y, z, NULL) == SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "an array is NULL") != NULL);
  const double bad[3] = {1.001, NAN, INFINITY};
  for (int k = 0; k < 3; ++k) {
    z[2] = bad[k];
    CHECK(shs_density_pdf_batch(density, 3, x, y, z, pdf) == SHS_ERROR_INVALID_ARGUMENT);
    CHECK(strstr(shs_last_error(), "direction 2 (") != NULL);
    CHECK(strstr(shs_last_error(), "is not of unit length") != NULL);
    CHECK(shs_density_pdf(density, 3, x, y, z, pdf) == SHS_ERROR_INVALID_ARGUMENT);
  }
  shs_density_release(density);
  CHECK(shs_density_create(sphere, coeffs, 25, SHS_MODE_PAPER, 0, &density) == SHS_OK);
  z[2] = 0;
  CHECK(shs_density_pdf_batch(density, 3, x, y, z, pdf) == SHS_ERROR_UNSUPPORTED);
  CHECK(strstr(shs_last_error(), "shs_density_pdf_batch: the paper's pdf") != NULL);
  z[2] = 2;
  CHECK(shs_density_pdf_batch(density, 3, x, y, z, pdf) == SHS_ERROR_INVALID_ARGUMENT);
  shs_density_release(density);
  shs_sequence_set_release(hemisphere);
  shs_sequence_set_release(sphere);
}

/* Save, load, a damaged copy refused; a lobe run dry under the fail policy. */
static void Files(const char* directory) {
  char path[1024], damaged[1024];
  snprintf(path, sizeof path, "%s/c_api_test.shseq", directory);
  snprintf(damaged, sizeof damaged, "%s/c_api_test_damaged.shseq", directory);
  shs_sequence_set* set = Bake(1, 64);
  CHECK(shs_sequence_set_save(set, path) == SHS_OK);
  shs_sequence_set* loaded = NULL;
  CHECK(shs_sequence_set_load(path, &loaded) == SHS_OK);
  shs_domain domain = SHS_DOMAIN_HEMISPHERE;
  int degree = -1;
  uint64_t stored = 0, stored_loaded = 0;
  CHECK(shs_sequence_set_info(set, &domain, &degree, &stored) == SHS_OK);
  CHECK(shs_sequence_set_info(loaded, NULL, NULL, &stored_loaded) == SHS_OK);
  CHECK(domain == SHS_DOMAIN_SPHERE && degree == 1 && stored > 0 && stored == stored_loaded);

  FILE* in = fopen(path, "rb");
  CHECK(in != NULL);
  static unsigned char bytes[1 << 20];
  const size_t size = in ? fread(bytes, 1, sizeof bytes, in) : 0;
  if (in) fclose(in);
  CHECK(size > 100);
  bytes[size / 2] ^= 0x10;
  FILE* out = fopen(damaged, "wb");
  CHECK(out != NULL);
  if (out) {
    fwrite(bytes, 1, size, out);
    fclose(out);
  }
  shs_sequence_set* bad = (shs_sequence_set*)set;
  CHECK(shs_sequence_set_load(damaged, &bad) == SHS_ERROR_CORRUPT);
  CHECK(bad == NULL);
  CHECK(strstr(shs_last_error(), "c_api_test_damaged") != NULL);
  remove(damaged);

  /* 64 candidates per lobe hold a few samples: the fail policy reports the lobe. */
  const double coeffs[4] = {1, 0, 0, 0};
  shs_density* density = NULL;
  CHECK(shs_density_create(loaded, coeffs, 4, SHS_MODE_MIXTURE, 0, &density) == SHS_OK);
  shs_sampler_options options = shs_sampler_options_default();
  options.exhaustion = SHS_EXHAUSTION_FAIL;
  shs_sampler* sampler = NULL;
  CHECK(shs_sampler_create(loaded, 1, &options, &sampler) == SHS_OK);
  static shs_sample samples[1000];
  CHECK(shs_sampler_sample(sampler, density, 1000, samples) == SHS_ERROR_EXHAUSTED);
  options.max_draws_per_sample = 0;
  shs_sampler* refused = NULL;
  CHECK(shs_sampler_create(loaded, 1, &options, &refused) == SHS_ERROR_INVALID_ARGUMENT);
  shs_sampler_release(sampler);
  shs_density_release(density);
  shs_sequence_set_release(loaded);
  shs_sequence_set_release(set);
  remove(path);
}

/* 256 samples of stream 5, each with a positive pdf that shs_density_pdf agrees with. */
static int PdfsMatch(const shs_sequence_set* set, const shs_density* density) {
  shs_sampler* sampler = NULL;
  CHECK(shs_sampler_create(set, 5, NULL, &sampler) == SHS_OK);
  enum { kCount = 256 };
  shs_sample_d samples[kCount];
  CHECK(shs_sampler_sample_d(sampler, density, kCount, samples) == SHS_OK);
  int matches = 0;
  for (int k = 0; k < kCount; ++k) {
    double pdf = -1;
    CHECK(shs_density_pdf(density, 1, &samples[k].x, &samples[k].y, &samples[k].z, &pdf) == SHS_OK);
    matches += samples[k].pdf > 0 && fabs(pdf - samples[k].pdf) <= 1e-9 * pdf;
  }
  shs_sampler_release(sampler);
  return matches == kCount;
}

/* The tent through both entries (SHS_PROPOSAL_TENT was once refused as "not 0, 1 or 2"): its
 * samples' pdfs are shs_density_pdf's at their directions; the options' caller cost turns
 * SHS_PROPOSAL_AUTO from the lobes to the tent for one sample; bad options are refused by name. */
static void TentAndOptions(void) {
  shs_sequence_set* set = Bake(4, 1 << 12);
  double coeffs[25] = {0};
  coeffs[0] = 1, coeffs[2] = 0.5, coeffs[6] = -0.3;
  shs_density* density = NULL;
  CHECK(shs_density_create_with_proposal(set, coeffs, 25, SHS_MODE_MIXTURE, 0, SHS_PROPOSAL_TENT,
                                         64, &density) == SHS_OK);
  shs_proposal proposal = SHS_PROPOSAL_LOBES;
  CHECK(shs_density_proposal(density, &proposal) == SHS_OK && proposal == SHS_PROPOSAL_TENT);
  CHECK(PdfsMatch(set, density));
  shs_density_release(density);

  shs_density_options options = shs_density_options_default();
  CHECK(options.mode == SHS_MODE_MIXTURE && options.proposal == SHS_PROPOSAL_LOBES);
  CHECK(options.expected_samples == 256 && options.tent_rings == 0 && options.caller_ns == 0);
  options.proposal = SHS_PROPOSAL_AUTO;
  options.expected_samples = 1;
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) == SHS_OK);
  CHECK(shs_density_proposal(density, &proposal) == SHS_OK && proposal == SHS_PROPOSAL_LOBES);
  shs_density_release(density);
  options.caller_ns = 1e7; /* a sample that costs 10 ms to use wants the lower variance */
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) == SHS_OK);
  CHECK(shs_density_proposal(density, &proposal) == SHS_OK && proposal == SHS_PROPOSAL_TENT);
  shs_density_release(density);
  options.caller_ns = -1;
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "caller cost") != NULL && density == NULL);
  options.caller_ns = 0;
  options.proposal = SHS_PROPOSAL_TENT;
  options.tent_rings = 1;
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "tent_rings 1") != NULL && density == NULL);
  options.tent_rings = 16;
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) == SHS_OK);
  shs_density_release(density);
  CHECK(shs_density_create_with_options(set, coeffs, 25, NULL, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "options is NULL") != NULL && density == NULL);
  shs_sequence_set_release(set);
}

/* SHS_PROPOSAL_BOUND in exact mode: its samples' pdfs are f+ / Z+ as shs_density_pdf says, its
 * ring count is bound_rings, and mixture mode or a ring count below ceil(pi L) is refused. */
static void Bound(void) {
  shs_sequence_set* set = Bake(4, 1 << 12);
  double coeffs[25] = {0};
  coeffs[0] = 1, coeffs[2] = 0.5, coeffs[6] = -0.3;
  shs_density_options options = shs_density_options_default();
  CHECK(options.bound_rings == 0);
  options.mode = SHS_MODE_EXACT;
  options.proposal = SHS_PROPOSAL_BOUND;
  options.bound_rings = 30;
  shs_density* density = NULL;
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) == SHS_OK);
  shs_proposal proposal = SHS_PROPOSAL_LOBES;
  CHECK(shs_density_proposal(density, &proposal) == SHS_OK && proposal == SHS_PROPOSAL_BOUND);
  CHECK(PdfsMatch(set, density));
  shs_density_release(density);
  options.bound_rings = 12;
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) ==
        SHS_ERROR_INVALID_ARGUMENT);
  CHECK(strstr(shs_last_error(), "bound_rings 12") != NULL && density == NULL);
  options.bound_rings = 0;
  options.mode = SHS_MODE_MIXTURE;
  CHECK(shs_density_create_with_options(set, coeffs, 25, &options, &density) ==
        SHS_ERROR_UNSUPPORTED);
  CHECK(strstr(shs_last_error(), "exact-mode") != NULL && density == NULL);
  shs_sequence_set_release(set);
}

int main(int argc, char** argv) {
  Errors();
  Distribution();
  Kernels();
  TentAndOptions();
  Bound();
  Layouts();
  Streams();
  References();
  Counters();
  BatchPdf();
  Files(argc > 1 ? argv[1] : ".");
  if (failures)
    fprintf(stderr, "c_api_test: %d checks failed\n", failures);
  else
    printf("c_api_test: all checks passed\n");
  return failures ? 1 : 0;
}
