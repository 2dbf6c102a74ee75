// The CUDA backend's streamed volume (PagedVolume.h, BrickPool.h) replayed on the host: a pool of
// brick slots filled by BrickPoolResidency as the device's is, sampled through the page table by
// the device's own code (pagedSample), frames run interval by interval with ping-pong buffers.
// Once the pool holds what a CPU snapshot holds, the replay must give the CPU renderer's streamed
// image bit for bit and want the bricks the CPU found missing; rounds of ray-guided uploads must
// converge, under a budget too, and a pool that maps one slot wrong must be caught.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <functional>
#include <tuple>
#include <type_traits>

#include "BrickPyramid.h"
#include "SceneBuilders.h"
#include "ScheduleReplay.h"
#include "penumbra/render/BrickPool.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/PagedVolume.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

// The device pool, on the host: slots of brickSize³ voxels, the page table and the frame's flags.
template <typename Voxel>
struct HostPool {
    BrickPoolResidency residency;
    std::vector<Voxel> slots;
    std::vector<uint8_t> flags;
    int32_t swapped = -1;  // a deliberate bug: this slot and the next read each other's voxels

    HostPool(const BrickedVolume& layout, std::size_t slotCount)
        : residency(layout, slotCount, sizeof(Voxel)),
          slots(residency.slots() * residency.slotVoxels()),
          flags(residency.pages(), kBrickUntouched) {}

    // What the renderer does with uploads: copy each brick's packed voxels into its slot.
    void copy(const std::vector<PoolUpload>& uploads) {
        for (const PoolUpload& u : uploads)
            std::memcpy(slots.data() + static_cast<std::size_t>(u.slot) * residency.slotVoxels(),
                        u.source, u.bytes);
    }

    struct Pages {
        HostPool* pool;
        int32_t slot(int page) const {
            return pool->residency.pageTable()[static_cast<std::size_t>(page)];
        }
        float voxel(int32_t slot, int offset) const {
            if (pool->swapped >= 0 && (slot == pool->swapped || slot == pool->swapped + 1))
                slot = slot == pool->swapped ? slot + 1 : slot - 1;
            const Voxel v =
                pool->slots[static_cast<std::size_t>(slot) * pool->residency.slotVoxels() +
                            static_cast<std::size_t>(offset)];
            if constexpr (std::is_same_v<Voxel, uint8_t>)
                return static_cast<float>(v) * (1.0f / 255.0f);
            else
                return v;
        }
        void used(int page) const { pool->flags[static_cast<std::size_t>(page)] = kBrickUsed; }
        void wanted(int page) const { pool->flags[static_cast<std::size_t>(page)] = kBrickWanted; }
    };
};

struct HostPagedRay : RaySetup {
    FootprintLine footprint;
};

// The device's PagedRayOps on the host pool.
template <typename Voxel>
struct HostPagedOps {
    const FrameConstants& f;
    const std::vector<Float4>& table;
    typename HostPool<Voxel>::Pages pages;

    HostPagedRay ray(int x, int y) const {
        HostPagedRay r;
        static_cast<RaySetup&>(r) = setupRay(f, x, y);
        r.footprint = rayFootprint(f, x, y, r);
        return r;
    }
    bool summary(int, int, RaySummary&) const { return false; }
    float value(const HostPagedRay& r, Float3 u, float k) const {
        const PagedLayout& l = pages.pool->residency.layout();
        unsigned coarser = 0;
        const int level = levelForFootprint(r.footprint.at + r.footprint.perStep * k,
                                            l.levelOfDetail != 0, l.levels - 1);
        return pagedSample(l, pages, u, level, coarser);
    }
    Float4 sample(const HostPagedRay& r, int k) const {
        return classify(
            table.data(), f.tfCount,
            value(r, samplePosition(r, k), static_cast<float>(k)) * f.tfScale + f.tfOffset);
    }
    float hit(RayAccumulator& acc, const HostPagedRay& r, int, int, float visibility) const {
        const float v = value(r, positionAtStep(r, r.hitStep), r.hitStep);
        return compositePlane(acc, table.data() + f.planeTableOffset, f.tfCount,
                              v * f.tfScale + f.tfOffset, f.ambient, visibility);
    }
};

