// Properties that hold for any scene.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "SceneBuilders.h"
#include "penumbra/render/CpuRenderer.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

// The shared layered scene, with layers of its own.
struct Fixture : OcclusionFixture {
    Fixture() : OcclusionFixture(11) {}
};

}  // namespace

TEST(Properties, DirectionalOcclusionNeverBrightensEmissionAbsorption) {
    Fixture fx;
    CpuRenderer renderer(2);
    for (auto [az, el, ortho] :
         {std::tuple{30.f, 20.f, false}, {200.f, -35.f, false}, {90.f, 60.f, true}}) {
        // Slice planes for the orthographic view: they shade and are shaded like samples.
        fx.scene.planes.clear();
        if (ortho) fx.scene.planes = {{1, 20.0f}, {2, 9.5f}};
        for (int interval : {1, 2, 4}) {
            fx.view(az, el, ortho);
            Image ea, dOcc;
            ea.resize(40, 32);
            dOcc.resize(40, 32);
            fx.scene.params.occlusionInterval = interval;
            fx.scene.params.shading = Shading::EmissionAbsorption;
            renderer.render(fx.scene, ea);
            fx.scene.params.shading = Shading::DirectionalOcclusion;
            renderer.render(fx.scene, dOcc);
            double darker = 0.0;
            for (std::size_t i = 0; i < ea.pixels.size(); ++i) {
                // Colour shrinks (V ≤ 1), accumulated opacity is the same model in both.
                ASSERT_LE(dOcc.pixels[i].r, ea.pixels[i].r + 1e-6f);
                ASSERT_LE(dOcc.pixels[i].g, ea.pixels[i].g + 1e-6f);
                ASSERT_LE(dOcc.pixels[i].b, ea.pixels[i].b + 1e-6f);
                ASSERT_NEAR(dOcc.pixels[i].a, ea.pixels[i].a, 1e-6f);
                darker += ea.pixels[i].g - dOcc.pixels[i].g;
            }
            EXPECT_GT(darker, 1.0)
                << "DO must visibly darken (az " << az << ", Δb " << interval << ")";
        }
    }
}

TEST(Properties, DeterministicAcrossThreadCounts) {
    Fixture fx;
    fx.view(40.0f, 25.0f, false);
    for (Shading shading : {Shading::DirectionalOcclusion, Shading::EmissionAbsorption}) {
        fx.scene.params.shading = shading;
        Image reference;
        reference.resize(37, 29);
        CpuRenderer(1).render(fx.scene, reference);
        for (int threads : {2, 3, 7}) {
            Image image;
            image.resize(37, 29);
            CpuRenderer(threads).render(fx.scene, image);
            ASSERT_EQ(image.pixels, reference.pixels)
                << threads << " threads, " << toString(shading);
        }
    }
}

// A terminated ray composites nothing more but still shades the occlusion its neighbours read,
// for as long as a live ray within reach can read it; after that the renderer stops its samples.
// Its neighbours' colours are exact (the interval-major image, test_cpu_schedule.cpp); what the
// terminated ray itself leaves out is at most the 1 % of light it still let through.
TEST(Properties, EarlyTerminationLeavesOutAtMostTheLastPercent) {
    Fixture fx;
    fx.view(10.0f, 15.0f, false);
    // Opaque enough that many rays terminate.
    for (auto& e : fx.scene.transfer.entries) e[3] = std::min(1.0f, e[3] * 6.0f);
    fx.scene.params.shading = Shading::DirectionalOcclusion;
    CpuRenderer renderer(2);
    Image terminated, full;
    terminated.resize(40, 32);
    full.resize(40, 32);
    fx.scene.params.earlyTermination = true;
    const RenderStats stats = renderer.render(fx.scene, terminated);
    fx.scene.params.earlyTermination = false;
    const RenderStats fullStats = renderer.render(fx.scene, full);
    int stopped = 0;
    for (std::size_t i = 0; i < full.pixels.size(); ++i) {
        ASSERT_NEAR(terminated.pixels[i].g, full.pixels[i].g, 0.0101f);
        stopped += terminated.pixels[i].a >= 0.99f;
    }
    EXPECT_GT(stopped, 100);
    // The terminated rays' samples that no live ray needed were left out.
    EXPECT_GT(stats.samples, 0u);
    EXPECT_LT(stats.samples, fullStats.samples);
}

