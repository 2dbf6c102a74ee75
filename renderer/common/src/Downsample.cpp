#include "penumbra/render/Downsample.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include "penumbra/render/Renderer.h"

namespace penumbra::render {
namespace {

template <typename Voxel>
void reduce(const Voxel* in, glm::ivec3 dims, int factor, Voxel* out, glm::ivec3 outDims) {
    const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
    std::vector<std::thread> pool;
    for (unsigned t = 0; t < threads; ++t)
        pool.emplace_back([&, t] {
            for (int z = static_cast<int>(t); z < outDims.z; z += static_cast<int>(threads))
                for (int y = 0; y < outDims.y; ++y)
                    for (int x = 0; x < outDims.x; ++x) {
                        double sum = 0.0;
                        int count = 0;
                        for (int dz = 0; dz < factor && z * factor + dz < dims.z; ++dz)
                            for (int dy = 0; dy < factor && y * factor + dy < dims.y; ++dy)
                                for (int dx = 0; dx < factor && x * factor + dx < dims.x; ++dx) {
                                    sum += in[(static_cast<std::size_t>(z * factor + dz) * dims.y +
                                               (y * factor + dy)) *
                                                  dims.x +
                                              (x * factor + dx)];
                                    ++count;
                                }
                        const double mean = sum / count;
                        out[(static_cast<std::size_t>(z) * outDims.y + y) * outDims.x + x] =
                            std::is_same_v<Voxel, uint8_t> ? static_cast<Voxel>(std::lround(mean))
                                                           : static_cast<Voxel>(mean);
                    }
        });
    for (auto& t : pool) t.join();
}

// A copy of `volume` of outDims voxels, filled by fill(in, out) for its voxel type; the view
// otherwise as the volume's.
template <typename Fill>
DownsampledVolume reducedCopy(const VolumeView& volume, glm::ivec3 outDims, Fill fill) {
    DownsampledVolume d;
    d.view = volume;
    d.view.dims = outDims;
    const std::size_t n = static_cast<std::size_t>(outDims.x) * outDims.y * outDims.z;
    if (volume.format == VoxelFormat::UInt8) {
        d.u8.resize(n);
        fill(static_cast<const uint8_t*>(volume.voxels), d.u8.data());
        d.view.voxels = d.u8.data();
    } else {
        d.f32.resize(n);
        fill(static_cast<const float*>(volume.voxels), d.f32.data());
        d.view.voxels = d.f32.data();
    }
    return d;
}

}  // namespace

DownsampledVolume everyOtherTrace(const VolumeView& volume) {
    if (!volume.voxels) throw RenderError("everyOtherTrace: no volume");
    const glm::ivec3 dims = volume.dims;
    const glm::ivec3 outDims{dims.x, (dims.y + 1) / 2, (dims.z + 1) / 2};
    return reducedCopy(volume, outDims, [&](const auto* in, auto* out) {
        for (int z = 0; z < outDims.z; ++z)
            for (int y = 0; y < outDims.y; ++y) {
                const auto* row = in + (static_cast<std::size_t>(2 * z) * dims.y + 2 * y) * dims.x;
                std::copy(row, row + dims.x,
                          out + (static_cast<std::size_t>(z) * outDims.y + y) * outDims.x);
            }
    });
}

DownsampledVolume downsampleVolume(const VolumeView& volume, int factor) {
    if (factor < 1) throw RenderError("downsample factor must be at least 1");
    if (!volume.voxels) throw RenderError("downsample: no volume");
    const glm::ivec3 outDims = (volume.dims + factor - 1) / factor;
    DownsampledVolume d = reducedCopy(volume, outDims, [&](const auto* in, auto* out) {
        reduce(in, volume.dims, factor, out, outDims);
    });
    // Keep the world box: the new voxel i covers old voxels [i·f, (i+1)·f), centred at
    // i·f + (f − 1)/2 (partial blocks at the far end are stretched slightly; the box edges hold).
    const glm::vec3 scale = (glm::vec3(volume.dims)) / glm::vec3(outDims);
    glm::mat4 toOld(1.0f);
    toOld[0][0] = scale.x;
    toOld[1][1] = scale.y;
    toOld[2][2] = scale.z;
    toOld[3] = glm::vec4(0.5f * scale - 0.5f, 1.0f);
    d.view.voxelToWorld = volume.voxelToWorld * toOld;
    d.view.revision = volume.revision ^ (0x9e3779b97f4a7c15ull * static_cast<uint64_t>(factor));
    return d;
}

}  // namespace penumbra::render