// One frame of the device on the pool: interval-major DO (or EA), the flags cleared first.
template <typename Voxel>
Image replayFrame(const Scene& scene, int size, HostPool<Voxel>& pool) {
    std::fill(pool.flags.begin(), pool.flags.end(), kBrickUntouched);
    const PreparedFrame prepared = prepareFrame(scene, size, size);
    const FrameConstants& f = prepared.constants;
    const HostPagedOps<Voxel> ops{f, prepared.table, {&pool}};
    const std::size_t pixels = static_cast<std::size_t>(size) * size;
    std::vector<Float4> accumulators(pixels, Float4{0.0f, 0.0f, 0.0f, 0.0f});
    if (!f.directionalOcclusion) {
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const HostPagedRay r = ops.ray(x, y);
                RayAccumulator acc;
                for (int k = r.kBegin; k <= r.kEnd && !acc.terminated; ++k)
                    composite(acc, ops.sample(r, k), f.ambient, 1.0f, f.earlyTermination);
                if (r.kHit != kNoHit) ops.hit(acc, r, x, y, 1.0f);
                accumulators[static_cast<std::size_t>(y) * size + x] = {acc.r, acc.g, acc.b, acc.a};
            }
        return imageOf(accumulators, size, size);
    }
    std::vector<float> a(pixels, 1.0f), b(pixels, 1.0f);
    for (int m = 0; m < f.intervals; ++m) {
        const std::vector<float>& current = m % 2 == 0 ? a : b;
        std::vector<float>& next = m % 2 == 0 ? b : a;
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * size + x;
                next[i] = occlusionIntervalPixel(f, ops, m, x, y, ImageBuffer{current.data(), size},
                                                 &accumulators[i]);
            }
    }
    return imageOf(accumulators, size, size);
}

// A snapshot of exactly what the pool holds.
template <typename Voxel>
std::shared_ptr<BrickedVolume> poolSnapshot(const BrickPyramid<Voxel>& pyramid,
                                            const HostPool<Voxel>& pool, bool levelOfDetail) {
    return pyramid.snapshot(
        [&](const BrickId& id) {
            return pool.residency
                       .pageTable()[static_cast<std::size_t>(pool.residency.pageOf(id))] !=
                   kNotInPool;
        },
        levelOfDetail);
}

struct Rounds {
    int frames = 0;
    std::size_t uploads = 0, skipped = 0;
    Image last;
    std::vector<BrickId> hostMissing;
};

// Frames with ray-guided uploads after each, as the renderer runs them, until a frame asks for
// nothing it can have (at most maxFrames).
template <typename Voxel>
Rounds converge(const Scene& scene, int size, HostPool<Voxel>& pool, int maxFrames = 12) {
    Rounds r;
    pool.copy(pool.residency.pinCoarsest(*scene.bricks));
    while (r.frames < maxFrames) {
        r.last = replayFrame(scene, size, pool);
        ++r.frames;
        const auto plan = pool.residency.afterFrame(pool.flags.data(), *scene.bricks);
        pool.copy(plan.uploads);
        r.uploads += plan.uploads.size();
        r.skipped = plan.skipped;
        r.hostMissing = plan.hostMissing;
        if (plan.uploads.empty()) break;
    }
    return r;
}

Image cpuFrame(const Scene& scene, int size, RenderStats* stats = nullptr) {
    Image image;
    image.resize(size, size);
    const RenderStats s = CpuRenderer(2).render(scene, image);
    if (stats) *stats = s;
    return image;
}

std::size_t pagesIn(const BrickedVolume& layout) {
    std::size_t n = 0;
    for (const auto& level : layout.levels) n += level.pages.size();
    return n;
}