// What θ and Δb are for. A wider cone averages the occlusion over a wider disk, so the buffer is
// smoother (its total variation falls) and every pixel gathers occluders from more directions (the
// image darkens). A longer interval lets its samples see only the occlusion of the interval's
// start, so less self-shadowing reaches them: the image brightens towards EA, its limit. The
// renderer is deterministic, so strict monotonicity over these steps is a sharp check (the
// smallest step between neighbours here is 1.3 % of the quantity).
TEST(Properties, WiderConesSmoothAndDarkenLongerIntervalsBrighten) {
    Fixture fx;
    fx.view(30.0f, 20.0f, false);
    CpuRenderer renderer(2);
    const int width = 80, height = 64;
    auto render = [&](float theta, int interval, double& green) {
        fx.scene.params.coneAngleDegrees = theta;
        fx.scene.params.occlusionInterval = interval;
        Image image;
        image.resize(width, height);
        renderer.render(fx.scene, image);
        green = 0.0;
        for (const auto& p : image.pixels) green += p.g;
        const std::vector<float> b = renderer.lastOcclusionBuffer();
        double variation = 0.0;
        for (int y = 0; y < height; ++y)
            for (int x = 0; x + 1 < width; ++x)
                variation += std::abs(b[static_cast<std::size_t>(y) * width + x + 1] -
                                      b[static_cast<std::size_t>(y) * width + x]);
        return variation;
    };
    double lastVariation = 1e30, lastGreen = 1e30;
    for (float theta : {5.0f, 15.0f, 30.0f, 50.0f, 70.0f}) {
        double green = 0.0;
        const double variation = render(theta, 1, green);
        EXPECT_LT(variation, lastVariation) << "θ " << theta;
        EXPECT_LT(green, lastGreen) << "θ " << theta;
        lastVariation = variation, lastGreen = green;
    }
    fx.scene.params.shading = Shading::EmissionAbsorption;
    double ea = 0.0;
    render(30.0f, 1, ea);
    fx.scene.params.shading = Shading::DirectionalOcclusion;
    lastGreen = 0.0;
    for (int interval : {1, 2, 4, 8}) {
        double green = 0.0;
        render(30.0f, interval, green);
        EXPECT_GT(green, lastGreen) << "Δb " << interval;
        EXPECT_LT(green, ea) << "Δb " << interval;
        lastGreen = green;
    }
}

// The AVX2 march and occlusion update against the scalar code, on uint8 and float32 voxels (both
// read in x-pairs, the volume's last x column included), with the march reading the volume's
// blocked copy (CpuRenderer::setBlockedCopies; the fixture's 36 voxels along z end inside a
// block, its 48 and 40 along x and y on a block's far face) and reading the volume itself. In
// the opaque view most rays terminate and keep sampling for their buffer entries.
class VectorisedRenderer : public testing::TestWithParam<std::tuple<VoxelFormat, bool>> {};

