// The CPU backend on a streamed volume (Scene::bricks): bit for bit the in-core renderer once
// level 0 is resident, coarser levels where bricks are missing or the footprint asks for them,
// the bricks a frame reports, and convergence as the missing bricks arrive.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <type_traits>

#include <glm/gtc/matrix_transform.hpp>

#include "BrickPyramid.h"
#include "SceneBuilders.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/PagedVolume.h"
#include "penumbra/render/Renderer.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

bool everything(const BrickId&) {
    return true;
}
bool levelZero(const BrickId& id) {
    return id.level == 0;
}

struct Case {
    bool floats;
    Shading shading;
    int brickSize;
};

// Pixels that are not bit for bit equal (a count rather than gtest's dump of two images).
int differingPixels(const Image& a, const Image& b) {
    if (a.pixels.size() != b.pixels.size()) return -1;
    int n = 0;
    for (std::size_t i = 0; i < a.pixels.size(); ++i) n += a.pixels[i] != b.pixels[i];
    return n;
}

Image render(const Scene& scene, int size, RenderStats* stats = nullptr, int threads = 2) {
    CpuRenderer renderer(threads);
    Image image;
    image.resize(size, size);
    const RenderStats s = renderer.render(scene, image);
    if (stats) *stats = s;
    return image;
}

template <typename Voxel>
void residentIsInCore(const Case& c) {
    StreamedFixture f(c.floats, c.shading);
    const auto pyramid = pyramidOf<Voxel>(f, c.brickSize);
    RenderStats stats;
    const Image expected = render(f.scene(), 64);
    const Image actual = render(streamedScene(f.scene(), pyramid.snapshot(everything)), 64, &stats);
    EXPECT_EQ(differingPixels(actual, expected), 0) << "pixels not the in-core renderer's";
    EXPECT_TRUE(stats.bricks.missing.empty());
    EXPECT_EQ(stats.bricks.coarserSamples, 0u);
    ASSERT_FALSE(stats.bricks.used.empty());
    for (const BrickId& id : stats.bricks.used) EXPECT_EQ(id.level, 0);
}

void residentIsInCore(const Case& c) {
    if (c.floats)
        residentIsInCore<float>(c);
    else
        residentIsInCore<uint8_t>(c);
}

constexpr Shading DO = Shading::DirectionalOcclusion, EA = Shading::EmissionAbsorption;

}  // namespace

// Power-of-two bricks (shift lookup) and 12-voxel bricks (division, and edge bricks of 4, 12
// and 0 remainder); every pixel bit for bit the in-core image, slice planes included.
TEST(StreamedRender, ResidentUInt8DO) {
    residentIsInCore({false, DO, 8});
}
TEST(StreamedRender, ResidentUInt8EA) {
    residentIsInCore({false, EA, 12});
}
TEST(StreamedRender, ResidentFloatDO) {
    residentIsInCore({true, DO, 12});
}
TEST(StreamedRender, ResidentFloatEA) {
    residentIsInCore({true, EA, 16});
}

// With the level of detail from the footprint, a frame whose pixels are smaller than a voxel
// still reads level 0 only (and equals the in-core frame); one whose pixels cover 4+ voxels reads
// coarser levels, and comes close to the in-core frame.
TEST(StreamedRender, LevelFollowsThePixelFootprint) {
    StreamedFixture f(false, DO);
    const auto pyramid = pyramidOf<uint8_t>(f, 8);
    const auto all = pyramid.snapshot(everything, true);
    RenderStats stats;
    const Image fine = render(streamedScene(f.scene(), all), 160, &stats);
    EXPECT_EQ(differingPixels(fine, render(f.scene(), 160)), 0);
    for (const BrickId& id : stats.bricks.used) EXPECT_EQ(id.level, 0);

    const Image coarse = render(streamedScene(f.scene(), all), 12, &stats);
    const auto coarser = std::count_if(stats.bricks.used.begin(), stats.bricks.used.end(),
                                       [](const BrickId& id) { return id.level > 0; });
    EXPECT_GT(coarser, 0);
    EXPECT_EQ(stats.bricks.coarserSamples, 0u);  // wanted levels, all resident
    const Image inCore = render(f.scene(), 12);
    EXPECT_GT(differingPixels(coarse, inCore), 0);
    // Mean absolute difference per channel: the 2× and 4× means smooth the noise of the layered
    // volume (±15 codes) that the in-core rays see; the layers themselves (110 codes) remain.
    double difference = 0;
    for (std::size_t i = 0; i < coarse.pixels.size(); ++i)
        difference += std::abs(coarse.pixels[i].r - inCore.pixels[i].r) +
                      std::abs(coarse.pixels[i].g - inCore.pixels[i].g) +
                      std::abs(coarse.pixels[i].b - inCore.pixels[i].b);
    EXPECT_LT(difference / (3.0 * coarse.pixels.size()), 0.05);
}

