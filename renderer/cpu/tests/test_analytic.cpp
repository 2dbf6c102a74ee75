// Analytic cases of the ray caster: results known in closed form.
#include <gtest/gtest.h>

#include <cmath>

#include "SceneBuilders.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/Frame.h"
#include "penumbra/render/RayMath.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

// A uniform slab 20 voxels deep along Z seen head-on: box z ∈ [−10, 10] in world units, near
// plane at z = 14.75, so with Δt = 1 the samples are t = 5 … 24 (20 of them), and the box faces
// fall half-way between samples (no sample count is ambiguous).
Scene uniformSlab(std::vector<uint8_t>& voxels, float alpha, float step) {
    const glm::ivec3 dims{8, 8, 20};
    voxels.assign(static_cast<std::size_t>(dims.x) * dims.y * dims.z, 200);
    Scene scene;
    scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                    centredVoxelToWorld(dims, glm::vec3(1.0f))};
    scene.transfer = codeTable([&](int c) { return c == 200 ? alpha : 0.0f; }, 0.8f, 0.6f, 0.4f);
    scene.camera = axisCamera(30.0f, 15.25f, 4.0f);
    scene.params.step = step;
    scene.params.referenceStep = 1.0f;
    scene.params.earlyTermination = false;
    scene.params.ambient = 1.0f;
    return scene;
}

}  // namespace

TEST(Analytic, UniformSlabEmissionAbsorptionMatchesClosedForm) {
    for (float step : {1.0f, 0.5f, 0.25f}) {
        std::vector<uint8_t> voxels;
        const float alpha = 0.05f;
        Scene scene = uniformSlab(voxels, alpha, step);
        scene.params.shading = Shading::EmissionAbsorption;
        CpuRenderer renderer(2);
        Image image;
        image.resize(16, 16);
        renderer.render(scene, image);
        // N samples of α' = 1 − (1 − α)^(Δt/Δt₀) give 1 − (1 − α')^N = 1 − (1 − α)^(N·Δt).
        const int n = static_cast<int>(std::lround(20.0f / step));
        const double expectedAlpha = 1.0 - std::pow(1.0 - alpha, n * step);
        const glm::vec4 p = image.at(8, 8);
        EXPECT_NEAR(p.a, expectedAlpha, 1e-4) << "step " << step;
        // Colour is emitted in proportion to the opacity gained: C = c · A · L_ambient.
        EXPECT_NEAR(p.r, 0.8 * expectedAlpha, 1e-4);
        EXPECT_NEAR(p.b, 0.4 * expectedAlpha, 1e-4);
    }
}

TEST(Analytic, DirectionalOcclusionWithIntervalBeyondDepthIsEmissionAbsorption) {
    const glm::ivec3 dims{40, 36, 32};
    auto voxels = layeredVolume(dims, 3);
    Scene scene;
    scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                    centredVoxelToWorld(dims, glm::vec3(1.0f))};
    scene.transfer = seismicLikeTable();
    scene.camera.frame(glm::vec3(0.0f), 32.0f);
    scene.camera.azimuthDegrees = 35.0f;
    scene.camera.elevationDegrees = 20.0f;
    scene.camera.fitClipPlanes(glm::vec3(0.0f), 32.0f);
    CpuRenderer renderer(2);
    Image ea, doImage;
    ea.resize(48, 40);
    doImage.resize(48, 40);
    scene.params.shading = Shading::EmissionAbsorption;
    renderer.render(scene, ea);
    scene.params.shading = Shading::DirectionalOcclusion;
    scene.params.occlusionInterval =
        100000;  // one interval: the buffer is never updated in the volume
    renderer.render(scene, doImage);
    ASSERT_EQ(ea.pixels.size(), doImage.pixels.size());
    int lit = 0;
    for (std::size_t i = 0; i < ea.pixels.size(); ++i) {
        ASSERT_EQ(ea.pixels[i], doImage.pixels[i]) << "pixel " << i;  // bit for bit
        lit += ea.pixels[i].a > 0.05f;
    }
    EXPECT_GT(lit, 200);
}

