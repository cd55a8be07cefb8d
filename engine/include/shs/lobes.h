// Signed lobes of the basis functions: Y_i = Y_i+ - Y_i-, Y+ = max(Y, 0), Y- = max(-Y, 0).
// The sampler draws from each lobe by rejection against a bound and weights lobes by mass
// (engine/DESIGN.md section 3), so both must be true numbers, not estimates.
#pragma once

#include <cstdint>
#include <vector>

#include "shs/basis.h"
#include "shs/export.h"

namespace shs {

enum class Sign : uint8_t { kPositive = 0, kNegative = 1 };

// Mass M = integral of the lobe over the domain (steradians), and bound B >= max of the lobe.
//
// How they are computed: every lobe reduces to a 1-D integral or maximum of the normalized
// associated Legendre function over [-1, 1] (the azimuthal factor integrates to 2 per sign,
// or 2 pi for m = 0). The l - m roots are bracketed on a grid in theta eight times finer than
// their spacing and refined to 1e-15; between consecutive roots the integrand keeps its sign
// and is analytic, so a 24-point Gauss-Legendre rule per interval gives masses to better than
// kLobeMassTolerance (tested against 48 points, closed forms and 2-D brute force). Each
// interval's single extremum is refined by golden-section search; the largest is padded by
// kLobeBoundPadding, relative, far above its error (~1e-15), so a bound is never below the
// true maximum of the exact function. Evaluators that round (float) may exceed it by their
// own error and must compare in double or pad further.
struct SHS_API LobeMoments {
  double mass[2] = {0, 0};
  double bound[2] = {0, 0};

  double Mass(Sign sign) const { return mass[static_cast<int>(sign)]; }
  double Bound(Sign sign) const { return bound[static_cast<int>(sign)]; }
};

inline constexpr int kMaxLobeDegree = 256;
inline constexpr double kLobeMassTolerance = 1e-12;
inline constexpr double kLobeBoundPadding = 1e-9;

// Moments of Y_l^m (or H_l^m). Computed once per process, in parallel with oneTBB for all
// missing bands up to l, and cached; thread-safe. Cost grows like l^4 (about 0.1 s for all
// lobes to degree 64 on one core). A lobe that does not exist (the negative lobe of Y_0^0)
// has mass and bound 0.
SHS_API LobeMoments GetLobeMoments(Domain domain, int l, int m);

// All (degree+1)^2 basis functions, index i = l(l+1) + m.
SHS_API std::vector<LobeMoments> GetLobeMoments(Domain domain, int degree);

}  // namespace shs