// Only the coarsest level resident: the frame samples it everywhere, reports the level-0 bricks
// it wanted, and once they are resident the next frame is the in-core one.
TEST(StreamedRender, MissingBricksFallBackThenConverge) {
    StreamedFixture f(true, DO);
    const auto pyramid = pyramidOf<float>(f, 8);
    RenderStats stats;
    const Image first =
        render(streamedScene(f.scene(), pyramid.snapshot([](const BrickId&) { return false; })), 48,
               &stats);
    EXPECT_GT(stats.bricks.coarserSamples, 0u);
    ASSERT_FALSE(stats.bricks.missing.empty());
    const int coarsest = static_cast<int>(pyramid.layout.levels.size()) - 1;
    for (const BrickId& id : stats.bricks.used) EXPECT_EQ(id.level, coarsest);
    for (const BrickId& id : stats.bricks.missing) EXPECT_EQ(id.level, 0);
    const Image expected = render(f.scene(), 48);
    EXPECT_GT(differingPixels(first, expected), 0);

    const std::vector<BrickId> wanted = stats.bricks.missing;
    auto requested = [&](const BrickId& id) {
        return std::find(wanted.begin(), wanted.end(), id) != wanted.end();
    };
    const Image second = render(streamedScene(f.scene(), pyramid.snapshot(requested)), 48, &stats);
    EXPECT_TRUE(stats.bricks.missing.empty());
    EXPECT_EQ(stats.bricks.coarserSamples, 0u);
    EXPECT_EQ(differingPixels(second, expected), 0);
    // Exactly the bricks it asked for are the ones it read: none wanted was left out.
    EXPECT_EQ(stats.bricks.used, wanted);
}

// Half the level-0 bricks resident (a chequerboard): the image, the samples that fell back and
// the bricks reported do not depend on the thread count.
TEST(StreamedRender, PartialResidencyIndependentOfThreads) {
    StreamedFixture f(false, DO);
    const auto pyramid = pyramidOf<uint8_t>(f, 8);
    const auto half = pyramid.snapshot([](const BrickId& id) {
        return id.level == 0 && (id.index.x + id.index.y + id.index.z) % 2 == 0;
    });
    RenderStats one, three;
    const Image a = render(streamedScene(f.scene(), half), 48, &one, 1);
    const Image b = render(streamedScene(f.scene(), half), 48, &three, 3);
    EXPECT_EQ(differingPixels(a, b), 0);
    EXPECT_EQ(one.bricks.coarserSamples, three.bricks.coarserSamples);
    EXPECT_GT(one.bricks.coarserSamples, 0u);
    EXPECT_EQ(one.bricks.missing, three.bricks.missing);
    EXPECT_EQ(one.bricks.used, three.bricks.used);
}

// The vector march of bricks (8 rays a step, lanes straddling bricks or missing theirs left to
// the scalar sampler) is the scalar march bit for bit, bricks reported included, for uint8 and
// float voxels, with the level of detail from the footprint and half the bricks resident.
TEST(StreamedRender, VectorMarchIsTheScalarMarch) {
    for (bool floats : {false, true})
        for (Shading shading : {DO, EA}) {
            StreamedFixture f(floats, shading);
            f.scene().params.absorption = 4.0f;  // rays terminate inside the volume
            auto half = [](const BrickId& id) {
                return (id.index.x + id.index.y + id.index.z + id.level) % 2 == 0;
            };
            // (The pyramid owns the bricks that the snapshot points to.)
            std::optional<BrickPyramid<float>> floatPyramid;
            std::optional<BrickPyramid<uint8_t>> codePyramid;
            if (floats)
                floatPyramid.emplace(pyramidOf<float>(f, 8));
            else
                codePyramid.emplace(pyramidOf<uint8_t>(f, 8));
            const auto bricks =
                floats ? floatPyramid->snapshot(half, true) : codePyramid->snapshot(half, true);
            const Scene s = streamedScene(f.scene(), bricks);
            RenderStats vectorStats, scalarStats;
            CpuRenderer vector(2), scalar(2);
            scalar.setVectorised(false);
            Image a, b;
            a.resize(40, 40);
            b.resize(40, 40);
            vectorStats = vector.render(s, a);
            scalarStats = scalar.render(s, b);
            EXPECT_EQ(differingPixels(a, b), 0) << floats << toString(shading);
            EXPECT_GT(vectorStats.bricks.coarserSamples, 0u);
            EXPECT_EQ(vectorStats.bricks.coarserSamples, scalarStats.bricks.coarserSamples);
            EXPECT_EQ(vectorStats.bricks.used, scalarStats.bricks.used);
            EXPECT_EQ(vectorStats.bricks.missing, scalarStats.bricks.missing);
            EXPECT_EQ(vectorStats.samples, scalarStats.samples);
        }
}

