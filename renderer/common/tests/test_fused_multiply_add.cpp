// The ray setup decides whole step indices (a ray's first and last sample, its slice plane's
// step) from products and sums, so the two backends must round them alike. nvcc fuses a·b + c
// into one FMA by default; with the products fused, a ray's first sample moved by one step in 3
// of 2 073 600 pixels of the 3D view (up to 0.115 in a colour channel: the parity failure of
// gpu_view3d on the H100). Here the setup compiled with FMA allowed must equal the oracle's bit
// for bit in every pixel of that view's geometry.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "../../cpu/tests/SceneBuilders.h"
#include "FusedRaySetup.h"
#include "penumbra/render/Frame.h"

namespace penumbra::render::test {
namespace {

bool sameBits(float a, float b) {
    return std::memcmp(&a, &b, sizeof a) == 0;
}

bool sameSetup(const RaySetup& a, const RaySetup& b) {
    return a.kBegin == b.kBegin && a.kEnd == b.kEnd && a.kHit == b.kHit &&
           a.hitSurface == b.hitSurface && sameBits(a.hitStep, b.hitStep) &&
           sameBits(a.originVoxel.x, b.originVoxel.x) &&
           sameBits(a.originVoxel.y, b.originVoxel.y) &&
           sameBits(a.originVoxel.z, b.originVoxel.z) && sameBits(a.stepVoxel.x, b.stepVoxel.x) &&
           sameBits(a.stepVoxel.y, b.stepVoxel.y) && sameBits(a.stepVoxel.z, b.stepVoxel.z) &&
           sameBits(a.zEye0, b.zEye0) && sameBits(a.zEyeStep, b.zEyeStep);
}

// Why the fused build cannot run here, or null.
const char* withoutFma() {
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__i386__))
    if (!__builtin_cpu_supports("fma")) return "this CPU has no FMA";
#endif
    return fusedSetupCompiledWithFma() ? nullptr : "built without FMA instructions";
}

// A blank volume of `dims` (only its geometry matters here), seen as gpu_view3d sees the demo:
// perspective, azimuth 120°, elevation 40°.
OcclusionFixture viewedVolume(glm::ivec3 dims) {
    OcclusionFixture fx;
    fx.dims = dims;
    fx.voxels.assign(static_cast<std::size_t>(dims.x) * dims.y * dims.z, 0);
    fx.scene.volume = {fx.voxels.data(), VoxelFormat::UInt8, fx.dims,
                       centredVoxelToWorld(fx.dims, glm::vec3(1.0f))};
    fx.view(120.0f, 40.0f, false);
    return fx;
}

}  // namespace

TEST(FusedMultiplyAdd, RaySetupRoundsAsTheOracleDoes) {
    if (const char* reason = withoutFma()) GTEST_SKIP() << reason;
    // gpu_view3d's view: a 256³ survey, three slice planes, 1920 × 1080.
    OcclusionFixture fx = viewedVolume({256, 256, 256});
    fx.scene.planes = {{0, 127.5f}, {1, 101.0f}, {2, 140.25f}};
    const int width = 1920, height = 1080;
    const PreparedFrame prepared = prepareFrame(fx.scene, width, height);
    int64_t differing = 0, firstStepMoved = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const RaySetup oracle = setupRay(prepared.constants, x, y);
            const RaySetup fused = setupRayWithFusedMultiplyAdd(prepared.constants, x, y);
            if (!sameSetup(oracle, fused)) ++differing;
            if (oracle.kBegin <= oracle.kEnd && oracle.kBegin != fused.kBegin) ++firstStepMoved;
        }
    EXPECT_EQ(differing, 0) << firstStepMoved << " rays with their first sample moved";
}

// The same for an arbitrary line's curtain: where a ray meets a wall decides its stop step.
TEST(FusedMultiplyAdd, CurtainCrossingsRoundAsTheOracleDoes) {
    if (const char* reason = withoutFma()) GTEST_SKIP() << reason;
    OcclusionFixture fx = viewedVolume({256, 256, 256});
    fx.scene.curtain = {{10.0f, 20.0f, 200.5f, 90.25f},
                        {200.5f, 90.25f, 150.0f, 240.0f},
                        {150.0f, 240.0f, 30.0f, 230.0f}};
    const int width = 960, height = 540;
    const PreparedFrame prepared = prepareFrame(fx.scene, width, height);
    int64_t differing = 0, hits = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const RaySetup oracle = setupRay(prepared.constants, x, y);
            const RaySetup fused = setupRayWithFusedMultiplyAdd(prepared.constants, x, y);
            differing += !sameSetup(oracle, fused);
            hits += oracle.kHit != kNoHit;
        }
    EXPECT_GT(hits, width * height / 10);
    EXPECT_EQ(differing, 0);
}

// The same for horizons: the crossing of a ray with a height field decides the step at which the
// ray stops (kHit), and the cell whose colour it shows.
TEST(FusedMultiplyAdd, HorizonCrossingsRoundAsTheOracleDoes) {
    if (const char* reason = withoutFma()) GTEST_SKIP() << reason;
    OcclusionFixture fx = viewedVolume({128, 160, 144});
    // A folded horizon over the whole survey, heights along axis 0.
    std::vector<float> heights(static_cast<std::size_t>(fx.dims.y) * fx.dims.z);
    std::vector<uint8_t> colours(heights.size() * 3);
    for (int v = 0; v < fx.dims.z; ++v)
        for (int u = 0; u < fx.dims.y; ++u) {
            const std::size_t i = static_cast<std::size_t>(v) * fx.dims.y + u;
            heights[i] = 64.0f + 20.0f * std::sin(0.07f * u) * std::cos(0.05f * v);
            colours[3 * i] = static_cast<uint8_t>(u), colours[3 * i + 1] = static_cast<uint8_t>(v);
            colours[3 * i + 2] = 200;
        }
    fx.scene.surfaces = {HeightFieldSurface{heights.data(), colours.data(), 44.0f, 84.0f, 1}};
    fx.scene.params.step = 0.7f;  // a step whose multiples are inexact, as the crossing search's
    const int width = 480, height = 270;
    const PreparedFrame prepared = prepareFrame(fx.scene, width, height);
    SurfaceSet set{};
    set.count = 1;
    set.surface[0] = {heights.data(), colours.data(), fx.dims.y, fx.dims.z, 44.0f, 84.0f};
    int64_t hits = 0, differing = 0, stepMoved = 0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const SurfaceHit oracle = intersectSurfaces(prepared.constants, set, x, y);
            const SurfaceHit fused =
                intersectSurfacesWithFusedMultiplyAdd(prepared.constants, set, x, y);
            hits += oracle.t != kNoSurface;
            const RaySetup a = setupRay(prepared.constants, x, y, oracle.t);
            const RaySetup b = setupRayWithFusedMultiplyAdd(prepared.constants, x, y, fused.t);
            if (!sameBits(oracle.t, fused.t) || !sameSetup(a, b)) ++differing;
            if (a.kHit != b.kHit) ++stepMoved;
        }
    EXPECT_GT(hits, width * height / 10);  // the horizon is in view
    EXPECT_EQ(differing, 0) << stepMoved << " rays stopping at another step";
}

}  // namespace penumbra::render::test
