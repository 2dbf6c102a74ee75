// A store rendered through StreamedVolume: its coarsest level alone for the first frame, bit for
// bit the in-core frame once the bricks it asks for are loaded, and bounded by its budget.
#include <gtest/gtest.h>

#include "TestSupport.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/scene/StreamedVolume.h"
#include "penumbra/store/Hdf5Store.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

// A synthetic survey written as a store of 16³ bricks (levels 150 × 90 × 120 down to 75 × 45 ×
// 60: two levels, 10 × 6 × 8 bricks at level 0), and the scene that views it in memory.
struct StoreFixture {
    fs::path folder = test::scratchDir() / "survey";
    std::shared_ptr<const VolumeStore> store;
    Volume inCore;
    render::Scene scene;

    explicit StoreFixture(VoxelType type = VoxelType::Float32) {
        SyntheticSpec spec;
        spec.shape = {150, 90, 120};
        SyntheticOutput output;
        output.format = type;
        output.store = true;
        output.storeOptions.brickSize = 16;
        writeSyntheticDataset(SyntheticModel(spec), folder, output);
        store = openHdf5Store(folder / kStoreFileName);
        inCore = store->readLevel(0);
        scene.volume = volumeView(inCore);
        scene.transfer = transferTable(defaultTransferFunction(store->statistics()), inCore);
        scene.camera = framingCamera(scene.volume, 130.0f, 35.0f, 1.0f);
        scene.params.shading = render::Shading::DirectionalOcclusion;
        scene.planes = {{2, 40.0f}};  // an inline
    }
    render::Image renderInCore(int size) {
        render::CpuRenderer renderer(2);
        render::Image image;
        image.resize(size, size);
        renderer.render(scene, image);
        return image;
    }
    render::Scene streamedScene(const StreamedVolume& volume) const {
        render::Scene s = scene;
        s.volume = volume.view(1.0f);
        return s;
    }
};

}  // namespace

TEST(StreamedVolume, ViewMatchesTheVolumeInMemory) {
    StoreFixture f;
    StreamedVolume volume(f.store, std::size_t{1} << 30);
    const render::VolumeView v = volume.view(1.0f);
    EXPECT_EQ(v.voxels, nullptr);
    EXPECT_EQ(v.dims, f.scene.volume.dims);
    EXPECT_EQ(v.format, f.scene.volume.format);
    EXPECT_EQ(v.voxelToWorld, f.scene.volume.voxelToWorld);
    const auto snapshot = volume.snapshot();
    ASSERT_EQ(snapshot->levels.size(), f.store->layout().levels.size());
    EXPECT_NO_THROW(render::validateBricks(*snapshot, v.dims));  // the coarsest level resident
    EXPECT_EQ(volume.cache().counters().residentBricks, 0u);     // and outside the budget
}

// Level 0 everywhere: the first frame samples the coarsest level only, the bricks it asks for
// arrive in one round, and the frame after is the in-core frame bit for bit.
TEST(StreamedVolume, ConvergesToTheInCoreFrame) {
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        StoreFixture f(type);
        StreamedVolume volume(f.store, std::size_t{1} << 30);
        render::Scene scene = f.streamedScene(volume);
        render::CpuRenderer renderer(2);
        render::Image image;
        image.resize(96, 96);
        const StreamedRenderReport report =
            renderStreamed(renderer, scene, volume, image, /*levelOfDetail=*/false);
        EXPECT_GT(report.first.bricks.coarserSamples, 0u);
        EXPECT_FALSE(report.first.bricks.missing.empty());
        EXPECT_EQ(report.frames, 2);
        EXPECT_TRUE(report.last.bricks.missing.empty());
        EXPECT_EQ(report.last.bricks.coarserSamples, 0u);
        EXPECT_EQ(report.bricksLoaded, report.first.bricks.missing.size());
        EXPECT_EQ(image.pixels, f.renderInCore(96).pixels) << toString(type);
    }
}

// A budget of 12 level-0 bricks (of the 480): the cache never holds more, the loading stops with
// bricks left out, and the frame still renders from what is there.
TEST(StreamedVolume, StaysWithinItsBudget) {
    StoreFixture f;
    const std::size_t brickBytes = 16 * 16 * 16 * sizeof(float);
    StreamedVolume volume(f.store, 12 * brickBytes);
    render::Scene scene = f.streamedScene(volume);
    render::CpuRenderer renderer(2);
    render::Image image;
    image.resize(96, 96);
    const StreamedRenderReport report =
        renderStreamed(renderer, scene, volume, image, /*levelOfDetail=*/false);
    EXPECT_LE(volume.cache().counters().residentBytes, 12 * brickBytes);
    EXPECT_LE(report.bricksLoaded, 12u);
    EXPECT_GT(report.bricksSkipped, 0u);
    EXPECT_FALSE(report.last.bricks.missing.empty());
    EXPECT_GT(report.last.bricks.coarserSamples, 0u);
    EXPECT_NE(image.pixels, f.renderInCore(96).pixels);
}

// With the level of detail from the footprint, a small view asks for the coarser level where
// pixels cover two voxels or more, and converges without loading all of level 0.
TEST(StreamedVolume, SmallViewLoadsCoarserBricks) {
    StoreFixture f;
    StreamedVolume volume(f.store, std::size_t{1} << 30);
    render::Scene scene = f.streamedScene(volume);
    render::CpuRenderer renderer(2);
    render::Image image;
    image.resize(40, 40);
    const StreamedRenderReport report = renderStreamed(renderer, scene, volume, image);
    EXPECT_TRUE(report.last.bricks.missing.empty());
    int levelZero = 0, coarser = 0;
    for (const render::BrickId& id : report.last.bricks.used)
        (id.level == 0 ? levelZero : coarser)++;
    EXPECT_GT(coarser, 0);
    EXPECT_LT(levelZero, 480);
}

// A renderer with a device pool (CUDA's) reports the bricks it began copying to the device as
// uploads, with none missing on the host: the rounds go on while it does, and stop when a frame
// starts no upload.
TEST(StreamedVolume, RoundsGoOnWhileTheRendererUploads) {
    struct PoolingRenderer final : render::Renderer {
        render::CpuRenderer cpu{2};
        int frames = 0;
        std::string name() const override { return "pooling"; }
        bool rendersBricks() const override { return true; }
        render::RenderStats render(const render::Scene& scene, render::Image& image) override {
            render::RenderStats stats = cpu.render(scene, image);
            ++frames;
            stats.bricks.missing.clear();  // the host has them all; the device not yet
            stats.bricks.uploads = frames < 3 ? 5 : 0;
            return stats;
        }
    };
    StoreFixture f;
    StreamedVolume volume(f.store, std::size_t{1} << 30);
    render::Scene scene = f.streamedScene(volume);
    PoolingRenderer renderer;
    render::Image image;
    image.resize(32, 32);
    const StreamedRenderReport report = renderStreamed(renderer, scene, volume, image);
    EXPECT_EQ(report.frames, 3);
    EXPECT_EQ(report.deviceUploads, 10u);
}

// Snapshots name their volume, so that a device pool is kept for one volume and dropped for
// another.
TEST(StreamedVolume, SnapshotsNameTheirVolume) {
    StoreFixture f;
    StreamedVolume a(f.store, std::size_t{1} << 30), b(f.store, std::size_t{1} << 30);
    EXPECT_NE(a.snapshot()->source, 0u);
    EXPECT_EQ(a.snapshot()->source, a.snapshot()->source);
    EXPECT_NE(a.snapshot()->source, b.snapshot()->source);
}
