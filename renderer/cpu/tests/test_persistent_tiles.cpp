// The persistent-tile schedule (PersistentTiles.h), the design for the CUDA backend's next
// schedule, replayed on the host with threads standing in for the blocks: every tile keeps its
// buffers and accumulators for the whole frame, exchanges only its ring with the tiles around it
// through two exchange images and per-tile progress counters, and no barrier spans the image.
// It must give the CPU renderer's image bit for bit, whatever the tile size and the number of
// threads, and no tile may run more than one interval ahead of a tile it reads from.
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "SceneBuilders.h"
#include "ScheduleReplay.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/PersistentTiles.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

struct TilePlan {
    int tileWidth = 64, tileHeight = 32;
    int threads = 2;  // "blocks"; tile t belongs to thread t mod threads, as to a resident block
    bool exchangeHalos = true;  // a deliberate bug when false: every halo stays at B ≡ 1
    // As the CUDA kernel does: a tile whose occlusion window says interval m changes nothing it
    // writes, or nothing anyone reads (intervalSkips), neither waits nor computes, and only moves
    // its counter on (so its lead over a tile that waits for it can exceed one interval).
    bool skipByWindows = false;
};

struct TileReplay {
    Image image;
    int tiles = 0;
    int largestLead = 0;  // how far a tile read from was ahead when a tile started an interval
    int skipped = 0;      // tile-intervals skipped by their windows
};

TileReplay replayPersistent(const Scene& scene, int width, int height, const TilePlan& plan) {
    const PreparedFrame prepared = prepareFrame(scene, width, height);
    const FrameConstants& f = prepared.constants;
    const HostRayOps ops = hostRayOps(scene, prepared, true);
    const TileGrid grid = tileGrid(f, plan.tileWidth, plan.tileHeight);
    const int reach = tapReachPixels(f);
    const std::size_t pixels = static_cast<std::size_t>(width) * height;
    // B_0 ≡ 1 everywhere: in both exchange images and in every tile's memory.
    std::vector<float> exchange[2] = {std::vector<float>(pixels, 1.0f),
                                      std::vector<float>(pixels, 1.0f)};
    const std::vector<float> ones(pixels, 1.0f);
    struct TileMemory {
        std::vector<float> local, next;
        std::vector<Float4> accumulators;
    };
    std::vector<TileMemory> memory(static_cast<std::size_t>(grid.count()));
    for (int t = 0; t < grid.count(); ++t) {
        const PixelRect tile = grid.tile(f, t);
        const auto window =
            static_cast<std::size_t>(rectArea(growClipped(tile, reach, width, height)));
        memory[t].local.assign(window, 1.0f);
        memory[t].next.assign(window, 1.0f);
        memory[t].accumulators.assign(static_cast<std::size_t>(rectArea(tile)), Float4{0, 0, 0, 0});
    }
    const std::vector<IntervalRange> windows =
        tileOcclusionWindows(tileActivityOnHost(f, plan.tileWidth, plan.tileHeight), grid.tilesX,
                             grid.tilesY, plan.tileWidth, plan.tileHeight, reach);
    std::vector<std::atomic<int>> done(static_cast<std::size_t>(grid.count()));
    for (auto& d : done) d.store(0);
    std::atomic<int> largestLead{0}, skipped{0};
    auto block = [&](int b) {
        for (int m = 0; m < f.intervals; ++m)
            for (int t = b; t < grid.count(); t += plan.threads) {
                if (plan.skipByWindows && intervalSkips(windows[static_cast<std::size_t>(t)], m)) {
                    done[static_cast<std::size_t>(t)].store(m + 1, std::memory_order_release);
                    ++skipped;
                    continue;
                }
                const PixelRect around = grid.touching(f, t, reach);
                for (int ty = around.y0; ty < around.y1; ++ty)
                    for (int tx = around.x0; tx < around.x1; ++tx) {
                        const int u = ty * grid.tilesX + tx;
                        if (u == t) continue;
                        int seen;
                        while ((seen = done[u].load(std::memory_order_acquire)) < m)
                            std::this_thread::yield();
                        int lead = largestLead.load();
                        while (seen - m > lead &&
                               !largestLead.compare_exchange_weak(lead, seen - m)) {
                        }
                    }
                TileMemory& mine = memory[static_cast<std::size_t>(t)];
                persistentTileInterval(f, SerialTeam{}, ops, grid.tile(f, t), m, reach,
                                       plan.exchangeHalos ? exchange[m % 2].data() : ones.data(),
                                       exchange[(m + 1) % 2].data(), mine.local.data(),
                                       mine.next.data(), mine.accumulators.data());
                std::swap(mine.local, mine.next);
                done[static_cast<std::size_t>(t)].store(m + 1, std::memory_order_release);
            }
    };
    std::vector<std::thread> blocks;
    for (int b = 1; b < plan.threads; ++b) blocks.emplace_back(block, b);
    block(0);
    for (auto& thread : blocks) thread.join();

    TileReplay out;
    out.tiles = grid.count();
    out.largestLead = largestLead.load();
    out.skipped = skipped.load();
    out.image.resize(width, height);
    for (int t = 0; t < grid.count(); ++t) {
        const PixelRect tile = grid.tile(f, t);
        for (int i = 0; i < rectArea(tile); ++i) {
            const Float4 p =
                memory[static_cast<std::size_t>(t)].accumulators[static_cast<std::size_t>(i)];
            out.image.at(tile.x0 + i % rectWidth(tile), tile.y0 + i / rectWidth(tile)) =
                glm::vec4(p.x, p.y, p.z, p.w);
        }
    }
    return out;
}

}  // namespace

