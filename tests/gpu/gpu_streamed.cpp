// The CUDA backend on a streamed volume (Scene::bricks): the device brick pool filled by the
// rays' requests (ray-guided streaming), frame after frame until a frame asks for nothing it can
// have. The converged frame must be within the parity tolerance of the CPU renderer's frame of
// the same snapshot and of the in-core CUDA frame (the pool's samples use exact trilinear
// weights, as the CPU does; the in-core texture path uses the hardware's 8-bit ones). Under a
// budget of a few slots the rounds must still end, and a budget the device cannot hold must be
// a RenderError that says so, not a crash.
#include <cstdio>
#include <string>
#include <vector>

#include "../../renderer/cpu/tests/BrickPyramid.h"
#include "DeviceToRun.h"
#include "GpuScenes.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/CudaRenderer.h"

using namespace penumbra::render;
using namespace penumbra::render::gpu;
using penumbra::render::test::BrickPyramid;

namespace {

struct Converged {
    Image image;
    int frames = 0;
    std::size_t uploads = 0, missing = 0;
    bool allUsedFine = true;   // every brick the last frame read is of level 0
    bool coarserUsed = false;  // it read a level between the finest and the coarsest
};

Converged converge(CudaRenderer& cuda, const Scene& scene, int width, int height,
                   int maxFrames = 24) {
    const int coarsestLevels = static_cast<int>(scene.bricks->levels.size());
    Converged c;
    c.image.resize(width, height);
    for (;;) {
        const RenderStats stats = cuda.render(scene, c.image);
        ++c.frames;
        c.uploads += stats.bricks.uploads;
        c.missing = stats.bricks.missing.size();
        c.allUsedFine = true;
        c.coarserUsed = false;
        for (const BrickId& id : stats.bricks.used) {
            c.allUsedFine &= id.level == 0;
            c.coarserUsed |= id.level > 0 && id.level + 1 < coarsestLevels;
        }
        if (stats.bricks.uploads == 0 || c.frames >= maxFrames) break;
    }
    return c;
}

bool report(const char* what, const ChannelDifference& d) {
    const bool ok = withinParityTolerance(d);
    std::printf("%-48s max %.5f %.5f %.5f %.5f  mean(rgb) %.6f %s\n", what, d.max[0], d.max[1],
                d.max[2], d.max[3], (d.mean[0] + d.mean[1] + d.mean[2]) / 3.0,
                ok ? "" : " <-- FAIL");
    return ok;
}

}  // namespace

int main() {
    if (!deviceToRun()) return kSkipped;
    const glm::ivec3 dims{96, 80, 72};
    const auto u8 = volumeU8(dims);
    const auto f32 = volumeF32(dims);
    const BrickPyramid<uint8_t> codes(u8, dims, 16);
    const BrickPyramid<float> floats(f32, dims, 16);
    CpuRenderer cpu(0);
    int failures = 0;
    const int width = 192, height = 144;
    for (int format = 0; format < 2; ++format)
        for (Shading shading : {Shading::EmissionAbsorption, Shading::DirectionalOcclusion})
            for (bool levelOfDetail : {false, true}) {
                Scene inCore = format == 0
                                   ? seismicTestScene(dims, VoxelFormat::UInt8, u8.data())
                                   : seismicTestScene(dims, VoxelFormat::Float32, f32.data());
                // Far enough that the footprints ask for coarser levels where they may.
                if (levelOfDetail) {
                    inCore.camera.distance *= 3.0f;
                    inCore.camera.fitClipPlanes(glm::vec3(0.0f),
                                                0.5f * glm::length(glm::vec3(dims)));
                }
                inCore.planes = {{0, 40.5f}, {1, 33.0f}};
                inCore.params.shading = shading;
                Scene streamed = inCore;
                streamed.volume.voxels = nullptr;
                auto all = [](const BrickId&) { return true; };
                streamed.bricks = format == 0 ? codes.snapshot(all, levelOfDetail)
                                              : floats.snapshot(all, levelOfDetail);
                CudaRenderer cuda;
                const Converged c = converge(cuda, streamed, width, height);
                Image cpuImage, inCoreImage;
                cpuImage.resize(width, height);
                inCoreImage.resize(width, height);
                cpu.render(streamed, cpuImage);
                CudaRenderer().render(inCore, inCoreImage);
                const std::string name = std::string(format == 0 ? "uint8 " : "float32 ") +
                                         toString(shading) +
                                         (levelOfDetail ? ", level of detail" : ", level 0");
                std::printf("%s: %d frames, %zu uploads, %zu missing\n", name.c_str(), c.frames,
                            c.uploads, c.missing);
                failures += !report((name + " vs CPU streamed").c_str(),
                                    compareImages(c.image.pixels, cpuImage.pixels));
                if (!levelOfDetail) {
                    failures += !report((name + " vs CUDA in-core").c_str(),
                                        compareImages(c.image.pixels, inCoreImage.pixels));
                    failures += !c.allUsedFine;
                } else {
                    failures += !c.coarserUsed;
                }
                failures += c.frames < 2 || c.frames >= 24 || c.missing != 0;
            }

    // A few slots over the coarsest level: the rounds end, with the pool full of bricks the view
    // reads.
    {
        Scene scene = seismicTestScene(dims, VoxelFormat::Float32);
        scene.camera = viewing(dims, 200, -30, false);
        scene.bricks = floats.snapshot([](const BrickId&) { return true; });
        const std::size_t coarsest = floats.layout.levels.back().pages.size();
        CudaRenderer cuda;
        cuda.setBrickBudget((coarsest + 5) * 16 * 16 * 16 * sizeof(float));
        const Converged c = converge(cuda, scene, width, height);
        std::printf("budget of %zu slots: %d frames, %zu uploads\n", coarsest + 5, c.frames,
                    c.uploads);
        failures += c.frames >= 24 || c.uploads == 0 || c.uploads > 5 * 24;
    }

    // A pool over the device's memory (a 128 GiB float32 volume in bricks of 64³, and a budget
    // larger than any card): a RenderError naming the pool; with a budget that fits, it renders.
    {
        const glm::ivec3 huge{4096, 4096, 2048};
        BrickedVolume layout = BrickedVolume::layout(huge, 64, 16);
        std::vector<float> coarsest(64 * 64 * 64, 0.5f);
        for (auto& page : layout.levels.back().pages) page = coarsest.data();
        Scene scene = seismicTestScene(huge, VoxelFormat::Float32);
        layout.source = 1;
        scene.bricks = std::make_shared<BrickedVolume>(layout);
        CudaRenderer cuda;
        cuda.setBrickBudget(std::size_t(1) << 50);
        Image image;
        image.resize(64, 48);
        bool refused = false;
        try {
            cuda.render(scene, image);
        } catch (const RenderError& e) {
            refused = std::string(e.what()).find("brick pool") != std::string::npos;
            std::printf("over the device's memory: %s\n", e.what());
        }
        cuda.setBrickBudget(std::size_t(64) << 20);
        layout.source = 2;  // another volume for the renderer: a new pool, under the new budget
        scene.bricks = std::make_shared<BrickedVolume>(layout);
        bool renders = true;
        try {
            const RenderStats stats = cuda.render(scene, image);
            std::printf("with a 64 MiB budget: %zu bricks missing on the host, %zu uploads\n",
                        stats.bricks.missing.size(), stats.bricks.uploads);
        } catch (const RenderError& e) {
            renders = false;
            std::printf("with a 64 MiB budget: %s\n", e.what());
        }
        failures += !refused || !renders;
    }
    std::printf("%d failures\n", failures);
    return failures == 0 ? 0 : 1;
}
