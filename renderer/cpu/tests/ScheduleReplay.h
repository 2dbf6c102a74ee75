#pragma once

// What the host replays of the schedules share: a one-thread team, the device's ray operations
// done with the CPU renderer's sampling (exact trilinear weights), so that a replay that follows
// the schedule must give the CPU renderer's image bit for bit, the views they are checked on and
// the comparison.
#include <cstddef>
#include <vector>

#include "SceneBuilders.h"
#include "VolumeSampler.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/OcclusionBatch.h"

namespace penumbra::render::test {

struct SerialTeam {
    template <typename Body>
    void forEach(int n, const Body& body) const {
        for (int i = 0; i < n; ++i) body(i);
    }
    void sync() const {}
    bool all(bool value) const { return value; }  // one thread: its value is everybody's
};

struct HostRayOps {
    const FrameConstants& f;
    const std::vector<Float4>& table;
    VolumeSampler<uint8_t, CpuRenderer::Weights::Exact> sampler;

    bool summaries = true;  // as the CUDA set-up kernel stores them, or none

    RaySetup ray(int x, int y) const { return setupRay(f, x, y); }
    bool summary(int x, int y, RaySummary& s) const {
        if (summaries) s = summariseRay(f, setupRay(f, x, y));
        return summaries;
    }
    Float4 sample(const RaySetup& r, int k) const {
        return classify(table.data(), f.tfCount,
                        sampler(samplePosition(r, k)) * f.tfScale + f.tfOffset);
    }
    float hit(RayAccumulator& acc, const RaySetup& r, int, int, float visibility) const {
        const float value = sampler(positionAtStep(r, r.hitStep));
        return compositePlane(acc, table.data() + f.planeTableOffset, f.tfCount,
                              value * f.tfScale + f.tfOffset, f.ambient, visibility);
    }
};

// The host's ray operations on a prepared frame of a scene's uint8 volume (the frame must outlive
// them: they refer to its constants and table).
inline HostRayOps hostRayOps(const Scene& scene, const PreparedFrame& prepared, bool summaries) {
    const VolumeView& v = scene.volume;
    return {prepared.constants,
            prepared.table,
            {static_cast<const uint8_t*>(v.voxels), v.dims.x, v.dims.y, v.dims.z, v.dims.x,
             static_cast<std::ptrdiff_t>(v.dims.x) * v.dims.y},
            summaries};
}

// The views every schedule is checked on: oblique and steep, orthographic with slice planes,
// close enough that the taps reach more than one pixel, Δb = 1 to 4, and a light tilted 35° from
// the view (its footprint shifted towards the light: the shifted stencil, and 8 taps that reach
// further on one side).
struct ReplayView {
    float azimuth, elevation;
    bool ortho;
    float distanceScale;
    int interval;
    bool planes;
    bool tilted = false;
};
inline constexpr ReplayView kReplayViews[] = {
    {30, 20, false, 1.0f, 1, false},       {200, -35, false, 1.0f, 2, false},
    {90, 60, true, 1.0f, 1, true},         {60, 35, false, 0.45f, 1, false},
    {300, 10, false, 0.8f, 4, false},      {120, 25, true, 1.0f, 3, true},
    {30, 20, false, 1.0f, 1, false, true}, {300, 10, false, 0.8f, 4, true, true}};

// Sets the fixture's camera, Δb, slice planes and light to a view.
inline void applyView(OcclusionFixture& fx, const ReplayView& v) {
    fx.view(v.azimuth, v.elevation, v.ortho, v.distanceScale);
    fx.scene.params.occlusionInterval = v.interval;
    fx.scene.planes.clear();
    if (v.planes) fx.scene.planes = {{0, 20.5f}, {2, 11.0f}};
    fx.scene.params.light =
        v.tilted ? glm::vec3(-0.4056f, 0.4056f, 0.8192f) : glm::vec3(0.0f, 0.0f, 1.0f);
}

// A replay's accumulators (row-major over the image) as the image.
inline Image imageOf(const std::vector<Float4>& accumulators, int width, int height) {
    Image image;
    image.resize(width, height);
    for (std::size_t i = 0; i < accumulators.size(); ++i) {
        const Float4 p = accumulators[i];
        image.pixels[i] = glm::vec4(p.x, p.y, p.z, p.w);
    }
    return image;
}

// The CPU renderer's image of a scene (one thread), what every replay is compared with.
inline Image cpuImage(const Scene& scene, int width, int height) {
    Image image;
    image.resize(width, height);
    CpuRenderer(1).render(scene, image);
    return image;
}

// Pixels that differ in any channel (a replay of a schedule must give none).
inline std::size_t differingPixels(const Image& a, const Image& b) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) n += a.pixels[i] != b.pixels[i];
    return n;
}

}  // namespace penumbra::render::test
