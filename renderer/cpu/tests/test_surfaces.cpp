// Horizon surfaces (height fields) in the ray caster: where rays stop, their colour and shading,
// holes, and their part in directional occlusion (shaded by the volume, shading the volume).
#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "SceneBuilders.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/Frame.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

// Storage axis 0 (samples) points down world −z, axis 1 along world x, axis 2 along world y, as
// in the 3D view; the axis camera looks down −z, so rays go down the samples.
const glm::mat3 kSeismicAxes(glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0));

struct SurfaceScene {
    glm::ivec3 dims{40, 32, 32};
    std::vector<uint8_t> voxels;
    std::vector<float> heights;
    std::vector<uint8_t> colours;
    Scene scene;

    explicit SurfaceScene(float alpha = 0.0f) {
        voxels.assign(static_cast<std::size_t>(dims.x) * dims.y * dims.z, 200);
        heights.assign(static_cast<std::size_t>(dims.y) * dims.z, 12.3f);
        colours.resize(heights.size() * 3);
        for (std::size_t i = 0; i < heights.size(); ++i) {
            colours[3 * i] = 200;
            colours[3 * i + 1] = 100;
            colours[3 * i + 2] = 50;
        }
        scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                        centredVoxelToWorld(dims, glm::vec3(1.0f), kSeismicAxes)};
        scene.transfer =
            codeTable([&](int c) { return c == 200 ? alpha : 0.0f; }, 0.8f, 0.6f, 0.4f);
        scene.camera = axisCamera(60.0f, 30.25f, 32.0f);  // one pixel per cell at 32 × 32
        scene.params.shading = Shading::EmissionAbsorption;
        scene.params.earlyTermination = false;
        update();
    }
    void update() {
        float lo = 1e30f, hi = -1e30f;
        for (float h : heights)
            if (!std::isnan(h)) lo = std::min(lo, h), hi = std::max(hi, h);
        scene.surfaces = {HeightFieldSurface{heights.data(), colours.data(), lo, hi, 1}};
    }
    float& height(int u, int v) { return heights[static_cast<std::size_t>(v) * dims.y + u]; }
    Image render(int threads = 2, bool vectorised = true) {
        CpuRenderer renderer(threads);
        renderer.setVectorised(vectorised);
        Image image;
        image.resize(32, 32);
        renderer.render(scene, image);
        return image;
    }
};

TEST(Surfaces, FlatSurfaceFacingTheViewerShowsItsColour) {
    SurfaceScene s;
    const Image image = s.render();
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            const glm::vec4 p = image.at(x, y);
            ASSERT_FLOAT_EQ(p.a, 1.0f);
            // Facing the viewer: shade 0.35 + 0.65 · 1 = 1, V = 1, ambient 1.
            ASSERT_NEAR(p.r, 200.0f / 255.0f, 1e-6f);
            ASSERT_NEAR(p.g, 100.0f / 255.0f, 1e-6f);
            ASSERT_NEAR(p.b, 50.0f / 255.0f, 1e-6f);
        }
    // The hit is where the surface is: voxel 12.3 along axis 0 is world z = −(12.3 − 19.5) = 7.2.
    const auto hit = pickSurface(s.scene, 32, 32, 16, 16, 0.5f);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->z, 7.2f, 0.5f / 256.0f + 1e-4f);
}

TEST(Surfaces, VolumeInFrontCompositesOverIt) {
    // A faint uniform medium: samples before the surface, then the opaque surface.
    const float alpha = 0.05f;
    SurfaceScene s(alpha);
    const Image image = s.render();
    const auto hit = pickSurface(s.scene, 32, 32, 16, 16, 2.0f);  // α never reaches 2: the surface
    ASSERT_TRUE(hit);
    // Samples at t = k·Δt from the near plane (world z 29.75), inside the box (its top face,
    // voxel −0.5 along axis 0, is at z = 20: t ≥ 9.75) and before the surface (z 7.2, t = 22.55):
    // steps 10 … 22, thirteen of them.
    const int before = 13;
    const double t = std::pow(1.0 - alpha, before);
    const glm::vec4 p = image.at(16, 16);
    EXPECT_NEAR(p.a, 1.0, 1e-6);
    EXPECT_NEAR(p.r, 0.8 * (1.0 - t) + t * 200.0 / 255.0, 1e-5);
}

