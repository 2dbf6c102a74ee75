// The CUDA backend's batched schedule (OcclusionBatch.h), replayed on the host with the CPU
// renderer's sampling: tiles run several occlusion intervals each from a window of the buffer
// grown by their reach, skip the batches their occlusion windows allow, and must still give the
// CPU renderer's image bit for bit. On the GPU, gpu_parity checks the same against the graph
// scheme; here the schedule itself (margins, clipping at the image edge, skipping) is checked
// without a GPU.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "SceneBuilders.h"
#include "ScheduleReplay.h"
#include "VolumeSampler.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/OcclusionBatch.h"
#include "penumbra/render/SeismicScene.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

struct BatchPlan {
    int fineX = 8, fineY = 8;  // the set-up kernel's tiles, whose activity is coarsened
    int factorX = 3, factorY = 2;
    int maxMargin = 8, maxLevels = 8;
    bool skipping = true;
    bool quietBatches = true;  // batches with no sample in the grown tile may find all ones
    bool forgetBetweenBatches = false;  // a deliberate bug: every batch starts from B ≡ 1
    bool raySummaries = true;  // pixel-intervals outside the ray's activity skip its set-up
    int haloShortfall = 0;     // a deliberate bug: the halo this many pixels narrower per interval
    bool symmetric = false;    // the largest side's reach on every side (as before the per-side)
    bool swapSides = false;    // a deliberate bug: each side's reach on the opposite side
};

struct Replay {
    Image image;
    int batchesRun = 0, batchesSkipped = 0, batchesAllOnes = 0, levels = 0;
    double windowPixels = 0;   // the grown tiles' pixels over the batches run
    double tileIntervals = 0;  // and the intervals of those batches
};

// The device pipeline, serially: activity per fine tile, coarsened to the batch tiles, their
// occlusion windows, then the batches in order with ping-pong buffers.
Replay replayBatched(const Scene& scene, int width, int height, const BatchPlan& plan) {
    const PreparedFrame prepared = prepareFrame(scene, width, height);
    const FrameConstants& f = prepared.constants;
    const HostRayOps ops = hostRayOps(scene, prepared, plan.raySummaries);
    const int fineTilesX = (width + plan.fineX - 1) / plan.fineX,
              fineTilesY = (height + plan.fineY - 1) / plan.fineY;
    const auto activity = tileActivityOnHost(f, plan.fineX, plan.fineY);
    int tilesX = 0, tilesY = 0;
    const auto coarse = coarsenActivity(activity, fineTilesX, fineTilesY, plan.factorX,
                                        plan.factorY, tilesX, tilesY);
    const int tileWidth = plan.fineX * plan.factorX, tileHeight = plan.fineY * plan.factorY;
    const int reach = tapReachPixels(f);
    const auto windows =
        plan.symmetric ? tileOcclusionWindows(coarse, tilesX, tilesY, tileWidth, tileHeight, reach)
                       : tileOcclusionWindows(coarse, tilesX, tilesY, tileWidth, tileHeight,
                                              tapReachPerSide(f));
    // What the batches grow their tiles by, per side.
    const TapReach reachPerSide = plan.symmetric ? TapReach::symmetric(reach) : tapReachPerSide(f);
    TapReach sides = reachPerSide;
    if (plan.swapSides) sides = {sides.left, sides.right, sides.up, sides.down};
    for (int* side : {&sides.right, &sides.left, &sides.down, &sides.up})
        *side = std::max(0, *side - plan.haloShortfall);

    Replay out;
    out.levels = batchLevels(reachPerSide, plan.maxMargin, plan.maxLevels);
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    std::vector<float> a(pixels, 1.0f), b(pixels, 1.0f);
    std::vector<Float4> accumulators(pixels, Float4{0.0f, 0.0f, 0.0f, 0.0f});
    const int margin = out.levels * reach;
    const auto regionActivity =
        grownTileActivity(activity, fineTilesX, fineTilesY, plan.fineX, plan.fineY, tileWidth,
                          tileHeight, margin, width, height);
    // Scratch for the grown tile. A halo narrower than the reach (haloShortfall) reads up to
    // levels · shortfall pixels outside its window: padded before and after by as many rows, so
    // that the deliberate bug reads stale entries rather than outside the vectors.
    const std::size_t windowSize =
        static_cast<std::size_t>(std::min(tileWidth + 2 * margin, width)) *
        std::min(tileHeight + 2 * margin, height);
    const std::size_t pad =
        static_cast<std::size_t>(out.levels * plan.haloShortfall + 2) *
        (std::min(tileWidth + 2 * margin, width) + 2 * out.levels * plan.haloShortfall + 2);
    std::vector<float> paddedWindow0(windowSize + 2 * pad, 1.0f),
        paddedWindow1(windowSize + 2 * pad, 1.0f);
    float* window0 = paddedWindow0.data() + pad;
    float* window1 = paddedWindow1.data() + pad;
    const std::vector<float> ones(pixels, 1.0f);
    std::vector<Float4> tileAccumulators(static_cast<std::size_t>(tileWidth) * tileHeight);
    for (int batch = 0, m0 = 0; m0 < f.intervals; ++batch, m0 += out.levels) {
        const int count = std::min(out.levels, f.intervals - m0);
        const std::vector<float>& from =
            plan.forgetBetweenBatches ? ones : (batch % 2 == 0 ? a : b);
        std::vector<float>& to = batch % 2 == 0 ? b : a;
        for (int ty = 0; ty < tilesY; ++ty)
            for (int tx = 0; tx < tilesX; ++tx) {
                if (plan.skipping &&
                    batchSkips(windows[static_cast<std::size_t>(ty) * tilesX + tx], m0, count)) {
                    ++out.batchesSkipped;
                    continue;
                }
                ++out.batchesRun;
                const PixelRect tile{tx * tileWidth, ty * tileHeight,
                                     std::min((tx + 1) * tileWidth, width),
                                     std::min((ty + 1) * tileHeight, height)};
                const int w = rectWidth(tile);
                for (int i = 0; i < rectArea(tile); ++i)
                    tileAccumulators[static_cast<std::size_t>(i)] =
                        accumulators[static_cast<std::size_t>(tile.y0 + i / w) * width + tile.x0 +
                                     i % w];
                const bool quiet =
                    plan.quietBatches &&
                    batchQuiet(regionActivity[static_cast<std::size_t>(ty) * tilesX + tx], m0,
                               count);
                out.windowPixels += rectArea(growByReads(tile, sides, count, width, height));
                out.tileIntervals += count;
                out.batchesAllOnes += !occlusionBatch(f, SerialTeam{}, ops, tile, m0, count, sides,
                                                      reach, quiet, from.data(), to.data(), window0,
                                                      window1, tileAccumulators.data());
                for (int i = 0; i < rectArea(tile); ++i)
                    accumulators[static_cast<std::size_t>(tile.y0 + i / w) * width + tile.x0 +
                                 i % w] = tileAccumulators[static_cast<std::size_t>(i)];
            }
    }
    out.image = imageOf(accumulators, width, height);
    return out;
}