// Everything on the host, a pool for every brick: the rounds converge and the last frame is the
// CPU's streamed frame (and so the in-core one) bit for bit, at full and at coarse footprints.
template <typename Voxel>
void fullPoolIsTheCpuImage(Shading shading, int brickSize, bool levelOfDetail, int size) {
    StreamedFixture f(std::is_same_v<Voxel, float>, shading);
    const auto pyramid = pyramidOf<Voxel>(f, brickSize);
    const Scene scene = streamedScene(
        f.base.scene, pyramid.snapshot([](const BrickId&) { return true; }, levelOfDetail));
    HostPool<Voxel> pool(pyramid.layout, pagesIn(pyramid.layout));
    const Rounds rounds = converge(scene, size, pool);
    EXPECT_GE(rounds.frames, 2);  // the first frame has only the coarsest level
    EXPECT_GT(rounds.uploads, 0u);
    EXPECT_EQ(rounds.skipped, 0u);
    EXPECT_TRUE(rounds.hostMissing.empty());
    EXPECT_EQ(differingPixels(rounds.last, cpuFrame(scene, size)), 0u);
    if (levelOfDetail) {  // the footprints ask for a level between the finest and the coarsest
        bool intermediate = false;
        for (std::size_t page = 0; page < pool.flags.size(); ++page) {
            const int level = pool.residency.brickOf(static_cast<int>(page)).level;
            intermediate |= pool.flags[page] == kBrickUsed && level > 0 &&
                            level + 1 < static_cast<int>(pyramid.layout.levels.size());
        }
        EXPECT_TRUE(intermediate);
    }
}

}  // namespace

TEST(PagedReplay, FullPoolGivesTheCpuImageUInt8DO) {
    fullPoolIsTheCpuImage<uint8_t>(Shading::DirectionalOcclusion, 8, false, 64);
}
TEST(PagedReplay, FullPoolGivesTheCpuImageFloatDO) {
    fullPoolIsTheCpuImage<float>(Shading::DirectionalOcclusion, 12, false, 64);
}
TEST(PagedReplay, FullPoolGivesTheCpuImageFloatEA) {
    fullPoolIsTheCpuImage<float>(Shading::EmissionAbsorption, 16, false, 64);
}
TEST(PagedReplay, FullPoolGivesTheCpuImageAtCoarseFootprints) {
    fullPoolIsTheCpuImage<uint8_t>(Shading::DirectionalOcclusion, 8, true, 22);
}

// A pool of a few slots: the rounds stop once every slot holds a brick the view reads, with the
// rest skipped; that frame is the CPU's frame of a snapshot of what the pool holds, bit for bit,
// and wants exactly the bricks the CPU finds missing there.
TEST(PagedReplay, SmallPoolConvergesToTheCpuImageOfItsResidency) {
    StreamedFixture f(false, Shading::DirectionalOcclusion);
    const auto pyramid = pyramidOf<uint8_t>(f, 8);
    const Scene scene =
        streamedScene(f.base.scene, pyramid.snapshot([](const BrickId&) { return true; }, true));
    const std::size_t coarsest = pyramid.layout.levels.back().pages.size();
    HostPool<uint8_t> pool(pyramid.layout, coarsest + 6);
    const Rounds rounds = converge(scene, 48, pool);
    EXPECT_LT(rounds.frames, 12) << "the uploads did not settle";
    EXPECT_GT(rounds.skipped, 0u);
    RenderStats stats;
    const Image cpu =
        cpuFrame(streamedScene(f.base.scene, poolSnapshot(pyramid, pool, true)), 48, &stats);
    EXPECT_EQ(differingPixels(rounds.last, cpu), 0u);
    std::vector<BrickId> wanted;
    for (std::size_t page = 0; page < pool.flags.size(); ++page)
        if (pool.flags[page] == kBrickWanted)
            wanted.push_back(pool.residency.brickOf(static_cast<int>(page)));
    std::sort(wanted.begin(), wanted.end(), [](const BrickId& a, const BrickId& b) {
        return std::tie(a.level, a.index.z, a.index.y, a.index.x) <
               std::tie(b.level, b.index.z, b.index.y, b.index.x);
    });
    EXPECT_EQ(wanted, stats.bricks.missing);
    EXPECT_FALSE(wanted.empty());
}

// Bricks the host has not loaded come back as missing for the caller to load, not as uploads;
// the frame samples a coarser level there meanwhile.
TEST(PagedReplay, BricksTheHostLacksAreReportedMissing) {
    StreamedFixture f(true, Shading::DirectionalOcclusion);
    const auto pyramid = pyramidOf<float>(f, 8);
    auto chequer = [](const BrickId& id) {
        return id.level > 0 || (id.index.x + id.index.y + id.index.z) % 2 == 0;
    };
    const Scene scene = streamedScene(f.base.scene, pyramid.snapshot(chequer));
    HostPool<float> pool(pyramid.layout, pagesIn(pyramid.layout));
    const Rounds rounds = converge(scene, 48, pool);
    ASSERT_FALSE(rounds.hostMissing.empty());
    for (const BrickId& id : rounds.hostMissing) EXPECT_FALSE(chequer(id));
    // The pool has the host's level-0 bricks and the coarsest level: only wanted levels are
    // uploaded, so the samples there fall back to the coarsest, as the CPU's do on that residency.
    RenderStats stats;
    const Image cpu =
        cpuFrame(streamedScene(f.base.scene, poolSnapshot(pyramid, pool, false)), 48, &stats);
    EXPECT_EQ(differingPixels(rounds.last, cpu), 0u);
    EXPECT_EQ(rounds.hostMissing, stats.bricks.missing);
}

