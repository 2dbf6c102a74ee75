// The CUDA backend's per-tile occlusion windows must be conservative: never later than the first
// interval any pixel of the tile can see occlusion, never earlier than the last it is read.
#include <gtest/gtest.h>

#include <random>

#include "penumbra/render/Frame.h"

using namespace penumbra::render;

TEST(TileWindows, ConservativeAgainstBruteForce) {
    std::mt19937 rng(5);
    for (int trial = 0; trial < 40; ++trial) {  // single rows and columns of tiles too
        const int tilesX = 1 + static_cast<int>(rng() % 11),
                  tilesY = 1 + static_cast<int>(rng() % 8);
        const int tileW = 16, tileH = 8, reach = 1 + static_cast<int>(rng() % 3);
        std::vector<IntervalRange> activity(static_cast<std::size_t>(tilesX) * tilesY);
        // Half the trials sparse, so that windows come from tiles several tiles away.
        const unsigned idleOneIn = trial % 2 ? 3 : 1;
        for (auto& a : activity) {
            if (idleOneIn == 1 ? rng() % 6 != 0 : rng() % idleOneIn == 0) {
                a = {1, 0};  // never active
            } else {
                a.first = static_cast<int>(rng() % 40);
                a.last = a.first + static_cast<int>(rng() % 30);
            }
        }
        const auto windows = tileOcclusionWindows(activity, tilesX, tilesY, tileW, tileH, reach);
        for (int ty = 0; ty < tilesY; ++ty)
            for (int tx = 0; tx < tilesX; ++tx) {
                // Brute force over pixel distances between the tiles' rectangles.
                double earliest = 1e18, latest = -1e18;
                for (int uy = 0; uy < tilesY; ++uy)
                    for (int ux = 0; ux < tilesX; ++ux) {
                        const IntervalRange& a =
                            activity[static_cast<std::size_t>(uy) * tilesX + ux];
                        if (a.first > a.last) continue;
                        const int dx = ux == tx ? 0 : (std::abs(ux - tx) - 1) * tileW + 1;
                        const int dy = uy == ty ? 0 : (std::abs(uy - ty) - 1) * tileH + 1;
                        const int d = std::max(dx, dy);
                        earliest = std::min(earliest, a.first + static_cast<double>(d) / reach);
                        latest = std::max(latest, a.last - static_cast<double>(d) / reach);
                    }
                const IntervalRange w = windows[static_cast<std::size_t>(ty) * tilesX + tx];
                if (earliest < 1e17) {
                    ASSERT_LE(w.first, std::floor(earliest)) << "tile " << tx << "," << ty;
                    ASSERT_GE(w.last, std::ceil(latest) - 0) << "tile " << tx << "," << ty;
                    // And not vacuous: within one interval of the bound for an active tile itself.
                    const IntervalRange& own = activity[static_cast<std::size_t>(ty) * tilesX + tx];
                    if (own.first <= own.last) {
                        ASSERT_LE(w.first, own.first);
                        ASSERT_GE(w.last, own.last);
                    }
                } else {
                    ASSERT_GT(w.first, w.last) << "a tile with no active tile anywhere never opens";
                }
            }
    }
}
