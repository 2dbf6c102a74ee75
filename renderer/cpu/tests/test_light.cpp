// Light from any direction (docs/renderer.md, "Light direction"): the occlusion cone tilted to an
// eye-space light ℓ. The headlight is the seed's image bit for bit; the tilted footprint is the
// ring under the ellipse's affine map about the axis point; every direction, the forbidden ones
// included, gives a finite image that DO never brightens; mirroring the scene and ℓ mirrors the
// image; and the shadow of a hole in a slab moves by gap · tan(tilt) away from the light.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "SceneBuilders.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/Frame.h"
#include "penumbra/render/Renderer.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

constexpr double kDegrees = std::numbers::pi / 180.0;

glm::vec3 fromTiltAndAzimuth(double tiltDegrees, double azimuthDegrees) {
    const double t = tiltDegrees * kDegrees, a = azimuthDegrees * kDegrees;
    return glm::vec3(static_cast<float>(std::sin(t) * std::cos(a)),
                     static_cast<float>(std::sin(t) * std::sin(a)),
                     static_cast<float>(std::cos(t)));
}

Scene layeredScene(const std::vector<uint8_t>& voxels, glm::ivec3 dims) {
    Scene scene;
    scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                    centredVoxelToWorld(dims, glm::vec3(1.0f))};
    scene.transfer = seismicLikeTable();
    scene.camera.frame(glm::vec3(0.0f), 0.5f * glm::length(glm::vec3(dims)));
    scene.camera.azimuthDegrees = 35.0f;
    scene.camera.elevationDegrees = 20.0f;
    scene.params.shading = Shading::DirectionalOcclusion;
    return scene;
}

Image renderWith(const Scene& scene, int w, int h, int threads = 2) {
    CpuRenderer renderer(threads);
    Image image;
    image.resize(w, h);
    renderer.render(scene, image);
    return image;
}

}  // namespace

TEST(Light, TheHeadlightIsTheSeedBitForBit) {
    const glm::ivec3 dims{40, 36, 32};
    const auto voxels = layeredVolume(dims, 4);
    Scene seed = layeredScene(voxels, dims);
    const Image expected = renderWith(seed, 64, 48);
    // The seed's ring of radius Δb·Δt·tan θ, as it was before there was a light.
    float ringX[kOcclusionTaps], ringY[kOcclusionTaps];
    occlusionTapOffsets(
        std::tan(seed.params.coneAngleDegrees * static_cast<float>(std::numbers::pi) / 180.0f),
        ringX, ringY);
    for (glm::vec3 light : {glm::vec3(0.0f, 0.0f, 1.0f), glm::vec3(0.0f, 0.0f, 2.5f)}) {
        Scene lit = seed;
        lit.params.light = light;
        const PreparedFrame f = prepareFrame(lit, 64, 48);
        EXPECT_EQ(f.constants.occlusionStencil, 1);
        for (int j = 0; j < kOcclusionTaps; ++j) {
            EXPECT_EQ(f.constants.tapX[j], ringX[j]) << j;
            EXPECT_EQ(f.constants.tapY[j], ringY[j]) << j;
        }
        const Image image = renderWith(lit, 64, 48);
        ASSERT_EQ(image.pixels.size(), expected.pixels.size());
        for (std::size_t i = 0; i < image.pixels.size(); ++i)
            ASSERT_EQ(image.pixels[i], expected.pixels[i]) << "pixel " << i;
    }
}