using Fixture = OcclusionFixture;

}  // namespace

TEST(BatchedSchedule, MarginPixelsCoverOuterMinusInnerOnce) {
    const PixelRect outer{3, 2, 20, 15}, inner{6, 4, 18, 9};
    std::vector<int> hits(static_cast<std::size_t>(rectArea(outer)), 0);
    const int margin = rectArea(outer) - rectArea(inner);
    for (int i = 0; i < margin; ++i) {
        int x, y;
        marginPixel(outer, inner, i, x, y);
        ASSERT_TRUE(x >= outer.x0 && x < outer.x1 && y >= outer.y0 && y < outer.y1);
        ASSERT_FALSE(x >= inner.x0 && x < inner.x1 && y >= inner.y0 && y < inner.y1);
        ++hits[static_cast<std::size_t>((y - outer.y0) * rectWidth(outer) + x - outer.x0)];
    }
    int covered = 0;
    for (int h : hits) {
        ASSERT_LE(h, 1);
        covered += h;
    }
    EXPECT_EQ(covered, margin);
}

TEST(BatchedSchedule, LevelsKeepTheMarginWithinItsBound) {
    EXPECT_EQ(batchLevels(TapReach::symmetric(1), 8, 8), 8);
    EXPECT_EQ(batchLevels(TapReach::symmetric(3), 8, 8), 2);  // 2 · 3 = 6 ≤ 8 < 3 · 3
    EXPECT_EQ(batchLevels(TapReach::symmetric(8), 8, 8), 1);
    EXPECT_EQ(batchLevels(TapReach::symmetric(1), 8, 4), 4);
    // A tilted light's reach (4 right and down, 1 left and up): the levels of its largest side.
    EXPECT_EQ(batchLevels({4, 1, 4, 1}, 8, 8), 2);
    EXPECT_EQ(batchLevels({1, 0, 1, 3}, 8, 8), 2);
    EXPECT_TRUE(batchFits({9, 7, 1, 1}, 8));
    EXPECT_FALSE(batchFits({9, 8, 1, 1}, 8));
    // growByReads: a pixel reads reach.right to its left, reach.left to its right.
    const PixelRect grown = growByReads({10, 10, 20, 20}, {4, 1, 3, 2}, 2, 100, 100);
    EXPECT_EQ(grown.x0, 2);
    EXPECT_EQ(grown.x1, 22);
    EXPECT_EQ(grown.y0, 4);
    EXPECT_EQ(grown.y1, 24);
}

