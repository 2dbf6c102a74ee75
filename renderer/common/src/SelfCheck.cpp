#include "penumbra/render/SelfCheck.h"

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iterator>
#include <vector>

#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/ImageDifference.h"
#include "penumbra/render/SeismicScene.h"

namespace penumbra::render {

namespace {

constexpr glm::ivec3 kDims{40, 36, 32};
// A device backend caches the volume by address, size and revision; this revision keeps the
// check's volume from ever being taken for a later one allocated at the same address.
constexpr uint64_t kSelfCheckRevision = 0x5e1fc8ec4ull;

const char* const kChannelNames[4] = {"red", "green", "blue", "alpha"};

}  // namespace

SelfCheckResult checkAgainstCpu(Renderer& candidate) {
    const std::vector<uint8_t> codes = scenes::volumeU8(kDims);
    const std::vector<float> amplitudes = scenes::volumeF32(kDims);
    // More opaque than the benchmark's 0.25, so that the occlusion darkens the image visibly.
    const TransferTable codeTable = scenes::tableU8(0.35f),
                        floatTable = scenes::tableF32(512, 0.35f);

    struct Case {
        const char* name;
        VoxelFormat format;
        Shading shading;
        int interval;
        Camera camera;
        bool planes;
        glm::vec3 light{0.0f, 0.0f, 1.0f};
    };
    const Case cases[] = {
        {"emission-absorption, uint8", VoxelFormat::UInt8, Shading::EmissionAbsorption, 1,
         scenes::viewing(kDims, 30, 20, false), false},
        {"directional occlusion, uint8, Δb = 1, slice planes", VoxelFormat::UInt8,
         Shading::DirectionalOcclusion, 1, scenes::viewing(kDims, -50, 35, false), true},
        {"directional occlusion, uint8, Δb = 2, orthographic", VoxelFormat::UInt8,
         Shading::DirectionalOcclusion, 2, scenes::viewing(kDims, 120, 10, true), false},
        {"directional occlusion, float32, Δb = 1", VoxelFormat::Float32,
         Shading::DirectionalOcclusion, 1, scenes::viewing(kDims, 200, -25, false), false},
        // A light from the upper left, 35° off the view axis: the tilted footprint's 8 taps.
        {"directional occlusion, uint8, Δb = 1, tilted light", VoxelFormat::UInt8,
         Shading::DirectionalOcclusion, 1, scenes::viewing(kDims, 60, 25, false), false,
         glm::vec3(-0.4055f, 0.4055f, 0.8192f)},
    };
    CpuRenderer oracle(0);
    double largest = 0.0;
    for (const Case& c : cases) {
        Scene scene;
        const bool u8 = c.format == VoxelFormat::UInt8;
        scene.volume = {u8 ? static_cast<const void*>(codes.data()) : amplitudes.data(), c.format,
                        kDims, scenes::seismicPlacement(kDims), kSelfCheckRevision};
        scene.transfer = u8 ? codeTable : floatTable;
        scene.camera = c.camera;
        scene.params.shading = c.shading;
        scene.params.occlusionInterval = c.interval;
        scene.params.coneAngleDegrees = 35.0f;
        scene.params.light = c.light;
        if (c.planes) scene.planes = {{0, 30.0f}, {1, 6.0f}, {2, 5.0f}};
        Image expected, actual;
        expected.resize(64, 48);
        actual.resize(64, 48);
        try {
            oracle.render(scene, expected);
            candidate.render(scene, actual);
            const ChannelDifference d = compareImages(actual.pixels, expected.pixels);
            const int worst = static_cast<int>(std::max_element(d.max, d.max + 4) - d.max);
            const double meanRgb = (d.mean[0] + d.mean[1] + d.mean[2]) / 3.0;
            if (!withinParityTolerance(d)) {
                char text[320];
                std::snprintf(text, sizeof text,
                              "%s: %s differs from the CPU renderer by up to %.4f, mean colour "
                              "difference %.5f (tolerance %.2f, mean %.3f)",
                              c.name, kChannelNames[worst], d.max[worst], meanRgb,
                              kParityMaxDifference, kParityMeanDifference);
                return {false, text};
            }
            largest = std::max(largest, d.max[worst]);
        } catch (const std::exception& e) {
            return {false, std::string(c.name) + ": " + e.what()};
        }
    }
    char text[160];
    std::snprintf(text, sizeof text, "%zu scenes match the CPU renderer (largest difference %.4f)",
                  std::size(cases), largest);
    return {true, text};
}

}  // namespace penumbra::render
