#pragma once

// The CPU backend's volume sampling (also used by the tests that replay the CUDA schedule on the
// host).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/Vec.h"

namespace penumbra::render {

// Trilinear interpolation with clamp-to-edge addressing, voxel centres at integer coordinates:
// what a CUDA 3D texture with linear filtering computes, in full float precision. uint8 codes are
// read as normalised values code / 255, like cudaReadModeNormalizedFloat.
template <typename Voxel, CpuRenderer::Weights Mode>
struct VolumeSampler {
    const Voxel* voxels;
    int nx, ny, nz;
    std::ptrdiff_t strideY, strideZ;

    static float load(const Voxel* p) {
        if constexpr (std::is_same_v<Voxel, uint8_t>)
            return static_cast<float>(*p) * (1.0f / 255.0f);
        else
            return *p;
    }

    static float weight(float f) {
        if constexpr (Mode == CpuRenderer::Weights::Fixed8Truncate)
            return std::floor(f * 256.0f) / 256.0f;
        if constexpr (Mode == CpuRenderer::Weights::Fixed8Round)
            return std::round(f * 256.0f) / 256.0f;
        return f;
    }

    float operator()(Float3 u) const {
        const float x = clampf(u.x, 0.0f, static_cast<float>(nx - 1));
        const float y = clampf(u.y, 0.0f, static_cast<float>(ny - 1));
        const float z = clampf(u.z, 0.0f, static_cast<float>(nz - 1));
        const int x0 = static_cast<int>(x), y0 = static_cast<int>(y), z0 = static_cast<int>(z);
        const std::ptrdiff_t dx = x0 + 1 < nx ? 1 : 0;
        const std::ptrdiff_t dy = y0 + 1 < ny ? strideY : 0;
        const std::ptrdiff_t dz = z0 + 1 < nz ? strideZ : 0;
        const float fx = weight(x - static_cast<float>(x0)),
                    fy = weight(y - static_cast<float>(y0)),
                    fz = weight(z - static_cast<float>(z0));
        const Voxel* p = voxels + x0 + y0 * strideY + z0 * strideZ;
        const float c00 = lerp(load(p), load(p + dx), fx);
        const float c10 = lerp(load(p + dy), load(p + dy + dx), fx);
        const float c01 = lerp(load(p + dz), load(p + dz + dx), fx);
        const float c11 = lerp(load(p + dz + dy), load(p + dz + dy + dx), fx);
        return lerp(lerp(c00, c10, fy), lerp(c01, c11, fy), fz);
    }
};

}  // namespace penumbra::render
