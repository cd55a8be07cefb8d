// Pools for a renderer whose tiles take partitions of one stream (shs/sampler.h): tile t of T
// draws only from its own floor(S / T) stored samples of each lobe, so a lobe's pool must hold
// T times what its busiest tile draws of it, not the tiles' sum. Tiles see different parts of
// the sky (a tile that faces the sun draws the sun's lobes most), so the two differ.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "render/scene.h"
#include "shs/basis.h"
#include "shs/lobes.h"
#include "shs/sequence.h"

namespace shs::render {

// Adds to draws[2 i + sign] the draws that `samples` draws of the signed-lobe proposal of `c`
// give lobe (i, sign) on average: samples |c_i| M_i,sign / W.
void AddDraws(std::span<const double> c, double samples, const std::vector<LobeMoments>& moments,
              std::vector<double>& draws);

// What to bake for tiles whose expected draws per lobe slot are draws[t]: every lobe drawn at
// all gets `margin` T max_t draws[t][slot] stored samples (at least `least` T), its candidates
// those over its acceptance M / (B 4 pi).
BakeOptions TilePools(int degree, const std::vector<std::vector<double>>& draws, double margin,
                      uint64_t least);

// TilePools for a size x size image in tiles of `tile` x `tile` pixels, each pixel drawing
// `draws_per_pixel` from its product vector, by its signed lobes or by the tent (all from
// Y_0^0+): margin 1.25, at least 64 samples a tile.
BakeOptions PlanTilePools(const LobeProduct& product, int degree, int size, int tile,
                          double draws_per_pixel);

}  // namespace shs::render
