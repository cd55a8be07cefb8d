// The 1-D Legendre moments behind shs/lobes.h, exposed for tests.
#pragma once

namespace shs::detail {

// Of Pbar_l^m(x) (4 pi normalization, as in legendre.h) over x in [-1, 1].
struct LegendreMoments {
  double positive_integral = 0;  // integral of max(Pbar, 0) dx
  double negative_integral = 0;  // integral of max(-Pbar, 0) dx
  double positive_max = 0;       // max of max(Pbar, 0), unpadded
  double negative_max = 0;       // max of max(-Pbar, 0), unpadded
  int roots = 0;                 // sign changes found in (-1, 1); l - m when all went well
};

LegendreMoments ComputeLegendreMoments(int l, int m, int quadrature_points);

}  // namespace shs::detail