TEST_P(VectorisedRenderer, IsBitIdenticalToScalar) {
    const auto [format, blocked] = GetParam();
    Fixture fx;
    // The clear-band view's volume is also quiet (mid-range) in its first and last 12 slices
    // along z, where whole blocks are then transparent.
    std::vector<uint8_t> quiet = fx.voxels;
    const std::size_t slice = static_cast<std::size_t>(fx.dims.x) * fx.dims.y;
    for (std::size_t i = 0; i < quiet.size(); ++i)
        if (i / slice < 12 || i / slice >= static_cast<std::size_t>(fx.dims.z) - 12) quiet[i] = 128;
    auto toFloats = [](const std::vector<uint8_t>& bytes) {
        std::vector<float> floats(bytes.begin(), bytes.end());
        for (float& v : floats) v = v / 255.0f * 2.0f - 1.0f;
        return floats;
    };
    const std::vector<float> floats = toFloats(fx.voxels), quietFloats = toFloats(quiet);
    const TransferTable seismic = fx.scene.transfer;
    if (format == VoxelFormat::Float32) {
        fx.scene.volume.format = VoxelFormat::Float32;
        fx.scene.transfer.valueMin = -1.0f;
        fx.scene.transfer.valueMax = 1.0f;
    }
    CpuRenderer renderer(2);
    renderer.setBlockedCopies(blocked);
    // The last view's table is transparent over its middle fifth, as seismic-hide-zero is
    // around zero: there whole groups skip the table (TableAccess's transparent pairs).
    for (auto [az, el, ortho, interval, opaque, clearBand] :
         {std::tuple{30.f, 20.f, false, 1, false, false},
          {140.f, -30.f, false, 3, false, false},
          {60.f, 50.f, true, 2, false, false},
          {200.f, 35.f, false, 1, false, false},
          {30.f, 20.f, false, 1, true, false},
          {30.f, 20.f, false, 1, false, true}}) {
        fx.scene.transfer.entries = seismic.entries;
        if (opaque)
            for (auto& e : fx.scene.transfer.entries) e[3] = std::min(1.0f, e[3] * 6.0f);
        const bool floatVoxels = format == VoxelFormat::Float32;
        fx.scene.volume.voxels =
            clearBand ? (floatVoxels ? static_cast<const void*>(quietFloats.data()) : quiet.data())
                      : (floatVoxels ? static_cast<const void*>(floats.data()) : fx.voxels.data());
        const std::size_t entries = fx.scene.transfer.entries.size();
        if (clearBand)
            for (std::size_t e = entries * 2 / 5; e < entries * 3 / 5; ++e)
                fx.scene.transfer.entries[e][3] = 0.0f;
        // The fourth view also has the three slice planes of the 3D view.
        fx.scene.planes.clear();
        if (az == 200.f) fx.scene.planes = {{0, 20.5f}, {1, 17.0f}, {2, 11.25f}};
        fx.view(az, el, ortho);
        fx.scene.params.occlusionInterval = interval;
        fx.scene.params.coneAngleDegrees =
            interval == 3 ? 55.0f : 30.0f;  // also taps beyond one pixel
        Image vector, scalar;
        vector.resize(61, 47);
        scalar.resize(61, 47);
        renderer.setVectorised(true);
        const RenderStats vectorStats = renderer.render(fx.scene, vector);
        EXPECT_EQ(renderer.holdsBlockedCopy(), blocked && __builtin_cpu_supports("avx2"));
        renderer.setVectorised(false);
        const RenderStats scalarStats = renderer.render(fx.scene, scalar);
        // With the blocked copy the rays leave out their leading and trailing samples in blocks
        // where every sample is transparent (CpuRenderer.cpp, trimClearEnds).
        if (clearBand && renderer.holdsBlockedCopy()) {
            EXPECT_LT(vectorStats.samples, scalarStats.samples);
        }
        // (The final occlusion buffers may differ, but only in entries nobody reads again: the
        // vector update writes whole groups of 8, see CpuRenderer.cpp.)
        EXPECT_EQ(vector.pixels, scalar.pixels)
            << "az " << az << (opaque ? ", opaque" : "") << (clearBand ? ", clear band" : "");
    }
}
INSTANTIATE_TEST_SUITE_P(
    Properties, VectorisedRenderer,
    testing::Combine(testing::Values(VoxelFormat::UInt8, VoxelFormat::Float32), testing::Bool()),
    [](const auto& info) {
        return std::string(std::get<0>(info.param) == VoxelFormat::UInt8 ? "UInt8" : "Float32") +
               (std::get<1>(info.param) ? "Blocked" : "InPlace");
    });

