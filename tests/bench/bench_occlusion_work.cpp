// How much occlusion work the definition asks for on the GPU benchmark's views (a count, not a
// timing: it needs no GPU). For each view: the occlusion intervals, the taps' reach, and the
// pixel-intervals (one pixel's occlusion update in one interval) that
//   - exist at all (every pixel in every interval),
//   - have a sample of their own ray,
//   - lie in the product's per-tile occlusion windows (16×8 tiles, a reach per side), which
//     skip the rest without changing the image,
//   - the Batched scheme computes (its 64×32 tiles' windows, margins included),
// and the share of pixel-intervals whose update is the 3×3 stencil (all taps within one pixel);
// then, for two views, what blocked schedules of other tile sizes and k would compute.
// Pixel-intervals × the instructions one costs is the floor under the DO frame time; see
// docs/performance.md.
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

#include "GpuScenes.h"
#include "penumbra/render/OcclusionBatch.h"

using namespace penumbra::render;
using namespace penumbra::render::gpu;

namespace {

struct View {
    const char* name;
    int size, interval, width, height;
    float step;
    bool tilted = false;    // gpu_bench's tilted light, 35° off the view axis
    bool blocking = false;  // also count blocked schedules of several tile sizes and k
};

// The second table's rows (blocked schedules), printed after the first.
std::vector<std::string> g_blockedRows;

// The pixel-intervals a schedule of `levels` intervals per launch computes on tileX × tileY tiles
// (multiples of 16 × 8): each tile's windows from its 16 × 8 activity (coarsened) with the reach
// per side, and per batch the tile grown by what the remaining levels read (growByReads), as
// occlusionBatch computes them.
double blockedPixelIntervals(const FrameConstants& f, const std::vector<IntervalRange>& activity,
                             int tileX, int tileY, int levels) {
    const int w = f.width, h = f.height, tilesX = (w + 15) / 16, tilesY = (h + 7) / 8;
    const TapReach sides = tapReachPerSide(f);
    int coarseX = 0, coarseY = 0;
    const auto coarse =
        coarsenActivity(activity, tilesX, tilesY, tileX / 16, tileY / 8, coarseX, coarseY);
    const auto windows = tileOcclusionWindows(coarse, coarseX, coarseY, tileX, tileY, sides);
    double computed = 0.0;
    for (int m0 = 0; m0 < f.intervals; m0 += levels) {
        const int n = std::min(levels, f.intervals - m0);
        for (int ty = 0; ty < coarseY; ++ty)
            for (int tx = 0; tx < coarseX; ++tx) {
                if (batchSkips(windows[static_cast<std::size_t>(ty) * coarseX + tx], m0, n))
                    continue;
                const PixelRect tile{tx * tileX, ty * tileY, std::min((tx + 1) * tileX, w),
                                     std::min((ty + 1) * tileY, h)};
                for (int level = 0; level < n; ++level)
                    computed += rectArea(growByReads(tile, sides, n - 1 - level, w, h));
            }
    }
    return computed;
}

void count(const View& v) {
    const glm::ivec3 dims{v.size, v.size, v.size};
    static const uint8_t unused = 0;  // the counts need the geometry only
    Scene scene;
    scene.volume.dims = dims;
    scene.volume.format = VoxelFormat::UInt8;
    scene.volume.voxels = &unused;
    scene.volume.voxelToWorld = seismicPlacement(dims);
    scene.transfer = tableU8();
    scene.camera = viewing(dims, 30.0f, 20.0f, false);  // gpu_bench's camera
    scene.params.step = v.step;
    scene.params.shading = Shading::DirectionalOcclusion;
    scene.params.occlusionInterval = v.interval;
    if (v.tilted) scene.params.light = glm::vec3(-0.4056f, 0.4056f, 0.8192f);
    const FrameConstants f = prepareFrame(scene, v.width, v.height).constants;
    const int reach = tapReachPixels(f), w = v.width, h = v.height;
    // Activity per 16×8 tile, as the CUDA set-up kernel records it.
    const int tilesX = (w + 15) / 16, tilesY = (h + 7) / 8;
    double withSample = 0.0;
    const auto activity = tileActivityOnHost(f, 16, 8, &withSample);
    // The product's windows follow the occlusion's reach per side, and so do the batched peer's
    // windows and margins.
    const auto windows = tileOcclusionWindows(activity, tilesX, tilesY, 16, 8, tapReachPerSide(f));
    double windowed = 0.0;
    for (int ty = 0; ty < tilesY; ++ty)
        for (int tx = 0; tx < tilesX; ++tx) {
            // intervalKernel runs interval m where window.first − 1 ≤ m ≤ window.last.
            const IntervalRange win = windows[static_cast<std::size_t>(ty) * tilesX + tx];
            const int first = std::max(0, win.first - 1),
                      last = std::min(f.intervals - 1, win.last);
            if (first <= last)
                windowed +=
                    double(last - first + 1) * std::min(16, w - tx * 16) * std::min(8, h - ty * 8);
        }
    const TapReach sides = tapReachPerSide(f);  // what the batches grow their tiles by
    const int levels = batchLevels(sides, BatchTiling::maxMargin, BatchTiling::maxLevels);
    const double batched =
        batchFits(sides, BatchTiling::maxMargin)
            ? blockedPixelIntervals(f, activity, BatchTiling::tileX, BatchTiling::tileY, levels)
            : 0.0;
    // The share of pixel-intervals whose taps all lie within one pixel, where the update is the
    // 3×3 stencil (RayMath.h): every 4th pixel of every 4th row, every interval.
    double stencil = 0.0, probed = 0.0;
    for (int y = 0; y < h; y += 4)
        for (int x = 0; x < w; x += 4) {
            const RaySetup r = setupRay(f, x, y);
            for (int m = 0; m < f.intervals; ++m) {
                float sx, sy;
                tapScale(f, eyeDepthAtStep(r.zEye0, r.zEyeStep, intervalLastStep(f, m)), sx, sy);
                OcclusionStencil symmetric;
                ShiftedOcclusionStencil shifted;
                stencil += f.occlusionStencil == 1 ? occlusionStencil(f, sx, sy, symmetric)
                                                   : shiftedOcclusionStencil(f, sx, sy, shifted);
                probed += 1.0;
            }
        }
    if (v.blocking)
        for (const auto [tileX, tileY] : {std::pair{64, 32}, std::pair{128, 64}})
            for (int k : {4, 8, 16}) {
                const double blocked = blockedPixelIntervals(f, activity, tileX, tileY, k);
                char row[256];
                std::snprintf(row, sizeof row, "| %s | %d×%d | %d | %.3g | %.2f |\n", v.name, tileX,
                              tileY, k, blocked, blocked / windowed);
                g_blockedRows.push_back(row);
            }
    const double all = double(w) * h * f.intervals;
    const TapReach side = tapReachPerSide(f);
    std::printf(
        "| %s | %d | %d | %d, %d, %d, %d | %.3g | %.3g (%.1f %%) | %.3g (%.1f %%) | %.3g (%.1f "
        "%%) | %.1f %% |\n",
        v.name, f.intervals, reach, side.right, side.left, side.down, side.up, all, withSample,
        100.0 * withSample / all, windowed, 100.0 * windowed / all, batched, 100.0 * batched / all,
        100.0 * stencil / probed);
}

}  // namespace