TEST(Surfaces, RevealShowsThemThroughADenseVolume) {
    // A dense medium (α = 0.3 per sample, early termination on) hides the surface entirely; with
    // reveal r its pixels are (1 − r) · the plain composite + r · its colour under L_ambient.
    SurfaceScene s(0.3f);
    s.scene.params.earlyTermination = true;
    s.scene.params.ambient = 0.9f;
    const Image hidden = s.render();
    EXPECT_NEAR(hidden.at(16, 16).r, 0.8 * 0.9, 0.01);  // the medium's colour: no surface
    for (float reveal : {0.25f, 0.6f, 1.0f}) {
        s.scene.params.surfaceReveal = reveal;
        const Image shown = s.render();
        for (int c = 0; c < 3; ++c) {
            const double surface = std::array{200.0, 100.0, 50.0}[c] / 255.0 * 0.9;
            EXPECT_NEAR(shown.at(16, 16)[c],
                        (1.0 - reveal) * hidden.at(16, 16)[c] + reveal * surface, 1e-6)
                << "reveal " << reveal << " channel " << c;
        }
        // The ray terminated at α ≥ 0.99 in front of the surface; the reveal mixes in full α.
        EXPECT_NEAR(shown.at(16, 16).a, (1.0 - reveal) * hidden.at(16, 16).a + reveal, 1e-6);
    }
    // Rays that meet no surface are untouched.
    s.heights.assign(s.heights.size(), std::nanf(""));
    s.heights[0] = 12.3f;  // one defined cell keeps the surface in the scene
    s.update();
    s.scene.params.surfaceReveal = 0.0f;
    const Image without = s.render();
    s.scene.params.surfaceReveal = 0.6f;
    EXPECT_EQ(s.render().at(16, 16), without.at(16, 16));
    s.scene.params.surfaceReveal = std::nanf("");
    EXPECT_THROW(s.render(), RenderError);
}

TEST(Surfaces, TiltedSurfaceIsShadedByTheHeadlight) {
    SurfaceScene s;
    for (int v = 0; v < 32; ++v)
        for (int u = 0; u < 32; ++u) s.height(u, v) = 5.0f + 0.5f * static_cast<float>(u);
    s.update();
    const Image image = s.render();
    // n ∝ (1, −0.5, 0) in voxel units (unit spacing): |n·d| = 1/√1.25.
    const double shade = 0.35 + 0.65 / std::sqrt(1.25);
    for (int x = 2; x < 30; ++x) EXPECT_NEAR(image.at(x, 16).r, 200.0 / 255.0 * shade, 1e-5) << x;
}

TEST(Surfaces, HolesLetRaysThrough) {
    SurfaceScene s;
    for (int v = 10; v < 20; ++v)
        for (int u = 10; u < 20; ++u) s.height(u, v) = NAN;
    s.update();
    const Image image = s.render();
    // Cells with an undefined corner are holes: pixels over cells 10 … 18 (and the bilinear
    // cells around them) see through; far from the hole, the surface.
    EXPECT_FLOAT_EQ(image.at(15, 15).a, 0.0f);
    EXPECT_FLOAT_EQ(image.at(12, 17).a, 0.0f);
    EXPECT_FLOAT_EQ(image.at(3, 3).a, 1.0f);
    EXPECT_FLOAT_EQ(image.at(25, 15).a, 1.0f);
}