TEST(Light, TiltedTapsAreTheRingUnderTheEllipsesMap) {
    const float radius = 0.8f, length = 2.0f;
    for (double tilt : {10.0, 30.0, 50.0})
        for (double azimuth : {0.0, 45.0, 100.0, 225.0}) {
            const glm::vec3 l = fromTiltAndAzimuth(tilt, azimuth);
            float x[kOcclusionTaps], y[kOcclusionTaps];
            tiltedOcclusionTapOffsets(radius, length, l, x, y);
            // The centre: the axis point Δb·Δt·(ℓx, ℓy)/ℓz, the mean of the taps.
            double mx = 0.0, my = 0.0;
            for (int j = 0; j < kOcclusionTaps; ++j) mx += x[j] / 8.0, my += y[j] / 8.0;
            const double cx = length * l.x / l.z, cy = length * l.y / l.z;
            EXPECT_NEAR(mx, cx, 1e-6) << tilt << "° " << azimuth << "°";
            EXPECT_NEAR(my, cy, 1e-6);
            // Each tap: the ring's, stretched by 1/ℓz² along the tilt and 1/ℓz across it.
            const double lateral = std::hypot(l.x, l.y);
            const double tx = l.x / lateral, ty = l.y / lateral;
            for (int j = 0; j < kOcclusionTaps; ++j) {
                const double a = j * std::numbers::pi / 4.0, ring = radius / std::numbers::sqrt2;
                const double qx = ring * std::cos(a), qy = ring * std::sin(a);
                const double dx = x[j] - cx, dy = y[j] - cy;
                EXPECT_NEAR(dx * tx + dy * ty, (qx * tx + qy * ty) / (l.z * l.z), 1e-6) << j;
                EXPECT_NEAR(-dx * ty + dy * tx, (-qx * ty + qy * tx) / l.z, 1e-6) << j;
            }
        }
}

TEST(Light, ADirectionTheConeCannotTakeIsTheNearestAllowedOne) {
    const float theta = 30.0f;
    EXPECT_FLOAT_EQ(maxLightTiltDegrees(theta), 55.0f);
    EXPECT_FLOAT_EQ(maxLightTiltDegrees(88.0f), 0.0f);
    const EffectiveLight allowed = effectiveLight(fromTiltAndAzimuth(40.0, 70.0), theta);
    EXPECT_FALSE(allowed.limited);
    EXPECT_NEAR(allowed.tiltDegrees, 40.0, 1e-4);
    // Behind the volume, down and to the left: the same azimuth, at 55°.
    const EffectiveLight behind = effectiveLight(glm::vec3(-1.0f, -1.0f, -0.5f), theta);
    EXPECT_TRUE(behind.limited);
    EXPECT_FLOAT_EQ(behind.tiltDegrees, 55.0f);
    EXPECT_GT(behind.requestedTiltDegrees, 90.0f);
    EXPECT_NEAR(behind.direction.x, behind.direction.y, 1e-6);
    EXPECT_LT(behind.direction.x, 0.0f);
    EXPECT_NEAR(std::acos(behind.direction.z) / kDegrees, 55.0, 1e-4);
    // Straight behind: tilted towards screen up.
    const EffectiveLight back = effectiveLight(glm::vec3(0.0f, 0.0f, -1.0f), theta);
    EXPECT_TRUE(back.limited);
    EXPECT_NEAR(back.direction.x, 0.0f, 1e-7);
    EXPECT_GT(back.direction.y, 0.0f);
}

TEST(Light, ANonFiniteOrZeroLightIsRefused) {
    const glm::ivec3 dims{8, 8, 8};
    std::vector<uint8_t> voxels(512, 128);
    Scene scene = layeredScene(voxels, dims);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    for (glm::vec3 bad :
         {glm::vec3(nan, 0.0f, 1.0f), glm::vec3(0.0f, inf, 1.0f), glm::vec3(0.0f)}) {
        scene.params.light = bad;
        try {
            renderWith(scene, 8, 8);
            ADD_FAILURE() << "rendered with the light (" << bad.x << ", " << bad.y << ", " << bad.z
                          << ")";
        } catch (const RenderError& e) {
            EXPECT_NE(std::string(e.what()).find("light direction"), std::string::npos) << e.what();
        }
    }
}