TEST(Analytic, ZeroConeAngleAttenuatesByOwnTransmittanceAtIntervalStarts) {
    // θ = 0: every tap reads the pixel itself, so V over interval m is the ray's own
    // transmittance at the start of m, Π(1 − α') over its earlier samples.
    for (int interval : {1, 3, 7}) {
        std::vector<uint8_t> voxels;
        const float alpha = 0.06f;
        Scene scene = uniformSlab(voxels, alpha, 1.0f);
        scene.params.shading = Shading::DirectionalOcclusion;
        scene.params.coneAngleDegrees = 0.0f;
        scene.params.occlusionInterval = interval;
        const PreparedFrame frame = prepareFrame(scene, 16, 16);
        CpuRenderer renderer(2);
        Image image;
        image.resize(16, 16);
        renderer.render(scene, image);
        const int kFirst = frame.constants.kFirst;
        double accumulated = 0.0, colour = 0.0, transmittanceAtIntervalStart = 1.0,
               transmittance = 1.0;
        int currentInterval = -1;
        for (int k = 5; k <= 24; ++k) {
            const int m = (k - kFirst) / interval;
            if (m != currentInterval) {
                currentInterval = m;
                transmittanceAtIntervalStart = transmittance;
            }
            const double w = (1.0 - accumulated) * alpha;
            colour += 0.8 * w * transmittanceAtIntervalStart;
            accumulated += w;
            transmittance *= 1.0 - alpha;
        }
        const glm::vec4 p = image.at(8, 8);
        EXPECT_NEAR(p.a, accumulated, 1e-5) << "Δb " << interval;
        EXPECT_NEAR(p.r, colour, 1e-5) << "Δb " << interval;
        if (interval == 1) {
            // Δb = 1: V at sample k is (1 − α)^(k − 5), so C = c · Σ α(1 − α)^(2j).
            double closed = 0.0;
            for (int j = 0; j < 20; ++j) closed += 0.8 * alpha * std::pow(1.0 - alpha, 2 * j);
            EXPECT_NEAR(p.r, closed, 1e-5);
        }
    }
}

