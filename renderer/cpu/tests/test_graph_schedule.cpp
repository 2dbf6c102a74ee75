// The CUDA renderer's product schedule, the graph of interval kernels, replayed on the host with
// the CPU renderer's sampling: the set-up's tile activity, the tiles' occlusion windows, then each
// interval over 16×8 tiles with ping-pong buffers, a whole tile skipping the intervals its window
// allows (and so leaving its buffer entries unwritten, as on the device). It must give the CPU
// renderer's image bit for bit; on the GPU, gpu_parity checks the device against the CPU within
// the hardware's trilinear-weight tolerance. A replay with its windows narrowed, the kind of
// off-by-one a schedule can have, must not.
#include <gtest/gtest.h>

#include <algorithm>

#include "SceneBuilders.h"
#include "ScheduleReplay.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

struct GraphReplay {
    Image image;
    int tileIntervalsRun = 0, tileIntervalsSkipped = 0;
};

// How the replay's tiles skip intervals: by the product's windows (a reach per side), by the
// symmetric windows of the largest reach, or not at all (every tile in every interval: the
// definition, which no window may change).
enum class Windows { PerSide, Symmetric, None };

// `narrowBy` > 0 shrinks every occlusion window by that many intervals at both ends: a deliberate
// bug, for the sharpness test.
GraphReplay replayGraph(const Scene& scene, int width, int height, bool raySummaries,
                        int narrowBy = 0, Windows kind = Windows::PerSide) {
    const PreparedFrame prepared = prepareFrame(scene, width, height);
    const FrameConstants& f = prepared.constants;
    const HostRayOps ops = hostRayOps(scene, prepared, raySummaries);
    constexpr int tileX = IntervalTiling::tileX, tileY = IntervalTiling::tileY;
    const int tilesX = (width + tileX - 1) / tileX, tilesY = (height + tileY - 1) / tileY;
    const auto activity = tileActivityOnHost(f, tileX, tileY);
    auto windows =
        kind == Windows::Symmetric
            ? tileOcclusionWindows(activity, tilesX, tilesY, tileX, tileY, tapReachPixels(f))
            : tileOcclusionWindows(activity, tilesX, tilesY, tileX, tileY, tapReachPerSide(f));
    for (IntervalRange& w : windows) {
        w.first += narrowBy, w.last -= narrowBy;
        if (kind == Windows::None) w = {0, f.intervals};
    }
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    std::vector<float> a(pixels, 1.0f), b(pixels, 1.0f);  // the set-up kernel fills both with 1
    std::vector<Float4> accumulators(pixels, Float4{0.0f, 0.0f, 0.0f, 0.0f});
    GraphReplay out;
    for (int m = 0; m < f.intervals; ++m) {
        const std::vector<float>& current = m % 2 == 0 ? a : b;
        std::vector<float>& next = m % 2 == 0 ? b : a;
        for (int ty = 0; ty < tilesY; ++ty)
            for (int tx = 0; tx < tilesX; ++tx) {
                if (intervalSkips(windows[static_cast<std::size_t>(ty) * tilesX + tx], m)) {
                    ++out.tileIntervalsSkipped;
                    continue;
                }
                ++out.tileIntervalsRun;
                for (int y = ty * tileY; y < std::min((ty + 1) * tileY, height); ++y)
                    for (int x = tx * tileX; x < std::min((tx + 1) * tileX, width); ++x) {
                        const std::size_t i = static_cast<std::size_t>(y) * width + x;
                        next[i] = occlusionIntervalPixel(
                            f, ops, m, x, y, ImageBuffer{current.data(), width}, &accumulators[i]);
                    }
            }
    }
    out.image = imageOf(accumulators, width, height);
    return out;
}

}  // namespace

TEST(GraphSchedule, ReplayGivesTheCpuImageBitForBit) {
    OcclusionFixture fx;
    int skippedSomewhere = 0, reachAboveOne = 0;
    for (const ReplayView& c : kReplayViews) {
        applyView(fx, c);
        const int width = 131, height = 97;  // not multiples of 16 × 8: clipped edge tiles
        const Image reference = cpuImage(fx.scene, width, height);
        reachAboveOne += tapReachPixels(prepareFrame(fx.scene, width, height).constants) > 1;
        for (bool summaries : {true, false}) {
            const GraphReplay replay = replayGraph(fx.scene, width, height, summaries);
            EXPECT_EQ(differingPixels(replay.image, reference), 0u)
                << "view az " << c.azimuth << " el " << c.elevation << " db " << c.interval
                << (summaries ? "" : ", no ray summaries");
            ASSERT_GT(replay.tileIntervalsRun, 0);
            skippedSomewhere += replay.tileIntervalsSkipped > 0;
        }
    }
    // The cases exercise what they are meant to: skipped tiles and taps wider than a pixel.
    EXPECT_GT(skippedSomewhere, 0);
    EXPECT_GT(reachAboveOne, 0);
}

// The windows with a reach per side skip only what changes nothing: on every view, the CPU
// renderer's image (its per-pixel windows) and the graph's (its tiles' windows) are those of the
// replay that runs every tile in every interval, bit for bit; and under the tilted light they
// skip more than the symmetric windows do.
TEST(GraphSchedule, WindowsPerSideChangeNothing) {
    OcclusionFixture fx;
    int tiltedViews = 0;
    for (const ReplayView& c : kReplayViews) {
        applyView(fx, c);
        const int width = 131, height = 97;
        const GraphReplay everything = replayGraph(fx.scene, width, height, true, 0, Windows::None);
        EXPECT_EQ(differingPixels(cpuImage(fx.scene, width, height), everything.image), 0u)
            << "CPU, view az " << c.azimuth << " el " << c.elevation << " db " << c.interval;
        const GraphReplay perSide = replayGraph(fx.scene, width, height, true);
        EXPECT_EQ(differingPixels(perSide.image, everything.image), 0u)
            << "graph, view az " << c.azimuth << " el " << c.elevation << " db " << c.interval;
        const GraphReplay symmetric =
            replayGraph(fx.scene, width, height, true, 0, Windows::Symmetric);
        EXPECT_GE(perSide.tileIntervalsSkipped, symmetric.tileIntervalsSkipped);
        if (c.tilted) {
            ++tiltedViews;
            const TapReach r = tapReachPerSide(prepareFrame(fx.scene, width, height).constants);
            EXPECT_LT(std::min({r.right, r.left, r.down, r.up}),
                      std::max({r.right, r.left, r.down, r.up}));
            EXPECT_GT(perSide.tileIntervalsSkipped, symmetric.tileIntervalsSkipped)
                << "view az " << c.azimuth << " db " << c.interval;
        }
    }
    EXPECT_GE(tiltedViews, 2);
}

TEST(GraphSchedule, ReplayComparisonIsSharp) {
    OcclusionFixture fx;
    fx.view(30, 20, false);
    fx.scene.params.occlusionInterval = 1;
    const int width = 96, height = 72;
    const Image reference = cpuImage(fx.scene, width, height);
    EXPECT_EQ(differingPixels(replayGraph(fx.scene, width, height, true).image, reference), 0u);
    // Windows two intervals too narrow at both ends (the windows are conservative by about one
    // interval, so one is absorbed) skip updates that tiles needed: about 400 of the 6912 pixels
    // differ here.
    const GraphReplay narrow = replayGraph(fx.scene, width, height, true, 2);
    EXPECT_GT(differingPixels(narrow.image, reference), 100u);
}