// The comparison can fail: a pool whose two slots read each other's voxels.
TEST(PagedReplay, AWrongSlotIsCaught) {
    StreamedFixture f(false, Shading::DirectionalOcclusion);
    const auto pyramid = pyramidOf<uint8_t>(f, 8);
    const Scene scene =
        streamedScene(f.base.scene, pyramid.snapshot([](const BrickId&) { return true; }));
    HostPool<uint8_t> pool(pyramid.layout, pagesIn(pyramid.layout));
    converge(scene, 48, pool);
    pool.swapped = static_cast<int32_t>(pyramid.layout.levels.back().pages.size()) + 3;
    EXPECT_GT(differingPixels(replayFrame(scene, 48, pool), cpuFrame(scene, 48)), 0u);
}

// The residency on its own: the coarsest level pinned in the first slots; uploads coarsest level
// first into free slots, then into the slot read longest ago, never one the frame read.
TEST(BrickPoolResidency, EvictsTheSlotReadLongestAgoNeverOneTheFrameRead) {
    const BrickedVolume layout = BrickedVolume::layout({32, 32, 32}, 8, 16);  // 64 + 8 bricks
    BrickedVolume snapshot = layout;
    std::vector<uint8_t> voxels(512);
    for (auto& level : snapshot.levels)
        for (auto& page : level.pages) page = voxels.data();
    BrickPoolResidency pool(layout, 8 + 3, 1);
    const auto pinned = pool.pinCoarsest(snapshot);
    ASSERT_EQ(pinned.size(), 8u);
    for (const PoolUpload& u : pinned) EXPECT_LT(u.slot, 8);
    EXPECT_EQ(pinned[0].bytes, 512u);

    std::vector<uint8_t> flags(pool.pages(), kBrickUntouched);
    auto frame = [&](std::initializer_list<int> read, std::initializer_list<int> wanted) {
        std::fill(flags.begin(), flags.end(), kBrickUntouched);
        for (int p : read) flags[static_cast<std::size_t>(p)] = kBrickUsed;
        for (int p : wanted) flags[static_cast<std::size_t>(p)] = kBrickWanted;
        return pool.afterFrame(flags.data(), snapshot);
    };
    auto slotOf = [&](int page) { return pool.pageTable()[static_cast<std::size_t>(page)]; };
    auto plan = frame({64}, {5, 6, 7, 65});  // 65: a coarsest brick already in the pool
    ASSERT_EQ(plan.uploads.size(), 3u);
    EXPECT_EQ(plan.skipped, 0u);
    for (int page : {5, 6, 7}) EXPECT_GE(slotOf(page), 8);
    plan = frame({5, 6, 64}, {9});  // 7 not read this frame: its slot goes
    ASSERT_EQ(plan.uploads.size(), 1u);
    EXPECT_EQ(plan.uploads[0].slot, slotOf(9));
    EXPECT_EQ(slotOf(7), kNotInPool);
    plan = frame({5, 6, 9}, {10, 11});  // every slot read: nothing to evict
    EXPECT_TRUE(plan.uploads.empty());
    EXPECT_EQ(plan.skipped, 2u);
    plan = frame({6, 9}, {10});  // 5 was read two frames ago (6, 9 now): 5 goes
    ASSERT_EQ(plan.uploads.size(), 1u);
    EXPECT_EQ(slotOf(5), kNotInPool);
    EXPECT_NE(slotOf(10), kNotInPool);
    EXPECT_EQ(pool.brickOf(64).level, 1);
    EXPECT_EQ(pool.pageOf(pool.brickOf(37)), 37);
    EXPECT_THROW(BrickPoolResidency(layout, 7, 1), RenderError);  // under the coarsest level
}
