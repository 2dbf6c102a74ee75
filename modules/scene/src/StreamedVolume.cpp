#include "penumbra/scene/StreamedVolume.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>

#include "penumbra/core/Error.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/seismic/Dataset.h"

namespace penumbra {

namespace {

// Streamed volumes' identities, apart from those of volumes in memory (VoxelStorage's).
std::atomic<uint64_t> nextIdentity{uint64_t{1} << 62};

glm::ivec3 renderDims(const VolumeShape& s) {
    return {static_cast<int>(s.samples), static_cast<int>(s.crosslines),
            static_cast<int>(s.inlines)};
}

// Store bricks are indexed (inline, crossline, sample); the renderer's axes are (sample,
// crossline, inline).
BrickKey storeKey(const render::BrickId& id) {
    return {id.level, {id.index.z, id.index.y, id.index.x}};
}

std::size_t brickBytes(const StoreLayout& layout, const BrickKey& key) {
    const VolumeShape s = layout.levels[static_cast<std::size_t>(key.level)];
    const std::array<int64_t, 3> dims{s.inlines, s.crosslines, s.samples};
    std::size_t voxels = 1;
    for (int a = 0; a < 3; ++a)
        voxels *= static_cast<std::size_t>(
            std::min<int64_t>(layout.brickSize, dims[a] - key.index[a] * layout.brickSize));
    return voxels * voxelBytes(layout.type);
}

}  // namespace

StreamedVolume::StreamedVolume(std::shared_ptr<const VolumeStore> store, std::size_t budgetBytes)
    : store_(std::move(store)), identity_(nextIdentity.fetch_add(1)) {
    if (!store_) throw Error("streamed volume: no store");
    const StoreLayout& layout = store_->layout();
    if (layout.levels.empty()) throw Error(store_->path().string(), "has no levels");
    if (layout.shape().samples > (int64_t{1} << 30) ||
        layout.shape().crosslines > (int64_t{1} << 30) ||
        layout.shape().inlines > (int64_t{1} << 30))
        throw Error(store_->path().string(), "too many voxels along an axis to render");
    cache_ = std::make_unique<BrickCache>(store_, budgetBytes);
    // The coarsest level, read whole from the store itself (not through the cache, whose budget
    // it must not take from), then cut into its bricks.
    const int coarsest = static_cast<int>(layout.levels.size()) - 1;
    coarsestLevel_ = store_->readLevel(coarsest);
    const std::size_t bytes = voxelBytes(layout.type);
    const auto counts = cache_->brickCounts(coarsest);
    for (int64_t il = 0; il < counts[0]; ++il)
        for (int64_t xl = 0; xl < counts[1]; ++xl)
            for (int64_t z = 0; z < counts[2]; ++z) {
                auto brick = std::make_shared<Brick>();
                const VolumeShape s = layout.levels.back();
                const std::array<int64_t, 3> dims{s.inlines, s.crosslines, s.samples},
                    index{il, xl, z};
                for (int a = 0; a < 3; ++a) {
                    brick->box.begin[a] = index[a] * layout.brickSize;
                    brick->box.size[a] =
                        std::min<int64_t>(layout.brickSize, dims[a] - brick->box.begin[a]);
                }
                const VoxelBox& b = brick->box;
                brick->voxels.resize(static_cast<std::size_t>(b.voxelCount()) * bytes);
                std::byte* to = brick->voxels.data();
                for (int64_t i = 0; i < b.size[0]; ++i)
                    for (int64_t j = 0; j < b.size[1]; ++j) {
                        const int64_t from =
                            coarsestLevel_.index(b.begin[0] + i, b.begin[1] + j, b.begin[2]);
                        const std::size_t run = static_cast<std::size_t>(b.size[2]) * bytes;
                        std::memcpy(to, coarsestLevel_.data() + std::size_t(from) * bytes, run);
                        to += run;
                    }
                coarsest_.push_back(std::move(brick));
            }
}

StreamedVolume::~StreamedVolume() = default;

std::size_t StreamedVolume::defaultBudget() {
    return static_cast<std::size_t>(physicalMemoryBytes() / 4);
}

render::VolumeView StreamedVolume::view(float verticalScale) const {
    const StoreLayout& layout = store_->layout();
    render::VolumeView v;
    v.format =
        layout.type == VoxelType::UInt8 ? render::VoxelFormat::UInt8 : render::VoxelFormat::Float32;
    v.dims = renderDims(layout.shape());
    v.voxelToWorld = surveyVoxelToWorld(layout.shape(), verticalScale);
    v.revision = identity_;
    return v;
}

std::shared_ptr<const render::BrickedVolume> StreamedVolume::snapshot(bool levelOfDetail) const {
    const StoreLayout& layout = store_->layout();
    auto v = std::make_shared<render::BrickedVolume>(render::BrickedVolume::layout(
        renderDims(layout.shape()), layout.brickSize, static_cast<int>(kCoarsestLevelEdge)));
    if (v->levels.size() != layout.levels.size())
        throw Error(store_->path().string(), "its levels are not the halvings of level 0");
    v->levelOfDetail = levelOfDetail;
    v->source = identity_;
    const int coarsest = static_cast<int>(v->levels.size()) - 1;
    auto pageOf = [&](const BrickKey& key) -> const void*& {
        render::BrickedVolume::Level& level = v->levels[static_cast<std::size_t>(key.level)];
        return level.pages[static_cast<std::size_t>(
            (key.index[0] * level.bricks.y + key.index[1]) * level.bricks.x + key.index[2])];
    };
    for (const auto& brick : coarsest_) {
        const BrickKey key{
            coarsest,
            {brick->box.begin[0] / layout.brickSize, brick->box.begin[1] / layout.brickSize,
             brick->box.begin[2] / layout.brickSize}};
        pageOf(key) = brick->voxels.data();
        v->keepAlive.push_back(brick);
    }
    cache_->forEachResident([&](const BrickKey& key, const std::shared_ptr<const Brick>& brick) {
        if (key.level >= coarsest) return;
        pageOf(key) = brick->voxels.data();
        v->keepAlive.push_back(brick);
    });
    return v;
}

StreamedVolume::Loaded StreamedVolume::load(const render::BrickUse& use) {
    const StoreLayout& layout = store_->layout();
    const int coarsest = static_cast<int>(layout.levels.size()) - 1;
    std::size_t usedBytes = 0;
    for (const render::BrickId& id : use.used) {
        if (id.level >= coarsest) continue;
        const BrickKey key = storeKey(id);
        if (cache_->resident(key)) usedBytes += brickBytes(layout, key);  // (marks it recent)
    }
    std::vector<render::BrickId> missing = use.missing;
    std::stable_sort(
        missing.begin(), missing.end(),
        [](const render::BrickId& a, const render::BrickId& b) { return a.level > b.level; });
    const std::size_t room = cache_->budget() > usedBytes ? cache_->budget() - usedBytes : 0;
    Loaded loaded;
    for (const render::BrickId& id : missing) {
        if (id.level >= coarsest) continue;
        const BrickKey key = storeKey(id);
        const std::size_t bytes = brickBytes(layout, key);
        if (loaded.bytes + bytes > room) {
            ++loaded.skipped;
            continue;
        }
        cache_->brick(key);
        ++loaded.bricks;
        loaded.bytes += bytes;
    }
    return loaded;
}

StreamedRenderReport renderStreamed(render::Renderer& renderer, render::Scene& scene,
                                    StreamedVolume& volume, render::Image& image,
                                    bool levelOfDetail, int maxFrames) {
    StreamedRenderReport report;
    for (;;) {
        scene.bricks = volume.snapshot(levelOfDetail);
        report.last = renderer.render(scene, image);
        if (report.frames++ == 0) report.first = report.last;
        const render::BrickUse& use = report.last.bricks;
        if (report.last.cancelled || (use.missing.empty() && use.uploads == 0) ||
            report.frames >= maxFrames)
            break;
        const auto start = std::chrono::steady_clock::now();
        const StreamedVolume::Loaded loaded = volume.load(report.last.bricks);
        report.loadMilliseconds +=
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        report.bricksLoaded += loaded.bricks;
        report.bytesLoaded += loaded.bytes;
        report.bricksSkipped = loaded.skipped;
        report.deviceUploads += use.uploads;
        // Neither the host's budget nor the renderer's device pool took more: as good as it gets.
        if (loaded.bricks == 0 && use.uploads == 0) break;
    }
    return report;
}

}  // namespace penumbra
