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

// The same with a reach per side (a tilted light's occlusion travels further one way than the
// other, and not at all where a side's reach is 0): from tile Q to tile P, the occlusion needs
// at least the larger of the two axes' pixel gaps over that side's reach, in intervals.
TEST(TileWindows, PerSideConservativeAgainstBruteForce) {
    std::mt19937 rng(11);
    int asymmetric = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const int tilesX = 1 + static_cast<int>(rng() % 11),
                  tilesY = 1 + static_cast<int>(rng() % 8);
        const int tileW = 16, tileH = 8;
        TapReach reach{};
        for (int* side : {&reach.right, &reach.left, &reach.down, &reach.up})
            *side = static_cast<int>(rng() % 5);  // 0 … 4
        asymmetric += reach.right != reach.left || reach.down != reach.up;
        std::vector<IntervalRange> activity(static_cast<std::size_t>(tilesX) * tilesY);
        for (auto& a : activity) {
            if (rng() % 3 == 0) {
                a = {1, 0};
            } else {
                a.first = static_cast<int>(rng() % 40);
                a.last = a.first + static_cast<int>(rng() % 30);
            }
        }
        const auto windows = tileOcclusionWindows(activity, tilesX, tilesY, tileW, tileH, reach);
        // Intervals for occlusion to move by `gap` pixels (> 0) on a side of reach r.
        auto along = [](int gap, int r) { return gap == 0 ? 0.0 : r == 0 ? 1e9 : double(gap) / r; };
        for (int ty = 0; ty < tilesY; ++ty)
            for (int tx = 0; tx < tilesX; ++tx) {
                double earliest = 1e18, latest = -1e18;
                bool anyActive = false;
                for (int uy = 0; uy < tilesY; ++uy)
                    for (int ux = 0; ux < tilesX; ++ux) {
                        const IntervalRange& a =
                            activity[static_cast<std::size_t>(uy) * tilesX + ux];
                        if (a.first > a.last) continue;
                        anyActive = true;
                        const int gapX = ux == tx ? 0 : (std::abs(ux - tx) - 1) * tileW + 1;
                        const int gapY = uy == ty ? 0 : (std::abs(uy - ty) - 1) * tileH + 1;
                        // From Q = (ux, uy) to P = (tx, ty), and from P to Q.
                        const double toP = std::max(along(gapX, tx > ux ? reach.right : reach.left),
                                                    along(gapY, ty > uy ? reach.down : reach.up));
                        const double fromP =
                            std::max(along(gapX, ux > tx ? reach.right : reach.left),
                                     along(gapY, uy > ty ? reach.down : reach.up));
                        earliest = std::min(earliest, a.first + toP);
                        latest = std::max(latest, a.last - fromP);
                    }
                const IntervalRange w = windows[static_cast<std::size_t>(ty) * tilesX + tx];
                const IntervalRange& own = activity[static_cast<std::size_t>(ty) * tilesX + tx];
                if (earliest < 1e8) {
                    ASSERT_LE(w.first, std::floor(earliest)) << "tile " << tx << "," << ty;
                }
                if (latest > -1e8) {
                    ASSERT_GE(w.last, std::ceil(latest)) << "tile " << tx << "," << ty;
                }
                if (own.first <= own.last) {
                    ASSERT_LE(w.first, own.first);
                    ASSERT_GE(w.last, own.last);
                }
                if (!anyActive) {
                    ASSERT_GT(w.first, w.last) << "a tile with no active tile anywhere never opens";
                }
            }
    }
    EXPECT_GT(asymmetric, 40);
}

// The metric itself: the chessboard metric for equal sides, the cheaper axis on a diagonal, and
// no move where a side's reach is 0.
TEST(TileWindows, OcclusionMetricPerSide) {
    const OcclusionMetric square = occlusionMetric(TapReach::symmetric(3));
    EXPECT_EQ(square.unit, 3);
    for (int my = 0; my < 3; ++my)
        for (int mx = 0; mx < 3; ++mx) EXPECT_EQ(square.move[my][mx], mx == 1 && my == 1 ? 0 : 1);
    const OcclusionMetric tilted = occlusionMetric({4, 1, 3, 0});  // right, left, down, up
    EXPECT_EQ(tilted.unit, 12);
    EXPECT_EQ(tilted.move[1][2], 3);                 // right
    EXPECT_EQ(tilted.move[1][0], 12);                // left
    EXPECT_EQ(tilted.move[2][1], 4);                 // down
    EXPECT_EQ(tilted.move[0][1], kNoOcclusionMove);  // up
    EXPECT_EQ(tilted.move[2][2], 3);                 // down-right: the right move's
    EXPECT_EQ(tilted.move[2][0], 4);                 // down-left: the down move's
    EXPECT_EQ(tilted.move[0][0], kNoOcclusionMove);  // up-left: up has none
    // A grid transform: from one source, the occlusion reaches 4 pixels right per interval,
    // 3 down and never up; the gauge exactly.
    std::vector<int64_t> v(9 * 5, int64_t{1} << 40);
    v[2 * 9 + 4] = 0;  // (4, 2)
    occlusionDistanceTransform(v, 9, 5, tilted, true);
    EXPECT_EQ(v[2 * 9 + 8], 12);  // 4 pixels right: 4 · 3 = one interval
    EXPECT_EQ(v[2 * 9 + 0], 48);  // 4 pixels left: 4 intervals
    EXPECT_EQ(v[4 * 9 + 4], 8);   // 2 down: 2 · 4
    EXPECT_EQ(v[4 * 9 + 6], 8);   // 2 right and 2 down: max(2 · 3, 2 · 4)
    EXPECT_EQ(v[3 * 9 + 8], 12);  // 4 right and 1 down: max(12, 4)
    EXPECT_EQ(v[4 * 9 + 1], 36);  // 3 left and 2 down: max(36, 8)
    // Against the gauge itself on every pixel.
    for (int y = 0; y < 5; ++y)
        for (int x = 0; x < 9; ++x) {
            const int dx = x - 4, dy = y - 2;
            if (dy < 0) continue;
            const int64_t gauge = std::max<int64_t>(dx > 0 ? 3 * dx : -12 * dx, 4 * dy);
            EXPECT_EQ(v[y * 9 + x], gauge) << x << "," << y;
        }
    for (int x = 0; x < 9; ++x)
        for (int y = 0; y < 2; ++y) EXPECT_GE(v[y * 9 + x], int64_t{1} << 39) << x << "," << y;
    // The maximum (the `needed` half): p's entry is read where the occlusion moves from p.
    std::vector<int64_t> last(9 * 5, -(int64_t{1} << 40));
    last[2 * 9 + 4] = 100;
    occlusionDistanceTransform(last, 9, 5, tilted, false);
    EXPECT_EQ(last[2 * 9 + 0], 100 - 12);  // 4 left of the reader: a move right by 4 reaches it
    EXPECT_EQ(last[2 * 9 + 8], 100 - 48);  // 4 right: a move left by 4
    for (int x = 0; x < 9; ++x)
        EXPECT_LE(last[4 * 9 + x], -(int64_t{1} << 39)) << "below the reader: up never reaches it";
}
