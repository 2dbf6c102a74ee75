#pragma once

#include <string>
#include "penumbra/render/Export.h"

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

// A backend's check against the CPU oracle before its images are trusted. Four small built-in
// scenes, 64×48 pixels of the procedural seismic volume of SeismicScene.h at 40×36×32:
// - emission-absorption;
// - directional occlusion at Δb = 1, perspective, with three slice planes;
// - at Δb = 2, orthographic;
// - at Δb = 1 on the same volume in float32.
// Each is compared per channel with the CPU renderer's image within the parity tolerance
// (ImageDifference.h). A few milliseconds on either backend.
struct PENUMBRA_RENDER_EXPORT SelfCheckResult {
    bool passed = false;
    // What was compared and the largest difference, or the first scene outside the tolerance
    // (or the render's error) and by how much.
    std::string summary;
};

PENUMBRA_RENDER_EXPORT SelfCheckResult checkAgainstCpu(Renderer& candidate);

}  // namespace penumbra::render