// Picking on a streamed volume finds what it finds in memory.
TEST(StreamedRender, PickMatchesInCore) {
    StreamedFixture f(false, EA);
    f.scene().planes.clear();
    const auto pyramid = pyramidOf<uint8_t>(f, 8);
    const Scene s = streamedScene(f.scene(), pyramid.snapshot(levelZero));
    int hits = 0;
    for (int y = 4; y < 64; y += 9)
        for (int x = 4; x < 64; x += 9) {
            const auto expected = pickSurface(f.scene(), 64, 64, x, y);
            const auto actual = pickSurface(s, 64, 64, x, y);
            ASSERT_EQ(actual.has_value(), expected.has_value());
            if (expected) {
                EXPECT_EQ(*actual, *expected);
                ++hits;
            }
        }
    EXPECT_GT(hits, 10);
}

TEST(StreamedRender, RejectsAnInconsistentPyramid) {
    StreamedFixture f(false, DO);
    const auto pyramid = pyramidOf<uint8_t>(f, 8);
    auto noCoarsest = pyramid.snapshot(everything);
    noCoarsest->levels.back().pages.front() = nullptr;
    EXPECT_THROW(render(streamedScene(f.scene(), noCoarsest), 16), RenderError);
    auto wrongShape = pyramid.snapshot(everything);
    wrongShape->levels[1].dims.x += 1;
    EXPECT_THROW(render(streamedScene(f.scene(), wrongShape), 16), RenderError);
}

namespace {

// The finest level any sample of the frame wants, from every ray of the image (the frame's own
// rule reads a grid of rays, and takes their footprint 10 % smaller).
int finestLevelOfEveryRay(const Scene& scene, int width, int height) {
    Scene level0 = scene;
    level0.bricks = nullptr;
    level0.volume.voxels = &level0;  // any non-null pointer: the frame reads no voxel
    const FrameConstants f = prepareFrame(level0, width, height).constants;
    float smallest = INFINITY;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const RayGeometry g = rayGeometry(f, x, y);
            if (g.t1 < g.t0) continue;
            const RayGeometry right = rayGeometry(f, x + 1, y), below = rayGeometry(f, x, y + 1);
            for (float t : {g.t0, std::min(g.t1, g.tPlane)})
                smallest = std::min(smallest, footprintAt(g, right, below, t));
        }
    return levelForFootprint(0.9f * smallest, true,
                             static_cast<int>(scene.bricks->levels.size()) - 1);
}

}  // namespace

// A streamed frame counts its step in voxels of the finest level it wants (2^L × the step): level 0
// and the in-core step where pixels are smaller than two voxels or the level of detail is off,
// and the same level from the grid of rays as from every ray, in perspective and orthographic
// views near and far from two sides, on images up to 1000 pixels (grid rays 31 pixels apart).
TEST(StreamedRender, StepFollowsTheFinestWantedLevel) {
    StreamedFixture f(false, DO);
    const auto pyramid = pyramidOf<uint8_t>(f, 8);
    const Scene lod = streamedScene(f.scene(), pyramid.snapshot(everything, true));
    const Scene level0 = streamedScene(f.scene(), pyramid.snapshot(everything, false));
    EXPECT_EQ(prepareFrame(lod, 160, 160).constants.stepLevel, 0);
    EXPECT_EQ(prepareFrame(level0, 12, 12).constants.stepLevel, 0);
    EXPECT_EQ(prepareFrame(level0, 12, 12).constants.step, f.scene().params.step);
    std::set<int> levels;
    for (bool ortho : {false, true})
        for (float distance : {1.0f, 2.0f, 4.0f, 8.0f})
            for (glm::vec2 angles : {glm::vec2(35.0f, 25.0f), glm::vec2(120.0f, 60.0f)}) {
                StreamedFixture far(false, DO);
                far.base.view(angles.x, angles.y, ortho, distance);
                far.scene().planes.clear();
                const Scene s = streamedScene(far.scene(), pyramid.snapshot(everything, true));
                for (int size : {24, 300, 1000}) {
                    const FrameConstants c = prepareFrame(s, size, size * 3 / 4).constants;
                    EXPECT_EQ(c.stepLevel, finestLevelOfEveryRay(s, size, size * 3 / 4))
                        << ortho << ' ' << distance << ' ' << angles.x << ' ' << size;
                    EXPECT_EQ(c.step, std::ldexp(far.scene().params.step, c.stepLevel));
                    levels.insert(c.stepLevel);
                }
            }
    EXPECT_GE(levels.size(), 3u);  // the views cover levels 0, 1 and coarser
}

