#pragma once

#include <string>
#include "penumbra/render/Export.h"

#include "penumbra/render/Renderer.h"

namespace penumbra::render {

// A backend's check against the CPU oracle before its images are trusted. Five small built-in
// scenes, 64×48 pixels of the procedural seismic volume of SeismicScene.h at 40×36×32:
// - emission-absorption;
// - directional occlusion at Δb = 1, perspective, with three slice planes;
// - at Δb = 2, orthographic;
// - at Δb = 1 on the same volume in float32;
// - at Δb = 1 under a light tilted 35° from the view (docs/renderer.md, "Light direction").
// Each is compared per channel with the CPU renderer's image within the parity tolerance
// (ImageDifference.h). A few milliseconds on either backend.
struct PENUMBRA_RENDER_EXPORT SelfCheckResult {
    bool passed = false;
    // What was compared and the largest difference, or the first scene outside the tolerance
    // (or the render's error) and by how much.
    std::string summary;
};

// Throws nothing: a render that throws is a failed check, with its message in the summary.
PENUMBRA_RENDER_EXPORT SelfCheckResult checkAgainstCpu(Renderer& candidate);

}  // namespace penumbra::render
