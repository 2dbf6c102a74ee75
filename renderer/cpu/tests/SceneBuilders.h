#pragma once

// Small scenes with known answers for the renderer tests.
#include <cmath>
#include <cstdint>
#include <vector>

#include "penumbra/render/Scene.h"

namespace penumbra::render::test {

// An orthographic camera looking down −Z at the origin (azimuth 0, elevation 0), whose near plane
// lies at world z = eyeZ − near.
inline Camera axisCamera(float eyeZ, float nearPlane, float height, bool orthographic = true) {
    Camera c;
    c.target = {0.0f, 0.0f, 0.0f};
    c.azimuthDegrees = 0.0f;
    c.elevationDegrees = 0.0f;
    c.distance = eyeZ;
    c.orthographic = orthographic;
    c.orthographicHeight = height;
    c.fieldOfViewDegrees = 30.0f;
    c.nearPlane = nearPlane;
    c.farPlane = eyeZ + 100.0f;
    return c;
}

// A 256-entry table whose code c has constant colour and opacity alphaOf(c).
template <typename AlphaOf>
TransferTable codeTable(AlphaOf alphaOf, float r = 1.0f, float g = 1.0f, float b = 1.0f) {
    TransferTable t;
    t.entries.resize(256);
    for (int c = 0; c < 256; ++c) t.entries[static_cast<std::size_t>(c)] = {r, g, b, alphaOf(c)};
    return t;
}

// A deterministic, noisy layered test volume (uint8) with some structure for property tests.
inline std::vector<uint8_t> layeredVolume(glm::ivec3 dims, uint32_t seed = 1) {
    std::vector<uint8_t> v(static_cast<std::size_t>(dims.x) * dims.y * dims.z);
    uint32_t state = seed * 2654435761u + 1u;
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x) {
                state = state * 1664525u + 1013904223u;
                const float layer =
                    std::sin(0.45f * x + 0.08f * y + 0.05f * z * std::sin(0.1f * y));
                const float noise = static_cast<float>(state >> 24) / 255.0f - 0.5f;
                const float value = 127.5f + 110.0f * layer + 30.0f * noise;
                v[(static_cast<std::size_t>(z) * dims.y + y) * dims.x + x] =
                    static_cast<uint8_t>(std::fmin(255.0f, std::fmax(0.0f, value)));
            }
    return v;
}

inline TransferTable seismicLikeTable() {
    // Opaque-ish at both extremes, transparent near the middle (like "hide zero").
    TransferTable t;
    t.entries.resize(256);
    for (int c = 0; c < 256; ++c) {
        const float s = (c - 127.5f) / 127.5f;
        const float a = std::fabs(s) < 0.3f ? 0.0f : 0.25f * (std::fabs(s) - 0.3f) / 0.7f;
        t.entries[static_cast<std::size_t>(c)] = {
            s > 0 ? 0.9f : 0.2f, 0.5f + 0.4f * (1 - std::fabs(s)), s < 0 ? 0.9f : 0.2f, a};
    }
    return t;
}

// A 48×40×36 layered volume (layers drawn from `seed`) for directional occlusion, viewed from any
// direction with the whole volume in frame (distanceScale < 1 comes closer, so that the occlusion
// taps reach further on screen).
struct OcclusionFixture {
    glm::ivec3 dims{48, 40, 36};
    std::vector<uint8_t> voxels;
    Scene scene;
    explicit OcclusionFixture(uint32_t seed = 7) : voxels(layeredVolume(dims, seed)) {
        scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                        centredVoxelToWorld(dims, glm::vec3(1.0f))};
        scene.transfer = seismicLikeTable();
        scene.params.shading = Shading::DirectionalOcclusion;
    }
    void view(float azimuth, float elevation, bool ortho, float distanceScale = 1.0f) {
        const float radius = 0.5f * glm::length(glm::vec3(dims));
        scene.camera.frame(glm::vec3(0.0f), radius);
        scene.camera.distance *= distanceScale;
        scene.camera.azimuthDegrees = azimuth;
        scene.camera.elevationDegrees = elevation;
        scene.camera.orthographic = ortho;
        scene.camera.fitClipPlanes(glm::vec3(0.0f), radius);
    }
};

}  // namespace penumbra::render::test
