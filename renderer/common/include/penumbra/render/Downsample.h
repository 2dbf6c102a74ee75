#pragma once

#include <cstdint>
#include <vector>

#include "penumbra/render/Scene.h"

namespace penumbra::render {

// A copy of a volume reduced by `factor` along every axis (box filter: the mean of each
// factor³ block, partial blocks at the far edges averaged over what they hold), placed so that it
// covers the same world box. For volumes that do not fit in device memory.
struct DownsampledVolume {
    std::vector<uint8_t> u8;
    std::vector<float> f32;
    VolumeView view;
};

DownsampledVolume downsampleVolume(const VolumeView& volume, int factor);

}  // namespace penumbra::render
