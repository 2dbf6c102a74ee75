#include "penumbra/render/SelfCheck.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <iterator>
#include <vector>

#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/ImageDifference.h"

namespace penumbra::render {

namespace {

constexpr glm::ivec3 kDims{40, 36, 32};
// A device backend caches the volume by address, size and revision; this revision keeps the
// check's volume from ever being taken for a later one allocated at the same address.
constexpr uint64_t kSelfCheckRevision = 0x5e1fc8ec4ull;

// Amplitude in [−1, 1]: dipping layers with a fault and hashed noise, so that occlusion, the
// transfer function's slopes and trilinear filtering all matter.
float amplitudeAt(int x, int y, int z) {
    float depth = static_cast<float>(x) + 3.0f * std::sin(0.2f * y + 0.15f * z);
    if (y + z > 34) depth -= 4.0f;
    uint32_t h = static_cast<uint32_t>(x) * 73856093u ^ static_cast<uint32_t>(y) * 19349663u ^
                 static_cast<uint32_t>(z) * 83492791u;
    h = (h ^ (h >> 13)) * 0x5bd1e995u;
    const float noise = static_cast<float>((h >> 8) & 0xffff) / 65535.0f - 0.5f;
    return std::clamp(0.8f * std::sin(0.7f * depth) + 0.4f * noise, -1.0f, 1.0f);
}

std::array<float, 4> colourOf(float s) {
    const float a = std::fabs(s) < 0.25f ? 0.0f : 0.35f * (std::fabs(s) - 0.25f) / 0.75f;
    return {s > 0 ? 0.55f + 0.45f * s : 1.0f + 0.8f * s, 1.0f - 0.8f * std::fabs(s),
            s < 0 ? 0.55f - 0.45f * s : 1.0f - 0.8f * s, a};
}

Camera framing(float azimuth, float elevation, bool orthographic) {
    Camera c;
    c.azimuthDegrees = azimuth;
    c.elevationDegrees = elevation;
    c.orthographic = orthographic;
    c.frame(glm::vec3(0.0f), 0.5f * glm::length(glm::vec3(kDims)));
    return c;
}

const char* const kChannelNames[4] = {"red", "green", "blue", "alpha"};

}  // namespace

SelfCheckResult checkAgainstCpu(Renderer& candidate) {
    std::vector<float> amplitudes(static_cast<std::size_t>(kDims.x) * kDims.y * kDims.z);
    std::vector<uint8_t> codes(amplitudes.size());
    for (int z = 0, i = 0; z < kDims.z; ++z)
        for (int y = 0; y < kDims.y; ++y)
            for (int x = 0; x < kDims.x; ++x, ++i) {
                amplitudes[i] = amplitudeAt(x, y, z);
                codes[i] = static_cast<uint8_t>(std::lround(127.5f + 127.5f * amplitudes[i]));
            }
    TransferTable codeTable, floatTable;
    codeTable.entries.resize(256);
    for (int c = 0; c < 256; ++c) codeTable.entries[c] = colourOf((c - 127.5f) / 127.5f);
    floatTable.entries.resize(512);
    for (int i = 0; i < 512; ++i) floatTable.entries[i] = colourOf(-1.0f + 2.0f * i / 511.0f);
    floatTable.valueMin = -1.0f;
    floatTable.valueMax = 1.0f;

    struct Case {
        const char* name;
        VoxelFormat format;
        Shading shading;
        int interval;
        Camera camera;
        bool planes;
    };
    const Case cases[] = {
        {"emission-absorption, uint8", VoxelFormat::UInt8, Shading::EmissionAbsorption, 1,
         framing(30, 20, false), false},
        {"directional occlusion, uint8, Δb = 1, slice planes", VoxelFormat::UInt8,
         Shading::DirectionalOcclusion, 1, framing(-50, 35, false), true},
        {"directional occlusion, uint8, Δb = 2, orthographic", VoxelFormat::UInt8,
         Shading::DirectionalOcclusion, 2, framing(120, 10, true), false},
        {"directional occlusion, float32, Δb = 1", VoxelFormat::Float32,
         Shading::DirectionalOcclusion, 1, framing(200, -25, false), false},
    };
    CpuRenderer oracle(0);
    double largest = 0.0;
    for (const Case& c : cases) {
        Scene scene;
        const bool u8 = c.format == VoxelFormat::UInt8;
        scene.volume = {u8 ? static_cast<const void*>(codes.data()) : amplitudes.data(), c.format,
                        kDims, centredVoxelToWorld(kDims, glm::vec3(1.0f)), kSelfCheckRevision};
        scene.transfer = u8 ? codeTable : floatTable;
        scene.camera = c.camera;
        scene.params.shading = c.shading;
        scene.params.occlusionInterval = c.interval;
        scene.params.coneAngleDegrees = 35.0f;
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