// The batches grow their tiles by the reach on each side: under the tilted light the grown tiles
// hold fewer pixels than with the largest side's reach everywhere, the image is the CPU
// renderer's bit for bit either way, and growing each side by the opposite side's reach is
// caught.
TEST(BatchedSchedule, MarginsPerSideFollowTheLight) {
    Fixture fx;
    int tiltedViews = 0;
    for (const ReplayView& c : kReplayViews) {
        if (!c.tilted) continue;
        applyView(fx, c);
        const int width = 131, height = 97;
        const Image reference = cpuImage(fx.scene, width, height);
        const FrameConstants f = prepareFrame(fx.scene, width, height).constants;
        const TapReach sides = tapReachPerSide(f);
        ASSERT_TRUE(sides.right != sides.left || sides.down != sides.up)
            << "az " << c.azimuth << ": the view's reach is symmetric";
        BatchPlan perSide, symmetric, swapped;
        perSide.skipping = symmetric.skipping = swapped.skipping = false;  // every batch runs
        symmetric.symmetric = true;
        swapped.swapSides = true;
        const Replay a = replayBatched(fx.scene, width, height, perSide);
        const Replay b = replayBatched(fx.scene, width, height, symmetric);
        EXPECT_EQ(differingPixels(a.image, reference), 0u) << "az " << c.azimuth;
        EXPECT_EQ(differingPixels(b.image, reference), 0u) << "az " << c.azimuth;
        // The grown tile's pixels per interval of a batch: what each interval reads.
        const double perSidePixels = a.windowPixels / a.tileIntervals,
                     symmetricPixels = b.windowPixels / b.tileIntervals;
        EXPECT_LT(perSidePixels, 0.9 * symmetricPixels) << "az " << c.azimuth;
        EXPECT_GT(differingPixels(replayBatched(fx.scene, width, height, swapped).image, reference),
                  0u)
            << "az " << c.azimuth;
        std::printf(
            "tilted view az %.0f db %d: reach %d, %d, %d, %d; levels %d (symmetric %d); "
            "grown tile %.0f pixels per interval of a batch (symmetric %.0f)\n",
            c.azimuth, c.interval, sides.right, sides.left, sides.down, sides.up, a.levels,
            b.levels, perSidePixels, symmetricPixels);
        ++tiltedViews;
    }
    EXPECT_GE(tiltedViews, 2);
}

TEST(BatchedSchedule, ReplayGivesTheCpuImageBitForBit) {
    Fixture fx;
    // With and without the rays' summaries.
    int reachAboveOne = 0, skippedSomewhere = 0, allOnesSomewhere = 0;
    for (const ReplayView& c : kReplayViews) {
        applyView(fx, c);
        const int width = 131, height = 97;  // not multiples of the tiles: clipped edge tiles
        const Image reference = cpuImage(fx.scene, width, height);
        const FrameConstants f = prepareFrame(fx.scene, width, height).constants;
        reachAboveOne += tapReachPixels(f) > 1;
        for (const BatchPlan plan :
             {BatchPlan{}, BatchPlan{8, 8, 1, 1, 3, 8, true}, BatchPlan{8, 4, 2, 3, 8, 2, true},
              BatchPlan{5, 3, 1, 1, 32, 32, true}, BatchPlan{8, 8, 2, 2, 32, 16, true},
              BatchPlan{8, 8, 3, 2, 8, 8, false, false},
              BatchPlan{8, 8, 3, 2, 8, 8, true, true, false, false}}) {
            const Replay replay = replayBatched(fx.scene, width, height, plan);
            EXPECT_EQ(differingPixels(replay.image, reference), 0u)
                << "view az " << c.azimuth << " el " << c.elevation << " db " << c.interval
                << ", levels " << replay.levels << ", tiles " << plan.fineX * plan.factorX << "x"
                << plan.fineY * plan.factorY << (plan.skipping ? "" : ", no skipping")
                << (plan.quietBatches ? "" : ", no all-ones batches")
                << (plan.raySummaries ? "" : ", no ray summaries");
            ASSERT_GT(replay.batchesRun, 0);
            skippedSomewhere += replay.batchesSkipped > 0;
            allOnesSomewhere += replay.batchesAllOnes > 0;
        }
    }
    // The cases exercise what they are meant to: wide taps and skipped batches.
    EXPECT_GT(reachAboveOne, 0);
    EXPECT_GT(skippedSomewhere, 0);
    EXPECT_GT(allOnesSomewhere, 0);
}

