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

BakeOptions PlanTilePools(const LobeProduct& product, int degree, int size, int tile,
                          double draws_per_pixel) {
  const std::vector<LobeMoments> moments = GetLobeMoments(Domain::kSphere, degree);
  const int tiles_x = (size + tile - 1) / tile;
  std::vector<std::vector<double>> draws(static_cast<size_t>(tiles_x) * tiles_x,
                                         std::vector<double>(2 * moments.size(), 0.0));
  std::vector<double> c(product.count()), kernel(product.count()), tent(draws.size(), 0.0);
  for (int py = 0; py < size; ++py) {
    for (int px = 0; px < size; ++px) {
      const std::optional<Vector3d> n = Normal(px, py, size);
      if (!n) continue;
      product.Coefficients(*n, kernel, c);
      std::vector<double>& d = draws[static_cast<size_t>(py / tile) * tiles_x + px / tile];
      AddDraws(c, draws_per_pixel, moments, d);
      tent[static_cast<size_t>(py / tile) * tiles_x + px / tile] += draws_per_pixel;
    }
  }
  // The tent draws every sample from Y_0^0+ (slot 0); the methods render one after another
  // from the start of the stream, so the slot holds the larger need, not the sum.
  for (size_t t = 0; t < draws.size(); ++t) draws[t][0] = std::max(draws[t][0], tent[t]);
  return TilePools(degree, draws, 1.25, 64);
}

}  // namespace shs::render