// Issue "Daily-use defects" 3.3: samples without data (NaN, ±infinity) are transparent in the
// volume and grey on the slice planes. A float32 volume salted with them renders, on the scalar
// and the vector march, in place and from the blocked copy, in EA and DO, with finite pixels and
// equal to the clean volume's image wherever no pixel depends on the salted voxels at all (the
// pixels that change when those voxels take other, finite values).
TEST(Properties, NonFiniteSamplesAreTransparentAndTouchNothingElse) {
    Fixture fx;
    std::vector<float> clean(fx.voxels.begin(), fx.voxels.end());
    for (float& v : clean) v = v / 255.0f * 2.0f - 1.0f;
    // A 3×3×3 clump of NaN, a column of +inf and one -inf voxel, all inside the volume.
    std::vector<std::size_t> salted;
    auto at = [&](int x, int y, int z) { return (std::size_t(z) * fx.dims.y + y) * fx.dims.x + x; };
    for (int z = 16; z < 19; ++z)
        for (int y = 18; y < 21; ++y)
            for (int x = 20; x < 23; ++x) salted.push_back(at(x, y, z));
    const std::size_t nanCount = salted.size();
    for (int z = 5; z < 30; ++z) salted.push_back(at(35, 10, z));
    salted.push_back(at(10, 30, 20));
    auto withSalt = [&](float nanValue, float infValue, float minusInfValue) {
        std::vector<float> v = clean;
        for (std::size_t i = 0; i < salted.size(); ++i)
            v[salted[i]] = i < nanCount             ? nanValue
                           : i + 1 == salted.size() ? minusInfValue
                                                    : infValue;
        return v;
    };
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> bad = withSalt(std::nanf(""), inf, -inf);
    const std::vector<std::vector<float>> marked = {withSalt(1.0f, 1.0f, 1.0f),
                                                    withSalt(-0.3f, 0.6f, 0.2f)};
    fx.scene.volume.format = VoxelFormat::Float32;
    fx.scene.transfer.valueMin = -1.0f;
    fx.scene.transfer.valueMax = 1.0f;
    CpuRenderer renderer(2);
    for (const bool blocked : {false, true})
        for (const bool vectorised : {false, true})
            for (const Shading shading :
                 {Shading::EmissionAbsorption, Shading::DirectionalOcclusion})
                for (const bool planes : {false, true}) {
                    SCOPED_TRACE(::testing::Message()
                                 << (blocked ? "blocked" : "in place") << ", "
                                 << (vectorised ? "vector" : "scalar") << ", " << toString(shading)
                                 << (planes ? ", planes" : ""));
                    renderer.setBlockedCopies(blocked);
                    renderer.setVectorised(vectorised);
                    fx.scene.params.shading = shading;
                    fx.scene.planes.clear();
                    if (planes) fx.scene.planes = {{0, 21.0f}, {2, 17.0f}};  // through the NaN
                    fx.view(35.0f, 25.0f, false);
                    auto render = [&](const std::vector<float>& voxels) {
                        fx.scene.volume.voxels = voxels.data();
                        fx.scene.volume.revision += 1;  // a new blocked copy for new voxels
                        Image image;
                        image.resize(61, 47);
                        renderer.render(fx.scene, image);
                        return image;
                    };
                    const Image reference = render(clean), salty = render(bad);
                    std::vector<bool> depends(reference.pixels.size(), false);
                    for (const auto& m : marked) {
                        const Image other = render(m);
                        for (std::size_t i = 0; i < depends.size(); ++i)
                            depends[i] = depends[i] || !(other.pixels[i] == reference.pixels[i]);
                    }
                    std::size_t dependent = 0, changed = 0;
                    double alpha = 0.0;
                    for (std::size_t i = 0; i < salty.pixels.size(); ++i) {
                        const auto& p = salty.pixels[i];
                        ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) &&
                                    std::isfinite(p.b) && std::isfinite(p.a))
                            << "pixel " << i;
                        alpha += p.a;
                        dependent += depends[i];
                        // EA is exact per ray. In DO a pixel may depend on the salted voxels
                        // below float rounding for both markings yet round differently for the
                        // salt: 1e-6 (8 ulp at 1) is far below a visible step (1/255).
                        if (!depends[i]) {
                            const float tolerance =
                                shading == Shading::EmissionAbsorption ? 0.0f : 1e-6f;
                            for (int c = 0; c < 4; ++c)
                                EXPECT_NEAR(p[c], reference.pixels[i][c], tolerance)
                                    << "pixel " << i;
                        }
                        changed += !(p == reference.pixels[i]);
                    }
                    EXPECT_GT(alpha, 0.25 * double(salty.pixels.size()));  // not a blank image
                    EXPECT_GT(dependent, 0u);                              // the salt is in view
                    EXPECT_GT(changed, 0u);  // and its samples are not the clean ones
                }
}

// The blocked copy is the volume's of the frame: a new revision of the voxels is copied again.
TEST(BlockedCopy, FollowsTheVolumesRevision) {
    Fixture fx;
    fx.view(30.0f, 20.0f, false);
    CpuRenderer renderer(2);
    Image before, after, fresh;
    before.resize(40, 32);
    after.resize(40, 32);
    fresh.resize(40, 32);
    renderer.render(fx.scene, before);
    for (uint8_t& v : fx.voxels) v = static_cast<uint8_t>(255 - v);
    ++fx.scene.volume.revision;
    renderer.render(fx.scene, after);
    CpuRenderer(2).render(fx.scene, fresh);
    EXPECT_NE(after.pixels, before.pixels);
    EXPECT_EQ(after.pixels, fresh.pixels);
}