// 500 directions over the whole sphere (a Fibonacci lattice), the forbidden half included: every
// image is finite, not black where EA is not, and no pixel is brighter than EA's.
TEST(Light, EveryDirectionGivesAFiniteImageThatDoNeverBrightens) {
    const glm::ivec3 dims{24, 20, 18};
    const auto voxels = layeredVolume(dims, 9);
    Scene scene = layeredScene(voxels, dims);
    scene.params.shading = Shading::EmissionAbsorption;
    const Image ea = renderWith(scene, 24, 20);
    double eaSum = 0.0;
    for (const glm::vec4& p : ea.pixels) eaSum += p.r + p.g + p.b;
    ASSERT_GT(eaSum, 1.0);
    scene.params.shading = Shading::DirectionalOcclusion;
    const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
    int limited = 0;
    for (int i = 0; i < 500; ++i) {
        const double z = 1.0 - 2.0 * (i + 0.5) / 500.0, r = std::sqrt(1.0 - z * z);
        scene.params.light =
            glm::vec3(static_cast<float>(r * std::cos(golden * i)),
                      static_cast<float>(r * std::sin(golden * i)), static_cast<float>(z));
        const EffectiveLight e = effectiveLight(scene.params.light, scene.params.coneAngleDegrees);
        limited += e.limited;
        EXPECT_NEAR(glm::length(e.direction), 1.0f, 1e-6f) << i;
        EXPECT_LE(e.tiltDegrees, maxLightTiltDegrees(scene.params.coneAngleDegrees) + 1e-3f);
        const Image image = renderWith(scene, 24, 20, 1);
        double sum = 0.0;
        for (std::size_t p = 0; p < image.pixels.size(); ++p) {
            const glm::vec4 c = image.pixels[p], reference = ea.pixels[p];
            for (int k = 0; k < 4; ++k) ASSERT_TRUE(std::isfinite(c[k])) << i << " pixel " << p;
            // DO scales EA's colour by V ∈ [0, 1], with EA's alpha (float rounding of V·c).
            for (int k = 0; k < 3; ++k) ASSERT_LE(c[k], reference[k] + 1e-6f) << i;
            ASSERT_EQ(c.a, reference.a) << i;
            sum += c.r + c.g + c.b;
        }
        ASSERT_GT(sum, 0.05 * eaSum) << "direction " << i << " darkened the image to " << sum;
    }
    // The lattice's points beyond 55° of the view axis: 500 · (1 + cos 55°)/2 ≈ 393.
    EXPECT_NEAR(limited, 393, 3);
}

// The volume mirrored across the world's x = 0 plane (the screen's vertical axis, for a camera on
// +z looking at the origin) and ℓ's x negated: the image is the original mirrored left to right.
// The two differ only by float rounding: the rays of mirrored pixels are set up from the same
// affine plane interpolation with opposite signs, and the taps are summed in another order.
TEST(Light, MirroringTheSceneAndTheLightMirrorsTheImage) {
    const glm::ivec3 dims{32, 28, 24};
    const auto voxels = layeredVolume(dims, 5);
    std::vector<uint8_t> mirrored(voxels.size());
    for (int z = 0; z < dims.z; ++z)
        for (int y = 0; y < dims.y; ++y)
            for (int x = 0; x < dims.x; ++x)
                mirrored[(static_cast<std::size_t>(z) * dims.y + y) * dims.x + x] =
                    voxels[(static_cast<std::size_t>(z) * dims.y + y) * dims.x + (dims.x - 1 - x)];
    for (bool orthographic : {true, false}) {
        Scene scene;
        scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                        centredVoxelToWorld(dims, glm::vec3(1.0f))};
        scene.transfer = seismicLikeTable();
        scene.camera = axisCamera(70.0f, 40.0f, 40.0f, orthographic);
        scene.params.light = fromTiltAndAzimuth(35.0, 30.0);
        Scene mirror = scene;
        mirror.volume.voxels = mirrored.data();
        mirror.params.light.x = -scene.params.light.x;
        const int w = 48, h = 40;
        const Image a = renderWith(scene, w, h), b = renderWith(mirror, w, h);
        float worst = 0.0f;
        double total = 0.0;
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const glm::vec4 d = a.at(x, y) - b.at(w - 1 - x, y);
                worst = std::max(
                    {worst, std::fabs(d.r), std::fabs(d.g), std::fabs(d.b), std::fabs(d.a)});
                total += a.at(x, y).r;
            }
        EXPECT_GT(total, 1.0);
        EXPECT_LT(worst, 1e-4f) << (orthographic ? "orthographic" : "perspective");
    }
}