TEST(Surfaces, TakePartInDirectionalOcclusion) {
    // A faint medium with a small opaque surface patch over cells 12 … 19 in both directions.
    // (1) The patch shades the medium behind it: outside its footprint, near its edges, the
    //     medium is darker than without the patch; far away it is unchanged.
    // (2) The medium in front shades the patch: darker under DO than under emission-absorption.
    SurfaceScene with(0.03f);
    for (int v = 0; v < 32; ++v)
        for (int u = 0; u < 32; ++u)
            with.height(u, v) = (u >= 12 && u < 20 && v >= 12 && v < 20) ? 8.0f : NAN;
    with.update();
    with.scene.params.shading = Shading::DirectionalOcclusion;
    with.scene.params.occlusionInterval = 1;
    with.scene.params.coneAngleDegrees = 40.0f;
    SurfaceScene without = with;
    without.scene.volume.voxels = without.voxels.data();
    without.scene.surfaces.clear();
    const Image a = with.render(), b = without.render();
    int darker = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 32; ++x) {
            // Pixel x sees cell u = x, pixel row y cell v = 31 − y (image rows grow downwards, axis
            // 2 upwards); the surface spans cells 12 … 19 with all corners defined.
            const bool onPatch = x >= 12 && x <= 18 && y >= 13 && y <= 19;
            if (onPatch) continue;
            ASSERT_LE(a.at(x, y).r, b.at(x, y).r + 1e-6f)
                << x << "," << y;  // never lit by the patch
            if (a.at(x, y).r < b.at(x, y).r - 1e-5f) ++darker;
        }
    EXPECT_GT(darker, 4 * 7);                           // around all four edges
    EXPECT_LT(a.at(19, 16).r, b.at(19, 16).r - 1e-4f);  // right next to the patch
    EXPECT_EQ(a.at(0, 0), b.at(0, 0));                  // far from it: unchanged
    // Directional occlusion darkens the patch relative to emission-absorption (the medium in
    // front occludes the ambient light that reaches it).
    with.scene.params.shading = Shading::EmissionAbsorption;
    const Image ea = with.render();
    with.scene.params.shading = Shading::DirectionalOcclusion;
    EXPECT_LT(a.at(15, 15).r, ea.at(15, 15).r);
}

TEST(Surfaces, VectorScalarAndThreadCountsAgreeBitForBit) {
    const glm::ivec3 dims{48, 40, 36};
    std::vector<uint8_t> voxels = layeredVolume(dims, 5);
    std::vector<float> heights(static_cast<std::size_t>(dims.y) * dims.z);
    std::vector<uint8_t> colours(heights.size() * 3, 180);
    for (int v = 0; v < dims.z; ++v)
        for (int u = 0; u < dims.y; ++u)
            heights[static_cast<std::size_t>(v) * dims.y + u] =
                (u - 20) * (u - 20) + (v - 18) * (v - 18) < 60
                    ? NAN
                    : 20.0f + 6.0f * std::sin(0.2f * u) * std::cos(0.15f * v);
    Scene scene;
    scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                    centredVoxelToWorld(dims, glm::vec3(1.0f), kSeismicAxes)};
    scene.transfer = seismicLikeTable();
    scene.surfaces = {HeightFieldSurface{heights.data(), colours.data(), 14.0f, 26.0f, 1}};
    scene.planes = {{1, 30.5f}};
    scene.camera.frame(glm::vec3(0.0f), 0.5f * glm::length(glm::vec3(dims)));
    scene.camera.azimuthDegrees = 35.0f;
    scene.camera.elevationDegrees = 40.0f;
    scene.camera.fitClipPlanes(glm::vec3(0.0f), 0.5f * glm::length(glm::vec3(dims)));
    for (Shading shading : {Shading::DirectionalOcclusion, Shading::EmissionAbsorption}) {
        scene.params.shading = shading;
        Image reference, vector, threads;
        for (Image* im : {&reference, &vector, &threads}) im->resize(61, 47);
        CpuRenderer scalar(1);
        scalar.setVectorised(false);
        scalar.render(scene, reference);
        CpuRenderer(2).render(scene, vector);
        CpuRenderer(5).render(scene, threads);
        EXPECT_EQ(vector.pixels, reference.pixels) << toString(shading);
        EXPECT_EQ(threads.pixels, reference.pixels) << toString(shading);
        int surfacePixels = 0;
        for (const auto& p : reference.pixels) surfacePixels += p.a == 1.0f;
        EXPECT_GT(surfacePixels, 61 * 47 / 10);  // the surface is really in the picture
    }
}

}  // namespace