// Interactive frames of a volume wide enough laterally sample the copy with every other trace
// (CpuRenderer::setInteractiveCoarseLevel); final frames and narrow volumes never do.
namespace {

struct WideFixture : OcclusionFixture {
    // Storage axis 0 is the sample axis; axes 1 and 2 are wide enough for the coarse level.
    explicit WideFixture(glm::ivec3 wide = {56, 72, 70}) {
        dims = wide;
        voxels = layeredVolume(dims, 5);
        scene.volume = {voxels.data(), VoxelFormat::UInt8, dims,
                        centredVoxelToWorld(dims, glm::vec3(1.0f))};
        view(35.0f, 25.0f, false);
    }
    Image render(Quality quality, bool coarseLevel, int threads = 2) {
        CpuRenderer renderer(threads);
        renderer.setInteractiveCoarseLevel(coarseLevel);
        scene.params.quality = quality;
        Image image;
        image.resize(64, 48);
        renderer.render(scene, image);
        return image;
    }
};

double meanColourDifference(const Image& a, const Image& b) {
    double sum = 0.0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i)
        sum += std::abs(a.pixels[i].r - b.pixels[i].r) + std::abs(a.pixels[i].g - b.pixels[i].g) +
               std::abs(a.pixels[i].b - b.pixels[i].b);
    return sum / (3.0 * static_cast<double>(a.pixels.size()));
}

}  // namespace

// The preview keeps the look of the full-resolution preview: the layers run along the kept axis,
// and the traces dropped are the lateral neighbours of those kept. Measured: a mean difference of
// 0.0035 here and 0.0034 on the demo survey; sampling the copy at the full volume's coordinates
// (no mapping) gives 0.034. The bound, 0.01, is 2.5 steps of an 8-bit channel.
TEST(CoarseLevel, InteractiveFramesSampleItAndKeepTheLook) {
    WideFixture fx;
    const Image coarse = fx.render(Quality::Interactive, true);
    const Image full = fx.render(Quality::Interactive, false);
    const double mean = meanColourDifference(coarse, full);
    EXPECT_GT(mean, 1e-5) << "the coarse level was not used";
    EXPECT_LT(mean, 0.01);
}

TEST(CoarseLevel, FinalFramesNeverUseIt) {
    WideFixture fx;
    EXPECT_EQ(fx.render(Quality::Final, true).pixels, fx.render(Quality::Final, false).pixels);
}

TEST(CoarseLevel, NarrowVolumesHaveNone) {
    WideFixture fx({56, 72, CpuRenderer::kCoarseLevelMinEdge - 1});
    EXPECT_EQ(fx.render(Quality::Interactive, true).pixels,
              fx.render(Quality::Interactive, false).pixels);
}

TEST(CoarseLevel, ResultsAreIndependentOfTheThreadCount) {
    WideFixture fx;
    const Image one = fx.render(Quality::Interactive, true, 1);
    EXPECT_EQ(one.pixels, fx.render(Quality::Interactive, true, 3).pixels);
    EXPECT_EQ(one.pixels, fx.render(Quality::Interactive, true, 7).pixels);
}

// Another volume at the same address (the voxels rewritten in place, as a new mapping would
// be): a new revision gives a new coarse level.
TEST(CoarseLevel, FollowsTheVolumesRevision) {
    WideFixture fx;
    CpuRenderer renderer(2);
    fx.scene.params.quality = Quality::Interactive;
    Image before, after, fresh;
    before.resize(64, 48);
    after.resize(64, 48);
    fresh.resize(64, 48);
    renderer.render(fx.scene, before);
    const std::vector<uint8_t> other = layeredVolume(fx.dims, 9);
    std::copy(other.begin(), other.end(), fx.voxels.begin());  // the same buffer, other voxels
    fx.scene.volume.revision += 1;
    renderer.render(fx.scene, after);
    CpuRenderer(2).render(fx.scene, fresh);
    EXPECT_NE(after.pixels, before.pixels);
    EXPECT_EQ(after.pixels, fresh.pixels);
}

TEST(CoarseLevel, IsReleasedOnRequest) {
    WideFixture fx;
    CpuRenderer renderer(2);
    fx.scene.params.quality = Quality::Interactive;
    Image image;
    image.resize(32, 24);
    renderer.render(fx.scene, image);
    EXPECT_TRUE(renderer.holdsCoarseLevel());
    renderer.releaseVolumeCopies();
    EXPECT_FALSE(renderer.holdsCoarseLevel());
}