int main() {
    std::printf(
        "| view | intervals | reach (px) | reach right, left, down, up | all pixel-intervals | "
        "with "
        "a sample | in 16×8 windows | batched (margins included) | taps within one pixel "
        "(stencil) |\n"
        "|---|---|---|---|---|---|---|---|---|\n");
    const View views[] = {
        {"1024³, 1920×1080, Δb=1", 1024, 1, 1920, 1080, 1.0f, false, true},
        {"1024³, 1920×1080, Δb=2", 1024, 2, 1920, 1080, 1.0f},
        {"1024³, 1920×1080, Δb=4", 1024, 4, 1920, 1080, 1.0f},
        {"512³, 1920×1080, Δb=1", 512, 1, 1920, 1080, 1.0f},
        {"1024³, dragging: 960×540, 2Δt, Δb=2", 1024, 2, 960, 540, 2.0f},
        {"1024³, 1920×1080, Δb=1, tilted light", 1024, 1, 1920, 1080, 1.0f, true},
        {"1024³, 1920×1080, Δb=4, tilted light", 1024, 4, 1920, 1080, 1.0f, true, true}};
    for (const View& v : views) count(v);
    // What a blocked schedule (k intervals per launch from the tile grown by k reaches, as
    // occlusionBatch) computes, against the product's windows: the redundancy factor of
    // docs/performance.md with the windows' skipping and the image's edges included.
    std::printf(
        "\n| view | tile | k | pixel-intervals computed | against the 16×8 windows |\n"
        "|---|---|---|---|---|\n");
    for (const std::string& row : g_blockedRows) std::printf("%s", row.c_str());
    return 0;
}