TEST(Analytic, OpaquePlateShadowsOnlyWithinTheConeFootprint) {
    // Float32 volume 128×128×40 (x, y, z), seen head-on along −Z with an orthographic camera of
    // one pixel per voxel. Empty in front, an opaque plate over x, y ∈ [56, 72) at z = 36..37
    // (nearest the eye), a faint uniform medium behind it (z ≤ 30).
    const glm::ivec3 dims{128, 128, 40};
    const int lo = 56, hi = 72;
    auto build = [&](bool withPlate) {
        std::vector<float> v(static_cast<std::size_t>(dims.x) * dims.y * dims.z, 0.0f);
        for (int z = 0; z < dims.z; ++z)
            for (int y = 0; y < dims.y; ++y)
                for (int x = 0; x < dims.x; ++x) {
                    float value = z <= 30 ? 0.5f : 0.0f;
                    if (withPlate && z >= 36 && z <= 37 && x >= lo && x < hi && y >= lo && y < hi)
                        value = 1.0f;
                    v[(static_cast<std::size_t>(z) * dims.y + y) * dims.x + x] = value;
                }
        return v;
    };
    const auto plain = build(false), plated = build(true);
    Scene scene;
    scene.volume = {plain.data(), VoxelFormat::Float32, dims,
                    centredVoxelToWorld(dims, glm::vec3(1.0f))};
    scene.transfer.entries = {{1, 1, 1, 0.0f}, {1, 1, 1, 0.04f}, {1, 1, 1, 1.0f}};
    scene.transfer.valueMin = 0.0f;
    scene.transfer.valueMax = 1.0f;
    scene.camera = axisCamera(60.0f, 30.25f, 128.0f);  // near plane at z = 29.75, box front at 19.5
    scene.params.shading = Shading::DirectionalOcclusion;
    scene.params.coneAngleDegrees = 30.0f;
    scene.params.occlusionInterval = 2;
    scene.params.earlyTermination = false;
    CpuRenderer renderer(2);
    auto render = [&](const std::vector<float>& voxels, float theta) {
        scene.volume.voxels = voxels.data();
        scene.params.coneAngleDegrees = theta;
        Image image;
        image.resize(128, 128);
        renderer.render(scene, image);
        return image;
    };
    const Image withoutPlate = render(plain, 30.0f), withPlate = render(plated, 30.0f);

    // Taps lie on the ring r/√2, r = Δb·Δt·tan θ = 2 tan 30° → 0.816 px. A bilinear tap at that
    // offset reads pixels up to ⌈0.816⌉ = 1 away, so each interval spreads the plate's shadow by
    // at most one pixel (and, with the tap's weight on the far pixel, by at least a fraction of
    // one). From the plate (step ≈ 36) to the back of the medium are 37 steps: 19 intervals.
    const double ring = 2.0 * std::tan(30.0 * M_PI / 180.0) / std::sqrt(2.0);
    const int intervals = 19;
    const int reach = intervals * static_cast<int>(std::ceil(ring)) + 1;
    auto distanceOutside = [&](int x, int y) {
        const int dx = x < lo ? lo - x : (x >= hi ? x - hi + 1 : 0);
        const int dy = y < lo ? lo - y : (y >= hi ? y - hi + 1 : 0);
        return std::max(dx, dy);
    };
    int darkened = 0, compared = 0;
    for (int y = 0; y < 128; ++y)
        for (int x = 0; x < 128; ++x) {
            const int distance = distanceOutside(x, y);
            if (distance == 0) continue;  // the plate itself hides the medium there
            const glm::vec4 a = withoutPlate.at(x, y), b = withPlate.at(x, y);
            ASSERT_LE(b.r, a.r + 1e-6f) << x << "," << y;  // the plate never lights anything
            if (distance > reach) {
                ASSERT_EQ(a, b) << "outside the cone footprint at " << x << "," << y;
                ++compared;
            }
            if (b.r < a.r - 1e-5f) ++darkened;
        }
    EXPECT_GT(compared, 128 * 128 / 2);
    EXPECT_GT(darkened, 4 * 16 * 4);  // a real penumbra around all four edges
    // Along a line out of the plate's middle the loss falls off monotonically, is strongest at
    // the edge, and is still there well inside the predicted reach.
    double previous = -1.0;
    for (int x = hi; x < 128; ++x) {
        const double loss = withoutPlate.at(x, 64).r - withPlate.at(x, 64).r;
        if (previous >= 0.0) {
            EXPECT_LE(loss, previous + 1e-6) << "at x = " << x;
        }
        previous = loss;
    }
    EXPECT_GT(withoutPlate.at(hi, 64).r - withPlate.at(hi, 64).r, 0.02f);
    EXPECT_GT(withoutPlate.at(hi + 9, 64).r - withPlate.at(hi + 9, 64).r, 1e-6f);
    // A wider cone (θ = 60°: ring 2.45 px) reaches further: pixels beyond the 30° reach darken.
    const Image wideWithout = render(plain, 60.0f), wideWith = render(plated, 60.0f);
    EXPECT_LT(wideWith.at(hi + reach + 4, 64).r, wideWithout.at(hi + reach + 4, 64).r - 1e-6f);
}

TEST(Analytic, SlicePlaneStopsRaysWithTheVolumesColour) {
    // The uniform slab of UniformSlab... with a plane across it at voxel z = 9.3 (world z −0.2):
    // samples before it (t = 5 … 14, 10 of them) composite, then the plane, opaque.
    std::vector<uint8_t> voxels;
    const float alpha = 0.05f;
    Scene scene = uniformSlab(voxels, alpha, 1.0f);
    scene.params.shading = Shading::EmissionAbsorption;
    scene.planes = {SlicePlane{2, 9.3f}};
    CpuRenderer renderer(2);
    Image image;
    image.resize(16, 16);
    renderer.render(scene, image);
    // Near plane at world z 14.75; plane at world z = 9.3 − 9.5 = −0.2 → t = 14.95: steps 5…14.
    const double before = 1.0 - std::pow(1.0 - alpha, 10);
    const glm::vec4 p = image.at(8, 8);
    EXPECT_NEAR(p.a, 1.0, 1e-6);
    EXPECT_NEAR(p.r, 0.8 * before + (1.0 - before) * 0.8,
                1e-5);  // the plane shows code 200's colour
    // A plane outside the box changes nothing.
    scene.planes = {SlicePlane{2, 50.0f}};
    Image unchanged, reference;
    unchanged.resize(16, 16);
    reference.resize(16, 16);
    renderer.render(scene, unchanged);
    scene.planes.clear();
    renderer.render(scene, reference);
    EXPECT_EQ(unchanged.pixels, reference.pixels);
}

