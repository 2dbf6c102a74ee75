#pragma once

// A procedural seismic-like scene: a volume of folded layers with a fault and noise, in uint8 or
// float32; a red-white-blue transfer function with near-zero amplitudes transparent; cameras that
// frame the volume. The backend self-check renders it small (SelfCheck.h); the GPU tests and the
// GPU benchmark render it large (tests/gpu/GpuScenes.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <thread>
#include <vector>

#include "penumbra/render/Scene.h"

namespace penumbra::render::scenes {

// Amplitude in [−1, 1] at voxel (x = sample, y = crossline, z = inline) of a dims volume.
inline float amplitudeAt(int x, int y, int z, glm::ivec3 dims) {
    const float u = static_cast<float>(y) / dims.y, w = static_cast<float>(z) / dims.z;
    float depth = static_cast<float>(x) + 0.06f * dims.x * std::sin(6.0f * u + 2.0f * w) +
                  0.04f * dims.x * std::cos(4.0f * w);
    if (u + 0.3f * w > 0.55f) depth -= 0.05f * dims.x;  // a fault
    const float layers = std::sin(depth * 0.55f) * (0.6f + 0.4f * std::sin(depth * 0.037f));
    uint32_t h = static_cast<uint32_t>(x) * 73856093u ^ static_cast<uint32_t>(y) * 19349663u ^
                 static_cast<uint32_t>(z) * 83492791u;
    h = (h ^ (h >> 13)) * 0x5bd1e995u;
    const float noise = static_cast<float>((h >> 8) & 0xffff) / 65535.0f - 0.5f;
    return std::clamp(0.85f * layers + 0.3f * noise, -1.0f, 1.0f);
}

template <typename Fill>
void parallelSlices(int slices, Fill&& fill) {
    // Small volumes (the self-check's) are filled on the calling thread.
    const int threads =
        slices < 64 ? 1 : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            for (int z = t; z < slices; z += threads) fill(z);
        });
    for (auto& t : pool) t.join();
}

// The amplitudes of a dims volume, each stored as encode(amplitude).
template <typename Voxel, typename Encode>
std::vector<Voxel> volumeOf(glm::ivec3 dims, Encode encode) {
    std::vector<Voxel> v(static_cast<std::size_t>(dims.x) * dims.y * dims.z);
    parallelSlices(dims.z, [&](int z) {
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                v[(static_cast<std::size_t>(z) * dims.y + y) * dims.x + x] =
                    encode(amplitudeAt(x, y, z, dims));
    });
    return v;
}

inline std::vector<uint8_t> volumeU8(glm::ivec3 dims) {
    return volumeOf<uint8_t>(
        dims, [](float a) { return static_cast<uint8_t>(std::lround(127.5f + 127.5f * a)); });
}

inline std::vector<float> volumeF32(glm::ivec3 dims) {
    return volumeOf<float>(dims, [](float a) { return a; });
}

// Red-white-blue with near-zero amplitudes transparent, as a function of amplitude s ∈ [−1, 1].
inline std::array<float, 4> seismicColour(float s, float opacity) {
    const float a = std::fabs(s) < 0.3f ? 0.0f : opacity * (std::fabs(s) - 0.3f) / 0.7f;
    return {s > 0 ? 0.55f + 0.45f * s : 1.0f + 0.8f * s, 1.0f - 0.8f * std::fabs(s),
            s < 0 ? 0.55f - 0.45f * s : 1.0f - 0.8f * s, a};
}

inline TransferTable tableU8(float opacity = 0.25f) {
    TransferTable t;
    t.entries.resize(256);
    for (int c = 0; c < 256; ++c)
        t.entries[static_cast<std::size_t>(c)] = seismicColour((c - 127.5f) / 127.5f, opacity);
    return t;
}

inline TransferTable tableF32(int entries = 1024, float opacity = 0.25f) {
    TransferTable t;
    t.entries.resize(static_cast<std::size_t>(entries));
    for (int i = 0; i < entries; ++i)
        t.entries[static_cast<std::size_t>(i)] =
            seismicColour(-1.0f + 2.0f * i / (entries - 1), opacity);
    t.valueMin = -1.0f;
    t.valueMax = 1.0f;
    return t;
}

inline Camera viewing(glm::ivec3 dims, float azimuth, float elevation, bool orthographic) {
    Camera c;
    c.azimuthDegrees = azimuth;
    c.elevationDegrees = elevation;
    c.orthographic = orthographic;
    c.frame(glm::vec3(0.0f), 0.5f * glm::length(glm::vec3(dims)));
    return c;
}

// Seismic volumes are shown with samples (axis 0) running down: storage axis 0 → world −Y,
// axis 1 → world X, axis 2 → world Z.
inline glm::mat4 seismicPlacement(glm::ivec3 dims) {
    const glm::mat3 axes(glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, 1));
    return centredVoxelToWorld(dims, glm::vec3(1.0f), axes);
}

}  // namespace penumbra::render::scenes
