#include "tile_pools.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace shs::render {

void AddDraws(std::span<const double> c, double samples, const std::vector<LobeMoments>& moments,
              std::vector<double>& draws) {
  double total = 0;
  for (size_t i = 0; i < c.size(); ++i) {
    total += std::fabs(c[i]) * moments[i].Mass(c[i] < 0 ? Sign::kNegative : Sign::kPositive);
  }
  if (!(total > 0)) return;
  for (size_t i = 0; i < c.size(); ++i) {
    if (c[i] == 0) continue;
    const Sign sign = c[i] < 0 ? Sign::kNegative : Sign::kPositive;
    draws[2 * i + static_cast<size_t>(sign)] +=
        samples * std::fabs(c[i]) * moments[i].Mass(sign) / total;
  }
}

BakeOptions TilePools(int degree, const std::vector<std::vector<double>>& draws, double margin,
                      uint64_t least) {
  const std::vector<LobeMoments> moments = GetLobeMoments(Domain::kSphere, degree);
  const double tiles = static_cast<double>(draws.size());
  BakeOptions bake;
  bake.domain = Domain::kSphere;
  bake.degree = degree;
  for (size_t slot = 0; slot < 2 * moments.size(); ++slot) {
    double busiest = 0;
    for (const std::vector<double>& tile : draws) busiest = std::max(busiest, tile[slot]);
    if (!(busiest > 0)) continue;
    const Sign sign = slot % 2 ? Sign::kNegative : Sign::kPositive;
    const LobeMoments& m = moments[slot / 2];
    const double samples = std::max(margin * tiles * busiest, static_cast<double>(least) * tiles);
    const double acceptance = m.Mass(sign) / (m.Bound(sign) * 4 * std::numbers::pi);
    bake.lobes.push_back({static_cast<int>(slot / 2), sign});
    bake.lobe_candidates.push_back(static_cast<uint64_t>(std::ceil(samples / acceptance)));
  }
  return bake;
}

}  // namespace shs::render