// An arbitrary line's curtain (issue "Beyond one volume and one horizon at a time" §3): a wall
// across the whole box in the plane z = 9.3 is that slice plane; one that ends half-way stops
// the rays that meet it and lets the others pass, as if it were not there.
TEST(Analytic, CurtainWallStopsRaysLikeTheSlicePlaneItLiesIn) {
    std::vector<uint8_t> voxels;
    Scene scene = uniformSlab(voxels, 0.05f, 1.0f);
    scene.params.shading = Shading::EmissionAbsorption;
    CpuRenderer renderer(2);
    auto render = [&](const Scene& s) {
        Image image;
        image.resize(32, 32);
        renderer.render(s, image);
        return image;
    };
    const Image none = render(scene);
    scene.planes = {SlicePlane{2, 9.3f}};
    const Image plane = render(scene);
    const FrameConstants planeFrame = prepareFrame(scene, 32, 32).constants;
    scene.planes.clear();
    scene.curtain = {CurtainWall{-1.0f, 9.3f, 9.0f, 9.3f}};
    const Image wall = render(scene);
    ASSERT_NE(plane.pixels, none.pixels);
    for (std::size_t i = 0; i < plane.pixels.size(); ++i)
        ASSERT_NEAR(wall.pixels[i].r, plane.pixels[i].r, 1e-6f) << i;
    // Half a wall: y up to 3.5 (the box is y ∈ [−0.5, 7.5]).
    scene.curtain = {CurtainWall{-1.0f, 9.3f, 3.5f, 9.3f}};
    const Image half = render(scene);
    int stopped = 0, passed = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const RayGeometry g = rayGeometry(planeFrame, x, y);
            if (!(g.tPlane <= g.t1)) continue;  // the plane's ray misses the box
            const float at = g.originVoxel.y + g.tPlane * g.directionVoxel.y;
            const glm::vec4 got = half.at(x, y);
            if (at < 3.0f) {
                ASSERT_NEAR(got.r, plane.at(x, y).r, 1e-6f) << x << "," << y;
                ++stopped;
            } else if (at > 4.0f) {
                ASSERT_EQ(got, none.at(x, y)) << x << "," << y;
                ++passed;
            }
        }
    EXPECT_GT(stopped, 50);
    EXPECT_GT(passed, 50);
    // What is not a wall is an error.
    scene.curtain = {CurtainWall{std::nanf(""), 0.0f, 1.0f, 1.0f}};
    Image image;
    image.resize(8, 8);
    EXPECT_THROW(renderer.render(scene, image), RenderError);
    scene.curtain.assign(kMaxCurtainWalls + 1, CurtainWall{0.0f, 0.0f, 1.0f, 1.0f});
    EXPECT_THROW(renderer.render(scene, image), RenderError);
}

TEST(Analytic, SlicePlaneShowsItsOwnColourTable) {
    // The slab and plane above, with the planes' colours from their own table (the 2D views'
    // colour map): the samples in front keep the transfer function's colour, the plane's share
    // (1 − before) takes the plane table's colour.
    std::vector<uint8_t> voxels;
    const float alpha = 0.05f;
    Scene scene = uniformSlab(voxels, alpha, 1.0f);
    scene.params.shading = Shading::EmissionAbsorption;
    scene.planes = {SlicePlane{2, 9.3f}};
    scene.planeColours.assign(scene.transfer.entries.size(), {0.1f, 0.6f, 0.3f});
    CpuRenderer renderer(2);
    Image image;
    image.resize(16, 16);
    renderer.render(scene, image);
    const double before = 1.0 - std::pow(1.0 - alpha, 10);
    const glm::vec4 p = image.at(8, 8);
    EXPECT_NEAR(p.a, 1.0, 1e-6);
    EXPECT_NEAR(p.r, 0.8 * before + (1.0 - before) * 0.1, 1e-5);
    EXPECT_NEAR(p.g, scene.transfer.entries[200][1] * before + (1.0 - before) * 0.6, 1e-5);
    // A plane table that does not match the transfer table is an error, not a misread.
    scene.planeColours.resize(10);
    EXPECT_THROW(renderer.render(scene, image), RenderError);
}
