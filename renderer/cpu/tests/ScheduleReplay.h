#pragma once

// What the host replays of the CUDA renderer's schedules share: a one-thread team, and the
// device's ray operations done with the CPU renderer's sampling (exact trilinear weights), so that
// a replay that follows the schedule must give the CPU renderer's image bit for bit.
#include <vector>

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

}  // namespace penumbra::render::test