TEST(PersistentTiles, TouchingTilesAreTheEightNeighboursOrMoreAtNarrowEdges) {
    FrameConstants f{};
    f.width = 131;
    f.height = 97;
    const TileGrid grid = tileGrid(f, 64, 32);  // 3 × 4 tiles: the last column 3 wide, row 1 high
    EXPECT_EQ(grid.count(), 12);
    const PixelRect inner = grid.touching(f, 4, 2);  // tile (1, 1)
    EXPECT_EQ(inner.x0, 0);
    EXPECT_EQ(inner.x1, 3);
    EXPECT_EQ(inner.y0, 0);
    EXPECT_EQ(inner.y1, 3);
    // Tile (0, 2), whose halo reaches through the 1-pixel last row: only rows 1–3 of tiles.
    const PixelRect edge = grid.touching(f, 6, 2);
    EXPECT_EQ(edge.y0, 1);
    EXPECT_EQ(edge.y1, 4);
    EXPECT_EQ(edge.x1, 2);
}

TEST(PersistentTiles, ReplayGivesTheCpuImageBitForBit) {
    OcclusionFixture fx;
    int reachAboveOne = 0;
    for (const ReplayView& c : kReplayViews) {
        applyView(fx, c);
        const int width = 131, height = 97;  // not multiples of the tiles: clipped edge tiles
        const Image reference = cpuImage(fx.scene, width, height);
        reachAboveOne += tapReachPixels(prepareFrame(fx.scene, width, height).constants) > 1;
        for (const TilePlan plan :
             {TilePlan{64, 32, 1}, TilePlan{64, 32, 2}, TilePlan{16, 8, 3}, TilePlan{5, 3, 7},
              TilePlan{128, 32, 2, true, true}, TilePlan{16, 8, 3, true, true},
              TilePlan{5, 3, 7, true, true}}) {
            const TileReplay replay = replayPersistent(fx.scene, width, height, plan);
            EXPECT_EQ(differingPixels(replay.image, reference), 0u)
                << "view az " << c.azimuth << " el " << c.elevation << " db " << c.interval
                << ", tiles " << plan.tileWidth << "x" << plan.tileHeight << ", threads "
                << plan.threads << (plan.skipByWindows ? ", skipping by windows" : "");
            if (plan.skipByWindows) {
                EXPECT_GT(replay.skipped, 0) << "nothing was skipped";
            } else {
                EXPECT_LE(replay.largestLead, 1) << "tiles drifted apart";
            }
        }
    }
    EXPECT_GT(reachAboveOne, 0);
}

TEST(PersistentTiles, ReplayComparisonIsSharp) {
    // Tiles that never receive their neighbours' rings see no occlusion from across their
    // edges: caught, in a good share of the pixels the volume covers.
    OcclusionFixture fx;
    fx.view(30, 20, false);
    fx.scene.params.occlusionInterval = 1;
    const int width = 64, height = 48;
    const Image reference = cpuImage(fx.scene, width, height);
    TilePlan isolated{8, 8, 2};
    isolated.exchangeHalos = false;
    const TileReplay broken = replayPersistent(fx.scene, width, height, isolated);
    std::size_t covered = 0;
    for (const glm::vec4& p : reference.pixels) covered += p.a > 0.0f;
    EXPECT_GT(differingPixels(broken.image, reference), covered / 4);
    // The same tiles with their rings: exact.
    EXPECT_EQ(
        differingPixels(replayPersistent(fx.scene, width, height, {8, 8, 2}).image, reference), 0u);
}
