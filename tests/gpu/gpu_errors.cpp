// The CUDA backend's failure paths: a volume that does not fit says so and suggests a
// downsampling factor (and the downsampled copy then renders), a bad scene is a RenderError.
#include <cstdio>
#include <string>

#include "DeviceToRun.h"
#include "GpuScenes.h"
#include "penumbra/render/CudaRenderer.h"
#include "penumbra/render/Downsample.h"

using namespace penumbra::render;
using namespace penumbra::render::gpu;

int main() {
    if (!deviceToRun()) return kSkipped;
    int failures = 0;
    const glm::ivec3 dims{256, 256, 256};  // 16 MiB of uint8
    const auto voxels = volumeU8(dims);
    const Scene scene = seismicTestScene(dims, VoxelFormat::UInt8, voxels.data());
    CudaRenderer cuda;
    cuda.setDeviceMemoryLimit(std::size_t{6} << 20);  // pretend only 6 MiB are free
    Image image;
    image.resize(160, 120);
    try {
        cuda.render(scene, image);
        std::printf("FAIL: a 16 MiB volume rendered under a 6 MiB limit\n");
        ++failures;
    } catch (const VolumeTooLargeError& e) {
        std::printf("too large: %s (suggested factor %d)\n", e.what(), e.suggestedDownsample);
        if (e.suggestedDownsample != 2) {
            std::printf(
                "FAIL: expected a suggested factor of 2 (16 MiB / 8 = 2 MiB fits in 0.85 · 6 "
                "MiB)\n");
            ++failures;
        }
        const DownsampledVolume smaller = downsampleVolume(scene.volume, e.suggestedDownsample);
        Scene reduced = scene;
        reduced.volume = smaller.view;
        try {
            const RenderStats stats = cuda.render(reduced, image);
            std::printf("downsampled %dx%dx%d rendered: %llu samples\n", smaller.view.dims.x,
                        smaller.view.dims.y, smaller.view.dims.z,
                        static_cast<unsigned long long>(stats.samples));
            float lit = 0;
            for (const auto& p : image.pixels) lit += p.a;
            if (lit <= 0.0f) {
                std::printf("FAIL: the downsampled render is empty\n");
                ++failures;
            }
        } catch (const RenderError& e2) {
            std::printf("FAIL: downsampled render: %s\n", e2.what());
            ++failures;
        }
    }
    cuda.setDeviceMemoryLimit(0);
    Scene broken = scene;
    broken.transfer.entries.resize(10);  // uint8 needs 256 entries
    try {
        cuda.render(broken, image);
        std::printf("FAIL: a 10-entry table for uint8 rendered\n");
        ++failures;
    } catch (const RenderError& e) {
        std::printf("bad scene: %s\n", e.what());
    }
    std::printf(failures == 0 ? "errors: PASS\n" : "errors: FAIL\n");
    return failures == 0 ? 0 : 1;
}
