/* The C API from C: bake, sample, release. */
#include <stdio.h>

#include "shs/shs.h"

int main(void) {
  shs_bake_options options = shs_bake_options_default();
  options.degree = 1;
  options.candidates = 1 << 12;
  shs_sequence_set* set = NULL;
  shs_density* density = NULL;
  shs_sampler* sampler = NULL;
  const double coeffs[4] = {1.0, 0.1, 0.3, -0.2};
  shs_sample samples[64];
  if (shs_sequence_set_bake(&options, &set) != SHS_OK ||
      shs_density_create(set, coeffs, 4, SHS_MODE_MIXTURE, 0, &density) != SHS_OK ||
      shs_sampler_create(set, 1, NULL, &sampler) != SHS_OK ||
      shs_sampler_sample(sampler, density, 64, samples) != SHS_OK) {
    fprintf(stderr, "consumer_c: %s\n", shs_last_error());
    return 1;
  }
  printf("consumer_c: first sample (%.3f, %.3f, %.3f) pdf %.4f\n", samples[0].x, samples[0].y,
         samples[0].z, samples[0].pdf);
  shs_sampler_release(sampler);
  shs_density_release(density);
  shs_sequence_set_release(set);
  return 0;
}