// Where every sample wants level 1, the streamed frame is the in-core frame of level 1's voxels
// placed over the same box, at that level's voxel step (the same samples, the same opacity
// correction, the same occlusion intervals), up to the rounding of the two voxel mappings.
TEST(StreamedRender, CoarseLevelFrameIsTheInCoreFrameOfThatLevel) {
    for (Shading shading : {DO, EA}) {
        StreamedFixture f(true, shading);
        f.base.view(35.0f, 25.0f, true);  // orthographic: one footprint over the whole image
        const auto pyramid = pyramidOf<float>(f, 8);
        const Scene s = streamedScene(f.scene(), pyramid.snapshot(everything, true));
        const int size = 24;
        ASSERT_EQ(prepareFrame(s, size, size).constants.stepLevel, 1);
        RenderStats stats;
        const Image streamed = render(s, size, &stats);
        for (const BrickId& id : stats.bricks.used) ASSERT_EQ(id.level, 1);
        EXPECT_EQ(stats.step, 2.0f * f.scene().params.step);

        // Level 1 on its own: voxel i centred on level-0 coordinate 2i + ½, the planes moved
        // to level 1's coordinates, twice the step.
        const auto& level1 = pyramid.layout.levels[1];
        std::vector<float> voxels(static_cast<std::size_t>(level1.dims.x) * level1.dims.y *
                                  level1.dims.z);
        for (int bz = 0, i = 0; bz < level1.bricks.z; ++bz)
            for (int by = 0; by < level1.bricks.y; ++by)
                for (int bx = 0; bx < level1.bricks.x; ++bx, ++i) {
                    const auto& brick = pyramid.bricks[1][static_cast<std::size_t>(i)];
                    const glm::ivec3 o = glm::ivec3(bx, by, bz) * 8,
                                     e = glm::min(glm::ivec3(8), level1.dims - o);
                    for (int z = 0, j = 0; z < e.z; ++z)
                        for (int y = 0; y < e.y; ++y)
                            for (int x = 0; x < e.x; ++x, ++j)
                                voxels[BrickPyramid<float>::index(level1.dims,
                                                                  o + glm::ivec3(x, y, z))] =
                                    brick[static_cast<std::size_t>(j)];
                }
        ASSERT_EQ(level1.dims * 2, f.scene().volume.dims);  // even dims: the same box
        Scene inCore = f.scene();
        inCore.volume.voxels = voxels.data();
        inCore.volume.dims = level1.dims;
        inCore.volume.voxelToWorld = f.scene().volume.voxelToWorld *
                                     glm::translate(glm::mat4(1.0f), glm::vec3(0.5f)) *
                                     glm::scale(glm::mat4(1.0f), glm::vec3(2.0f));
        for (SlicePlane& p : inCore.planes) p.position = (p.position + 0.5f) * 0.5f - 0.5f;
        inCore.params.step *= 2.0f;
        const Image expected = render(inCore, size);
        // The two voxel mappings round apart by ulps, which move the trilinear weights (5.4e-7 at
        // most, measured); at the level-0 step the frame differs by up to 0.12 (mean 0.01).
        double worst = 0, sum = 0;
        for (std::size_t i = 0; i < streamed.pixels.size(); ++i)
            for (int c = 0; c < 4; ++c) {
                const double d = std::abs(double(streamed.pixels[i][c]) - expected.pixels[i][c]);
                worst = std::max(worst, d);
                sum += d;
            }
        EXPECT_LT(worst, 1e-5) << toString(shading);
        EXPECT_LT(sum / (4.0 * streamed.pixels.size()), 1e-6) << toString(shading);
    }
}