// A slab that lets 49 % of the light through, with a square hole, in front of an opaque plane,
// all seen head-on by an orthographic camera at one pixel per world unit. The slab is black (it
// emits nothing) and the plane white, so DO / EA on the plane is its occlusion V: 1 where the
// light came through the hole, the slab's transmittance τ elsewhere. Tilting the light by φ
// moves that lit patch by gap · tan φ away from the light; its centroid (of V − τ) is measured
// against the headlight's, within one pixel (the slab's and the plane's depths are known to half a
// step each, tan φ · Δt = 0.58 px at φ = 30°).
TEST(Light, TheShadowOfAHoleMovesByGapTimesTanTilt) {
    const glm::ivec3 dims{80, 80, 40};
    std::vector<uint8_t> voxels(static_cast<std::size_t>(dims.x) * dims.y * dims.z, 0);
    const int slab = 30, plane = 8;  // voxel z: the slab nearer the viewer (+z)
    for (int y = 0; y < dims.y; ++y)
        for (int x = 0; x < dims.x; ++x) {
            const bool hole = x >= 36 && x < 44 && y >= 36 && y < 44;
            if (!hole) voxels[(static_cast<std::size_t>(slab) * dims.y + y) * dims.x + x] = 255;
        }
    Scene scene;
    scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                    centredVoxelToWorld(dims, glm::vec3(1.0f))};
    scene.transfer = codeTable([](int c) { return c > 0 ? 0.3f : 0.0f; }, 0.0f, 0.0f, 0.0f);
    scene.planeColours.assign(256, {1.0f, 1.0f, 1.0f});
    scene.planes = {{2, static_cast<float>(plane)}};
    scene.camera = axisCamera(60.0f, 35.0f, 96.0f);  // 96 px over 96 world units
    scene.params.coneAngleDegrees = 5.0f;
    scene.params.earlyTermination = false;
    const int w = 96, h = 96;
    scene.params.shading = Shading::EmissionAbsorption;
    const Image ea = renderWith(scene, w, h);
    scene.params.shading = Shading::DirectionalOcclusion;

    // The lit patch's centroid in a window of ±12 px around `around`, and τ: V on the window's
    // border, in the slab's shadow (the patch is 8 px wide; the blur over 22 intervals at θ = 5°
    // and the bilinear taps is a few pixels; the light let in past the box's edges moves 12.7 px
    // inwards, and no window comes that near an edge).
    auto patch = [&](const Image& image, glm::dvec2 around) {
        const int x0 = static_cast<int>(std::lround(around.x)) - 12;
        const int y0 = static_cast<int>(std::lround(around.y)) - 12;
        auto occlusion = [&](int x, int y) { return image.at(x, y).r / ea.at(x, y).r; };
        double tau = 0.0;
        int border = 0;
        for (int i = 0; i <= 24; ++i)
            for (int j : {0, 24}) {
                tau += occlusion(x0 + i, y0 + j) + occlusion(x0 + j, y0 + i);
                border += 2;
            }
        tau /= border;
        double weight = 0.0;
        glm::dvec2 sum(0.0);
        for (int y = y0; y <= y0 + 24; ++y)
            for (int x = x0; x <= x0 + 24; ++x) {
                const double v = occlusion(x, y) - tau;
                weight += v;
                sum += v * glm::dvec2(x + 0.5, y + 0.5);
            }
        return std::pair{sum / weight, tau};
    };
    const auto [headlit, tau] = patch(renderWith(scene, w, h), {48.0, 48.0});
    // The slab's trilinear support holds two samples of α = 0.3: τ = 0.7².
    EXPECT_NEAR(tau, 0.49, 1e-3);
    EXPECT_NEAR(headlit.x, 48.0, 0.5);
    EXPECT_NEAR(headlit.y, 48.0, 0.5);
    const double gap = slab - plane;
    for (double azimuth : {0.0, 90.0, 210.0}) {
        const double tilt = 30.0;
        scene.params.light = fromTiltAndAzimuth(tilt, azimuth);
        // Away from the light: −(cos a, sin a) in eye x/y; image rows grow downwards.
        const double shift = gap * std::tan(tilt * kDegrees);
        const glm::dvec2 expected = headlit + shift * glm::dvec2(-std::cos(azimuth * kDegrees),
                                                                 std::sin(azimuth * kDegrees));
        const auto [lit, tauTilted] = patch(renderWith(scene, w, h), expected);
        EXPECT_NEAR(tauTilted, tau, 1e-3) << azimuth;
        EXPECT_NEAR(lit.x, expected.x, 1.0) << "azimuth " << azimuth << "°";
        EXPECT_NEAR(lit.y, expected.y, 1.0) << "azimuth " << azimuth << "°";
    }
}