// The reach, as tapReachPixels counts it, of the taps of the nearest sample any ray composites:
// each active ray's first active interval at its depth there. The frame's bound (tapReachPixels,
// from the nearest step on the image's corner rays) may exceed it on a close perspective view.
int activeReach(const FrameConstants& f) {
    int reach = 0;
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const RaySetup r = setupRay(f, x, y);
            const IntervalRange a = rayActivity(f, r);
            if (a.first > a.last) continue;
            float sx, sy;
            tapScale(f, eyeDepthAtStep(r.zEye0, r.zEyeStep, intervalLastStep(f, a.first)), sx, sy);
            float offset = 0.0f;
            for (int j = 0; j < kOcclusionTaps; ++j)
                offset = std::max({offset, std::fabs(sx * f.tapX[j]), std::fabs(sy * f.tapY[j])});
            reach = std::max(reach, static_cast<int>(std::floor(offset)) + 1);
        }
    return reach;
}

// A halo one pixel narrower per interval than the nearest sample's taps reach loses what the
// tile's edge pixels read from outside it, with 8 and 32 intervals a batch, Δb = 1 to 4 and the
// tilted light included.
TEST(BatchedSchedule, AHaloOnePixelTooNarrowIsCaught) {
    Fixture fx;
    int caught = 0, views = 0;
    for (const ReplayView& c : kReplayViews) {
        applyView(fx, c);
        const int width = 131, height = 97;
        const Image reference = cpuImage(fx.scene, width, height);
        const FrameConstants f = prepareFrame(fx.scene, width, height).constants;
        const int needed = activeReach(f), bound = tapReachPixels(f);
        ASSERT_LE(needed, bound);
        bool caughtHere = true;
        for (const int levels : {8, 32}) {
            BatchPlan plan;
            plan.maxLevels = plan.maxMargin = levels;
            ASSERT_EQ(
                differingPixels(replayBatched(fx.scene, width, height, plan).image, reference), 0u);
            plan.haloShortfall = bound - needed + 1;
            caughtHere =
                caughtHere &&
                differingPixels(replayBatched(fx.scene, width, height, plan).image, reference) > 0;
        }
        std::printf("view az %.0f el %.0f db %d%s: reach %d of %d, a halo one pixel narrower %s\n",
                    c.azimuth, c.elevation, c.interval, c.tilted ? " tilted" : "", needed, bound,
                    caughtHere ? "caught" : "not caught");
        // Without a halo (reach 1) every tile edge loses its neighbours: always caught.
        if (needed == 1) EXPECT_TRUE(caughtHere) << "az " << c.azimuth << " el " << c.elevation;
        caught += caughtHere;
        ++views;
    }
    // Where the nearest taps reach 2 pixels or more, the pixel that needs the full halo may sit
    // away from every tile edge, or read ones there; most views still show the loss.
    EXPECT_GE(caught, views - 1);
}

TEST(BatchedSchedule, ReplayComparisonIsSharp) {
    Fixture fx;
    fx.view(30, 20, false);
    fx.scene.params.occlusionInterval = 1;
    const int width = 64, height = 48;
    const Image reference = cpuImage(fx.scene, width, height);
    // One batch for all intervals, its margin the whole image: exact, as it must be.
    BatchPlan whole;
    whole.maxLevels = whole.maxMargin = 1 << 16;
    const Replay oneBatch = replayBatched(fx.scene, width, height, whole);
    EXPECT_EQ(oneBatch.levels, 1 << 16);
    EXPECT_EQ(differingPixels(oneBatch.image, reference), 0u);
    // A schedule that loses the occlusion carried between batches is caught in most pixels
    // the volume covers.
    BatchPlan forgetful;
    forgetful.forgetBetweenBatches = true;
    const Replay broken = replayBatched(fx.scene, width, height, forgetful);
    std::size_t covered = 0;
    for (const glm::vec4& p : reference.pixels) covered += p.a > 0.0f;
    EXPECT_GT(differingPixels(broken.image, reference), covered / 2);
}

