// The CPU renderer's schedule (skewed row strips, CpuRenderer.cpp) against the definition's
// order: every pixel's occlusion interval m after all of interval m − 1, one interval at a time
// over the whole image (here replayed serially with the shared per-pixel code). The image must be
// the same bit for bit for every view, Δb and thread count, with rays that terminate or not.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <future>
#include <thread>
#include <vector>

#include "SceneBuilders.h"
#include "ScheduleReplay.h"
#include "penumbra/render/CpuRenderer.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

Image intervalMajor(const Scene& scene, int width, int height) {
    const PreparedFrame prepared = prepareFrame(scene, width, height);
    const FrameConstants& f = prepared.constants;
    const HostRayOps ops = hostRayOps(scene, prepared, false);
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    std::vector<float> current(pixels, 1.0f), next(pixels, 1.0f);
    std::vector<Float4> accumulators(pixels, Float4{0, 0, 0, 0});
    for (int m = 0; m < f.intervals; ++m) {
        for (int y = 0; y < height; ++y)
            for (int x = 0; x < width; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * width + x;
                next[i] = occlusionIntervalPixel(
                    f, ops, m, x, y, ImageBuffer{current.data(), width}, &accumulators[i]);
            }
        std::swap(current, next);
    }
    return imageOf(accumulators, width, height);
}

}  // namespace

TEST(CpuSchedule, SkewedStripsGiveTheIntervalMajorImageBitForBit) {
    OcclusionFixture fx;
    struct Case {
        const char* name;
        float azimuth, elevation;
        bool ortho;
        float distanceScale;
        bool planes;
        // Six times the opacity: most rays terminate, and the renderer stops their samples
        // once no live ray within reach will read their occlusion (refreshNeeds).
        bool opaque = false;
    };
    const Case cases[] = {{"oblique", 30, 20, false, 1.0f, false},
                          {"steep", 150, 75, false, 1.0f, false},
                          {"orthographic with planes", 90, 60, true, 1.0f, true},
                          {"close", 60, 35, false, 0.45f, false},
                          {"oblique, opaque", 30, 20, false, 1.0f, false, true},
                          {"orthographic with planes, opaque", 90, 60, true, 1.0f, true, true}};
    const auto table = fx.scene.transfer.entries;
    // A tall image makes many strips, and the skew carries them across each other's rows; a
    // wide one few.
    const int sizes[][2] = {{96, 401}, {131, 97}};
    for (const Case& c : cases)
        for (int interval : {1, 2, 4})
            for (const auto& size : sizes) {
                fx.view(c.azimuth, c.elevation, c.ortho, c.distanceScale);
                fx.scene.params.occlusionInterval = interval;
                fx.scene.planes.clear();
                if (c.planes) fx.scene.planes = {{0, 20.5f}, {2, 11.0f}};
                fx.scene.transfer.entries = table;
                if (c.opaque)
                    for (auto& e : fx.scene.transfer.entries) e[3] = std::min(1.0f, e[3] * 6.0f);
                const Image reference = intervalMajor(fx.scene, size[0], size[1]);
                for (int threads : {1, 2, 3, 7}) {
                    CpuRenderer renderer(threads);
                    Image image;
                    image.resize(size[0], size[1]);
                    renderer.render(fx.scene, image);
                    EXPECT_EQ(differingPixels(image, reference), 0u)
                        << c.name << ", Δb " << interval << ", " << size[0] << "×" << size[1]
                        << ", " << threads << " threads";
                }
            }
}

// A frame cancelled at once must return, whatever the thread count: every worker leaves the
// epoch loop together, or one left waiting at the barrier between epochs hangs the frame (the
// workspace cancels frames all the time). Run on its own thread with a time limit, so that a hang
// fails the test instead of stopping it.
TEST(CpuSchedule, CancelledFramesReturnWithEveryThreadCount) {
    OcclusionFixture fx;
    fx.view(30, 20, false);
    std::atomic<bool> cancel{true};
    std::promise<int> done;
    std::future<int> finished = done.get_future();
    std::thread frames([&] {
        int cancelled = 0;
        for (int repeat = 0; repeat < 20; ++repeat)
            for (int threads : {2, 3, 7}) {
                CpuRenderer renderer(threads);
                renderer.setCancelFlag(&cancel);
                Image image;
                image.resize(64, 48);
                cancelled += renderer.render(fx.scene, image).cancelled;
            }
        done.set_value(cancelled);
    });
    if (finished.wait_for(std::chrono::seconds(60)) != std::future_status::ready) {
        std::fprintf(stderr, "a cancelled frame did not return within 60 s\n");
        std::_Exit(1);  // the frame's threads cannot be joined
    }
    frames.join();
    EXPECT_EQ(finished.get(), 60);
}