// A renderer keeps its frames' per-pixel state (rays, occlusion windows) for the next frame, of
// any size: a frame after others, larger and smaller, with and without a horizon or planes, is
// the frame a new renderer gives, bit for bit.
TEST(FrameState, KeptFromFrameToFrameChangesNoImage) {
    Fixture fx;
    std::vector<float> heights(static_cast<std::size_t>(fx.dims.y) * fx.dims.z);
    std::vector<uint8_t> colours(heights.size() * 3, 180);
    for (int v = 0; v < fx.dims.z; ++v)
        for (int u = 0; u < fx.dims.y; ++u)
            heights[static_cast<std::size_t>(v) * fx.dims.y + u] = 14.0f + 0.2f * u + 0.1f * v;
    const HeightFieldSurface horizon{heights.data(), colours.data(), 14.0f, 26.0f, 1};
    struct Frame {
        int width, height;
        Shading shading;
        bool withHorizon, withPlanes;
        float azimuth;
    };
    CpuRenderer kept(2);
    for (const Frame& frame : {Frame{64, 48, Shading::DirectionalOcclusion, true, false, 30.0f},
                               Frame{24, 20, Shading::EmissionAbsorption, false, false, 60.0f},
                               Frame{40, 32, Shading::DirectionalOcclusion, false, true, 200.0f},
                               Frame{64, 48, Shading::DirectionalOcclusion, false, false, 30.0f},
                               Frame{33, 47, Shading::DirectionalOcclusion, true, true, 120.0f}}) {
        fx.view(frame.azimuth, 25.0f, false);
        fx.scene.params.shading = frame.shading;
        fx.scene.surfaces.clear();
        if (frame.withHorizon) fx.scene.surfaces = {horizon};
        fx.scene.planes.clear();
        if (frame.withPlanes) fx.scene.planes = {{1, 20.0f}, {2, 9.5f}};
        Image afterOthers, fresh;
        afterOthers.resize(frame.width, frame.height);
        fresh.resize(frame.width, frame.height);
        kept.render(fx.scene, afterOthers);
        CpuRenderer(2).render(fx.scene, fresh);
        EXPECT_EQ(afterOthers.pixels, fresh.pixels)
            << frame.width << "×" << frame.height << " at azimuth " << frame.azimuth;
    }
}

// Issue "Daily-use defects" 2.5: DO drew grey streaks on opaque slice planes where the volume
// in front is empty (F3's muted zone): a plane occluded itself through the occlusion buffer. In
// an empty volume nothing occludes, so DO equals EA on every plane pixel, for one plane and for
// three crossing ones (scalar and vector march, Δb 1 and 3).
TEST(Properties, SlicePlanesInAnEmptyVolumeAreNotDarkened) {
    Fixture fx;
    for (auto& e : fx.scene.transfer.entries) e[3] = 0.0f;  // the volume is empty
    CpuRenderer renderer(2);
    for (const bool vectorised : {false, true})
        for (const int interval : {1, 3})
            for (const auto& planes :
                 {std::vector<SlicePlane>{{0, 17.0f}}, std::vector<SlicePlane>{{1, 17.0f}},
                  std::vector<SlicePlane>{{0, 20.5f}, {1, 17.0f}, {2, 11.25f}}}) {
                SCOPED_TRACE(::testing::Message() << planes.size() << " planes, Δb " << interval
                                                  << (vectorised ? ", vector" : ", scalar"));
                renderer.setVectorised(vectorised);
                fx.scene.planes = planes;
                fx.scene.params.occlusionInterval = interval;
                fx.view(30.0f, 20.0f, false);
                Image ea, dOcc;
                ea.resize(80, 64);
                dOcc.resize(80, 64);
                fx.scene.params.shading = Shading::EmissionAbsorption;
                renderer.render(fx.scene, ea);
                fx.scene.params.shading = Shading::DirectionalOcclusion;
                renderer.render(fx.scene, dOcc);
                double covered = 0.0;
                for (std::size_t i = 0; i < ea.pixels.size(); ++i) {
                    covered += ea.pixels[i].a;
                    for (int c = 0; c < 4; ++c)
                        ASSERT_NEAR(dOcc.pixels[i][c], ea.pixels[i][c], 1e-6f) << "pixel " << i;
                }
                EXPECT_GT(covered, 200.0);  // the planes are in view
            }
}
