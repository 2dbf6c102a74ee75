#pragma once

// Scenes shared by the GPU parity test and the GPU benchmark: the procedural seismic scene of
// SeismicScene.h and a horizon-like surface. Only the renderer and GLM are used, so this builds on
// the GPU machine from the carried tree.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "penumbra/render/ImageDifference.h"
#include "penumbra/render/Scene.h"
#include "penumbra/render/SeismicScene.h"

namespace penumbra::render::gpu {

using namespace penumbra::render::scenes;

// The procedural seismic volume of `dims` in `format` (its voxels, or null for a streamed or
// empty scene), placed and classified as every GPU test does, seen from azimuth 30° and
// elevation 20° in perspective, with directional occlusion.
inline Scene seismicTestScene(glm::ivec3 dims, VoxelFormat format, const void* voxels = nullptr) {
    Scene scene;
    scene.volume.dims = dims;
    scene.volume.voxelToWorld = seismicPlacement(dims);
    scene.volume.format = format;
    scene.volume.voxels = voxels;
    scene.transfer = format == VoxelFormat::UInt8 ? tableU8() : tableF32();
    scene.camera = viewing(dims, 30.0f, 20.0f, false);
    scene.params.shading = Shading::DirectionalOcclusion;
    return scene;
}

// A horizon-like surface over axes 1 and 2: a gentle dome with a hole (heights along axis 0).
struct TestSurface {
    std::vector<float> heights;
    std::vector<uint8_t> colours;
    HeightFieldSurface view() const { return {heights.data(), colours.data(), 20.0f, 60.0f, 1}; }
};

inline TestSurface testSurface(glm::ivec3 dims) {
    TestSurface s;
    const std::size_t cells = static_cast<std::size_t>(dims.y) * dims.z;
    s.heights.resize(cells);
    s.colours.resize(3 * cells);
    for (int v = 0; v < dims.z; ++v)
        for (int u = 0; u < dims.y; ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * dims.y + u;
            const float du = (u - 0.6f * dims.y) / dims.y, dv = (v - 0.4f * dims.z) / dims.z;
            const bool hole = (u - 20) * (u - 20) + (v - 50) * (v - 50) < 64;
            s.heights[i] = hole ? NAN : 20.0f + 40.0f * (du * du + dv * dv);
            s.colours[3 * i] = static_cast<uint8_t>(40 + 3 * u % 200);
            s.colours[3 * i + 1] = static_cast<uint8_t>(200 - v);
            s.colours[3 * i + 2] = 90;
        }
    return s;
}

}  // namespace penumbra::render::gpu
