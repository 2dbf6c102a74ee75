#pragma once

#include <cstdint>
#include <vector>
#include "penumbra/render/Export.h"

#include "penumbra/render/Scene.h"

namespace penumbra::render {

// A copy of a volume reduced by `factor` along every axis (box filter: the mean of each
// factor³ block, partial blocks at the far edges averaged over what they hold), placed so that it
// covers the same world box. For volumes that do not fit in device memory.
struct PENUMBRA_RENDER_EXPORT DownsampledVolume {
    std::vector<uint8_t> u8;
    std::vector<float> f32;
    VolumeView view;
};

// Throws RenderError for a factor below 1 or a volume without voxels in memory.
PENUMBRA_RENDER_EXPORT DownsampledVolume downsampleVolume(const VolumeView& volume, int factor);

// Every other voxel along storage axes 1 and 2 and every voxel along axis 0: voxel (x, j, k) of
// the copy is voxel (x, 2j, 2k) (the CPU renderer's coarse level for interactive frames). Not a
// box filter, and nothing dropped along axis 0: seismic reflectors are a few samples thick, and
// averaging or dropping samples shifted the preview's colours against the final frame (the
// transfer function is set on the amplitudes). The view keeps the volume's voxelToWorld: the
// caller maps coordinates.
PENUMBRA_RENDER_EXPORT DownsampledVolume everyOtherTrace(const VolumeView& volume);

}  // namespace penumbra::render