TEST(OcclusionUpdate, ShortcutsGiveTheBilinearValue) {
    // occlusionUpdate reads the axis taps with one-dimensional lookups, and
    // interiorOcclusionUpdate also drops the edge clamps; both must give exactly what the full
    // bilinear lookups give (every backend and schedule relies on one value).
    Fixture fx;
    fx.view(40, 25, false, 0.6f);
    const int width = 37, height = 29;
    FrameConstants f = prepareFrame(fx.scene, width, height).constants;
    f.occlusionStencil = 0;  // the 8 lookups themselves (test_stencil.cpp checks the stencil)
    std::vector<float> buffer(static_cast<std::size_t>(width) * height);
    uint32_t state = 12345u;
    for (float& v : buffer) {
        state = state * 1664525u + 1013904223u;
        v = static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
    }
    int compared = 0, interior = 0;
    for (float radius : {0.0f, 0.3f, 1.7f, 4.9f}) {
        occlusionTapOffsets(radius, f.tapX, f.tapY);
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x)
                for (float zEye : {-3.0f, -40.0f}) {
                    float sx, sy;
                    tapScale(f, zEye, sx, sy);
                    float sum = 0.0f;
                    for (int j = 0; j < kOcclusionTaps; ++j)
                        sum += sampleBuffer(buffer.data(), width, height,
                                            static_cast<float>(x) + sx * f.tapX[j],
                                            static_cast<float>(y) + sy * f.tapY[j]);
                    const float expected = sum * (1.0f / kOcclusionTaps) * 0.75f;
                    ASSERT_EQ(occlusionUpdate(f, buffer.data(), x, y, zEye, 0.75f), expected)
                        << "radius " << radius << " pixel " << x << "," << y;
                    ++compared;
                    // The clamp-free update wherever its reach condition holds.
                    const int reach = static_cast<int>(std::floor(std::max(
                                          std::fabs(sx) * radius, std::fabs(sy) * radius))) +
                                      1;
                    if (interiorPixel(f, reach, x, y)) {
                        ASSERT_EQ(interiorOcclusionUpdate(f, ImageBuffer{buffer.data(), width}, x,
                                                          y, zEye, 0.75f),
                                  expected)
                            << "interior, radius " << radius << " pixel " << x << "," << y;
                        ++interior;
                    }
                }
    }
    EXPECT_EQ(compared, 4 * width * height * 2);
    EXPECT_GT(interior, compared / 4);
}

TEST(BatchedSchedule, AllOnesExitOnTheBenchmarkView) {
    // gpu_bench's view, scaled down with its voxel-to-pixel ratio kept (n³ at 1920·n/1024 ×
    // 1080·n/1024; n = 128, or PENUMBRA_REPLAY_SIZE): the exact exit for batches that find all
    // ones must leave the image unchanged, and it ends a good share of the batches the windows
    // leave (a count of this deterministic scene: 162 of 470 at n = 128, Δb = 1).
    const char* size = std::getenv("PENUMBRA_REPLAY_SIZE");
    const int n = size ? std::atoi(size) : 128;
    const glm::ivec3 dims{n, n, n};
    const auto voxels = scenes::volumeU8(dims);
    Scene scene;
    scene.volume.dims = dims;
    scene.volume.format = VoxelFormat::UInt8;
    scene.volume.voxels = voxels.data();
    scene.volume.voxelToWorld = scenes::seismicPlacement(dims);
    scene.transfer = scenes::tableU8();
    scene.camera = scenes::viewing(dims, 30.0f, 20.0f, false);
    scene.params.shading = Shading::DirectionalOcclusion;
    const int width = 1920 * n / 1024, height = 1080 * n / 1024;
    for (int interval : {1, 2}) {
        scene.params.occlusionInterval = interval;
        BatchPlan plan;  // the CUDA backend's tiles: 16×8 activity, 64×32 batches
        plan.fineX = 16;
        plan.factorX = 4;
        plan.factorY = 4;
        const Replay withExit = replayBatched(scene, width, height, plan);
        plan.quietBatches = false;
        const Replay without = replayBatched(scene, width, height, plan);
        EXPECT_EQ(differingPixels(withExit.image, without.image), 0u);
        EXPECT_EQ(withExit.batchesRun, without.batchesRun);
        EXPECT_GE(4 * withExit.batchesAllOnes, withExit.batchesRun) << "db " << interval;
    }
}
