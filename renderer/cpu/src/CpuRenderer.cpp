#include "penumbra/render/CpuRenderer.h"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <thread>

#include "BrickedSampler.h"
#include "OcclusionKernels.h"
#include "VolumeSampler.h"
#include "penumbra/render/Downsample.h"
#include "penumbra/render/RayMath.h"

namespace penumbra::render {
namespace cpu {

struct Window {
    int first;   // B_j(p) may differ from 1 only for j ≥ first
    int needed;  // B_j(p) is read only for j ≤ needed
};
struct RowSpan {
    int first, last;  // intervals in which anything happens in a row
    int xFrom, xTo;   // the pixels of the row to which anything ever happens
};
struct RowScratch {
    std::vector<float> transmittance;
    // Row `slot` of the transmittance rows (padded by 8), growing the storage on first use.
    float* transmittanceRow(int slot, int width) {
        const std::size_t stride = static_cast<std::size_t>(width) + 8;
        if (transmittance.size() < stride * (slot + 1)) transmittance.resize(stride * (slot + 1));
        return transmittance.data() + stride * slot;
    }
};

// A frame's per-pixel state, kept by the renderer from one frame to the next: allocating and
// clearing it anew each frame (about 110 bytes a pixel) cost 60–80 ms at 1024² on the dev VM, on
// one thread before the others started, mostly in page faults.
struct FrameStorage {
    RayStates rays;
    std::vector<Window> windows, blockWindows;
    std::vector<int> lastActive, blockLastRead, blockNeeded;
    TileTransformScratch transformScratch;
    std::vector<uint8_t> knownTerminated;
    std::vector<int64_t> first, needScratch;
    std::vector<RowSpan> rowSpans;
    std::vector<IntervalRange> blockSteps;  // {first, last} step: none if first > last
    std::vector<RowScratch> scratch;
    // Which blocks of the blocked copy are transparent under the frame's table (clearBlocks),
    // and what they were found for.
    std::vector<uint8_t> clearBlocks;
    uint64_t clearBlocksOf = 0;  // BlockedVolume::serial
    TableAccess clearBlocksFor{};
};

}  // namespace cpu

namespace {

// The scene's horizon surfaces as the shared ray code reads them.
SurfaceSet surfaceSet(const Scene& scene) {
    SurfaceSet set{};
    set.count = static_cast<int>(std::min<std::size_t>(scene.surfaces.size(), kMaxSurfaces));
    for (int i = 0; i < set.count; ++i) {
        const HeightFieldSurface& s = scene.surfaces[static_cast<std::size_t>(i)];
        set.surface[i] = {s.heights,           s.colours,   scene.volume.dims.y,
                          scene.volume.dims.z, s.minHeight, s.maxHeight};
    }
    return set;
}

template <typename Voxel, CpuRenderer::Weights Mode>
class FrameRenderer {
  public:
    // `coarse`, if not null, is the copy with every other trace (everyOtherTrace) that the rays
    // sample instead of the scene's volume: their voxel-space origin and step are mapped onto it.
    // `blocked`, if not null, is the blocked copy of the volume sampled (BlockedVolume), which the
    // vector march reads instead.
    FrameRenderer(const PreparedFrame& prepared, const Scene& scene, const VolumeView* coarse,
                  const cpu::BlockedVolume* blocked, int threads, bool vectorised, Image& image,
                  std::vector<float>& a, std::vector<float>& b, cpu::FrameStorage& storage,
                  std::function<bool()> cancelled)
        : cancelled_(std::move(cancelled)),
          f_(prepared.constants),
          table_(prepared.table),
          image_(image),
          threads_(threads),
          vectorised_(vectorised && cpu::haveAvx2()),
          rays_(storage.rays),
          ones_(static_cast<std::size_t>(prepared.constants.width) + 8, 1.0f),
          current_(&a),
          next_(&b),
          windows_(storage.windows),
          lastActive_(storage.lastActive),
          knownTerminated_(storage.knownTerminated),
          first_(storage.first),
          needScratch_(storage.needScratch),
          blockLastRead_(storage.blockLastRead),
          blockNeeded_(storage.blockNeeded),
          transformScratch_(storage.transformScratch),
          blockWindows_(storage.blockWindows),
          rowSpans_(storage.rowSpans),
          blockSteps_(storage.blockSteps),
          scratch_(storage.scratch),
          storage_(storage) {
        const VolumeView& volume = coarse ? *coarse : scene.volume;
        coarse_ = coarse != nullptr;
        // A streamed volume is sampled brick by brick, in scalar code only.
        if (scene.bricks) bricked_ = std::make_unique<Bricked>(*scene.bricks);
        surfaces_ = surfaceSet(scene);
        sampler_ = {static_cast<const Voxel*>(volume.voxels),
                    volume.dims.x,
                    volume.dims.y,
                    volume.dims.z,
                    volume.dims.x,
                    static_cast<std::ptrdiff_t>(volume.dims.x) * volume.dims.y};
        // The vector march indexes voxels in 32 bits, reads them in x-pairs and computes exact
        // trilinear weights.
        vectorMarch_ = vectorised_ && !bricked_ && Mode == CpuRenderer::Weights::Exact &&
                       cpu::vectorMarchReads(volume.dims.x, volume.voxelCount());
        volumeAccess_ = {volume.voxels, volume.dims.x, volume.dims.y,
                         volume.dims.z, volume.dims.x, volume.dims.x * volume.dims.y};
        volumeAccess_.allFinite = volume.format == VoxelFormat::UInt8;
        if (blocked && vectorMarch_) {
            volumeAccess_.blocked = blocked->voxels();
            volumeAccess_.blocksX = blocked->blocksX;
            volumeAccess_.blocksY = blocked->blocksY;
            volumeAccess_.allFinite = volumeAccess_.allFinite || blocked->allFinite;
        }
        tableAccess_ = {reinterpret_cast<const float*>(table_.data()), f_.tfCount, f_.tfScale,
                        f_.tfOffset};
        cpu::transparentPairs(tableAccess_);
        if (volumeAccess_.blocked) findClearBlocks(*blocked);
    }

    uint64_t run() {
        rays_.resize(static_cast<std::size_t>(f_.width) * f_.height);
        if (bricked_) {
            cursors_.assign(static_cast<std::size_t>(threads_), WorkerCursor{});
            cpu::BrickAccess access{};
            vectorBricks_ =
                vectorised_ && Mode == CpuRenderer::Weights::Exact && bricked_->describe(access);
            for (WorkerCursor& w : cursors_) {
                w.access = access;
                w.access.fallback = &brickedFallback;
                w.access.context = &w;
                w.access.coarserSamples = &w.cursor.coarser;
                w.frame = this;
            }
            footprintAt_.assign(static_cast<std::size_t>(f_.width) * f_.height, 0.0f);
            footprintPerStep_.assign(footprintAt_.size() + 8, 0.0f);  // vector loads: padded
            footprintAt_.resize(footprintPerStep_.size(), 0.0f);
            if (bricked_->levelOfDetail())
                for (WorkerCursor& w : cursors_) {
                    w.access.footprintAt = footprintAt_.data();
                    w.access.footprintPerStep = footprintPerStep_.data();
                }
        }
        samples_.assign(static_cast<std::size_t>(threads_), 0);
        if (f_.directionalOcclusion)
            runDirectionalOcclusion();
        else
            runEmissionAbsorption();
        uint64_t total = 0;
        for (uint64_t s : samples_) total += s;
        return total;
    }

    std::vector<float>* finalBuffer() const { return current_; }
    BrickUse brickUse() const {
        if (!bricked_) return {};
        BrickUse use = bricked_->use();
        for (const auto& c : cursors_) use.coarserSamples += c.cursor.coarser;
        return use;
    }
    int intervalsRun() const { return intervalsRun_; }
    bool wasCancelled() const { return wasCancelled_; }

  private:
    std::function<bool()> cancelled_;

    float tableCoordinate(float sample) const { return sample * f_.tfScale + f_.tfOffset; }

    void writePixel(int px, int py, const RayAccumulator& acc) {
        image_.at(px, py) = glm::vec4(acc.r, acc.g, acc.b, acc.a);
    }

    // Runs body(worker) on every worker thread and waits.
    template <typename Body>
    void onWorkers(Body&& body) {
        std::vector<std::thread> pool;
        for (int t = 1; t < threads_; ++t) pool.emplace_back([&, t] { body(t); });
        body(0);
        for (auto& t : pool) t.join();
    }

    // The blocks of the blocked copy in which every sample has α = 0 under this frame's table,
    // kept from frame to frame while the copy and the table's transparent run stay the same.
    void findClearBlocks(const cpu::BlockedVolume& blocked) {
        const cpu::TableAccess& was = storage_.clearBlocksFor;
        if (storage_.clearBlocksOf != blocked.serial || was.count != tableAccess_.count ||
            was.scale != tableAccess_.scale || was.offset != tableAccess_.offset ||
            was.clearFrom != tableAccess_.clearFrom || was.clearTo != tableAccess_.clearTo) {
            cpu::clearBlocks(blocked, tableAccess_, storage_.clearBlocks);
            storage_.clearBlocksOf = blocked.serial;
            storage_.clearBlocksFor = tableAccess_;
        }
        clearBlocked_ = &blocked;
    }

    // The ray's steps without its leading and trailing samples in transparent blocks: each would
    // add 0 to every channel and multiply its transmittance by 1, so leaving them out changes no
    // value; and the occlusion windows, computed from the steps, shrink with them.
    void trimClearEnds(RaySetup& ray) const {
        if (!clearBlocked_ || ray.kBegin > ray.kEnd) return;
        const cpu::BlockedVolume& blocked = *clearBlocked_;
        const float maxX = static_cast<float>(sampler_.nx - 1),
                    maxY = static_cast<float>(sampler_.ny - 1),
                    maxZ = static_cast<float>(sampler_.nz - 1);
        // The sample's cell as the vector march finds it (whose max takes 0 for a NaN, as
        // std::max(0, NaN) does).
        auto clearAt = [&](int k) {
            const Float3 u = samplePosition(ray, k);
            const int x0 = static_cast<int>(std::min(std::max(0.0f, u.x), maxX)),
                      y0 = static_cast<int>(std::min(std::max(0.0f, u.y), maxY)),
                      z0 = static_cast<int>(std::min(std::max(0.0f, u.z), maxZ));
            return storage_.clearBlocks[blocked.blockOf(x0, y0, z0)] != 0;
        };
        int first = ray.kBegin;
        while (first <= ray.kEnd && clearAt(first)) ++first;
        if (first > ray.kEnd) {
            ray.kBegin = ray.kEnd + 1;  // no sample left
            return;
        }
        int last = ray.kEnd;
        while (clearAt(last)) --last;  // stops at `first` at the latest
        ray.kBegin = first, ray.kEnd = last;
    }

    // The ray of pixel (x, y), stopped at the nearest horizon surface, if any (its shaded colour
    // is kept for compositing).
    void setUpRay(int x, int y) {
        const std::size_t i = static_cast<std::size_t>(y) * f_.width + x;
        if (surfaces_.count == 0) {
            RaySetup ray = onSampledVolume(setupRay(f_, x, y));
            trimClearEnds(ray);
            rays_.set(i, ray);
            if (bricked_) setUpFootprint(i, x, y, ray);
            return;
        }
        const SurfaceHit hit = intersectSurfaces(f_, surfaces_, x, y);
        RaySetup ray = onSampledVolume(setupRay(f_, x, y, hit.t));
        trimClearEnds(ray);
        rays_.set(i, ray);
        if (bricked_) setUpFootprint(i, x, y, ray);
        if (ray.hitSurface) {
            rays_.surfaceR[i] = hit.colour.x;
            rays_.surfaceG[i] = hit.colour.y;
            rays_.surfaceB[i] = hit.colour.z;
        }
    }

    // A streamed volume's level of detail along ray i: its pixel footprint in level-0 voxels at
    // step k is footprintAt_[i] + footprintPerStep_[i] · k (rayFootprint, PagedVolume.h).
    void setUpFootprint(std::size_t i, int x, int y, const RaySetup& ray) {
        if (!bricked_->levelOfDetail()) return;
        const FootprintLine line = rayFootprint(f_, x, y, ray);
        footprintPerStep_[i] = line.perStep;
        footprintAt_[i] = line.at;
    }
    int levelAt(std::size_t i, float k) const {
        return bricked_->levelFor(footprintAt_[i] + footprintPerStep_[i] * k);
    }

    // The ray with its sample positions in the coordinates of the volume sampled: the coarse
    // level's where there is one (its steps, hits and depths stay those of the scene's volume).
    RaySetup onSampledVolume(RaySetup ray) const {
        if (!coarse_) return ray;
        // Coarse voxel (x, j, k) is voxel (x, 2j, 2k).
        const Float3 o = ray.originVoxel, s = ray.stepVoxel;
        ray.originVoxel = {o.x, 0.5f * o.y, 0.5f * o.z};
        ray.stepVoxel = {s.x, 0.5f * s.y, 0.5f * s.z};
        return ray;
    }

    // The slice plane or surface of ray i (at its step slot kHit): an opaque sample with
    // V = visibility. Returns the factor it applies to the ray's transmittance (0).
    float compositePlaneOf(std::size_t i, float visibility, int worker) {
        const RaySetup ray = rays_.setup(i);
        RayAccumulator acc = rays_.accumulator(i);
        float factor;
        if (ray.hitSurface) {
            factor =
                compositeSurface(acc, {rays_.surfaceR[i], rays_.surfaceG[i], rays_.surfaceB[i]},
                                 f_.ambient, visibility, f_.surfaceReveal);
        } else {
            float value;
            if (bricked_) {
                value = (*bricked_)(positionAtStep(ray, ray.hitStep), levelAt(i, ray.hitStep),
                                    cursors_[static_cast<std::size_t>(worker)].cursor);
            } else {
                value = sampler_(positionAtStep(ray, ray.hitStep));
            }
            factor = compositePlane(acc, table_.data() + f_.planeTableOffset, f_.tfCount,
                                    tableCoordinate(value), f_.ambient, visibility);
        }
        rays_.setAccumulator(i, acc);
        return factor;
    }

    // Scalar march of one ray over steps [first, last]: returns its transmittance.
    float marchScalar(std::size_t i, int first, int last, float visibility, bool stopWhenTerminated,
                      uint64_t& samples, int worker) {
        const RaySetup ray = rays_.setup(i);
        RayAccumulator acc = rays_.accumulator(i);
        float transmittance = 1.0f;
        if (bricked_) {
            // The worker's cursor: the rays it marches in turn are neighbours, mostly in the same
            // brick.
            typename Bricked::Cursor& cursor = cursors_[static_cast<std::size_t>(worker)].cursor;
            for (int k = first; k <= last; ++k) {
                if (stopWhenTerminated && acc.terminated) break;
                const float value =
                    (*bricked_)(samplePosition(ray, k), levelAt(i, static_cast<float>(k)), cursor);
                const Float4 s = classify(table_.data(), f_.tfCount, tableCoordinate(value));
                composite(acc, s, f_.ambient, visibility, f_.earlyTermination);
                transmittance *= 1.0f - s.w;
                ++samples;
            }
            rays_.setAccumulator(i, acc);
            return transmittance;
        }
        for (int k = first; k <= last; ++k) {
            if (stopWhenTerminated && acc.terminated) break;
            const Float4 s = classify(table_.data(), f_.tfCount,
                                      tableCoordinate(sampler_(samplePosition(ray, k))));
            composite(acc, s, f_.ambient, visibility, f_.earlyTermination);
            transmittance *= 1.0f - s.w;
            ++samples;
        }
        rays_.setAccumulator(i, acc);
        return transmittance;
    }

    // Emission-absorption: every ray is independent, so each marches to its end in one go.
    void runEmissionAbsorption() {
        std::atomic<int> nextRow{0};
        onWorkers([&](int worker) {
            uint64_t samples = 0;
            for (int y; (y = nextRow.fetch_add(1)) < f_.height;) {
                if (cancelled_ && cancelled_()) {
                    wasCancelled_ = true;
                    break;
                }
                const std::size_t rowStart = static_cast<std::size_t>(y) * f_.width;
                for (int x = 0; x < f_.width; ++x) setUpRay(x, y);
                if (vectorMarch_) {
                    samples += cpu::marchRangeAvx2<Voxel>(
                        volumeAccess_, tableAccess_, f_.ambient, f_.earlyTermination, true, rays_,
                        rowStart, f_.width, std::numeric_limits<int>::min(),
                        std::numeric_limits<int>::max(), nullptr, nullptr);
                } else if (vectorBricks_) {
                    samples += cpu::marchBrickedRangeAvx2<Voxel>(
                        cursors_[static_cast<std::size_t>(worker)].access, tableAccess_, f_.ambient,
                        f_.earlyTermination, true, rays_, rowStart, f_.width,
                        std::numeric_limits<int>::min(), std::numeric_limits<int>::max(), nullptr,
                        nullptr);
                } else {
                    for (int x = 0; x < f_.width; ++x)
                        marchScalar(rowStart + x, rays_.kBegin[rowStart + x],
                                    rays_.kEnd[rowStart + x], 1.0f, true, samples, worker);
                }
                for (int x = 0; x < f_.width; ++x) {
                    if (rays_.kHit[rowStart + x] != kNoHit)
                        compositePlaneOf(rowStart + x, 1.0f, worker);
                    writePixel(x, y, rays_.accumulator(rowStart + x));
                }
            }
            samples_[static_cast<std::size_t>(worker)] = samples;
        });
    }

    // Directional occlusion. In interval m a ray composites its samples with V = B_m(pixel);
    // then B_{m+1}(pixel) = mean of 8 taps of B_m · Π(1 − α) over the interval's samples, and
    // B_{m+1} of a row reads B_m only within R = tapReachPixels rows of it.
    //
    // The rows are swept in skewed strips (time skewing), so that a strip's rays and buffer rows
    // stay in the core's cache for H/R intervals and no barrier spans the image: strip s runs
    // interval m on rows [s·H − m·R, (s+1)·H − m·R) (clipped to the image), moving up R rows per
    // interval. Its rows read B_m of their own rows and the R rows on either side: from its own
    // previous interval, and, for the rows above its top edge, from strip s − 1's previous
    // interval (which covers them as H ≥ 2R). So strip s starts interval m once strip s − 1 has
    // finished interval m − 1: one wait per strip and interval. With two
    // buffers by parity that wait also keeps every write clear of rows still to be read (strip
    // s − 1 may run ahead; strip s + 1 trails). Every row-interval runs the same code as in the
    // interval-major order, so the image is the same bit for bit, whatever the thread count.
    void runDirectionalOcclusion() {
        const int w = f_.width, h = f_.height;
        // Padded by 8: vector loads of a row's last pixels may read past the end (never used).
        current_->assign(static_cast<std::size_t>(w) * h + 8, 1.0f);
        next_->assign(static_cast<std::size_t>(w) * h + 8, 1.0f);
        bufferExtents_.assign(2 * static_cast<std::size_t>(h), cpu::PixelRange{});
        std::vector<float>* buffers[2] = {current_, next_};  // B_m is buffers[m % 2]
        scratch_.resize(static_cast<std::size_t>(threads_));
        std::atomic<int> nextRow{0};
        const int intervals = f_.intervals, reach = std::max(1, render::tapReachPixels(f_));
        // Strips of about 4 MiB of ray state and buffers (~96 bytes a pixel), 2R rows at least:
        // at 1024² that is 40 rows, reused for 40 intervals. Measured (docs/performance.md):
        // 256 KiB strips (2 rows at 1024²) gained nothing over the interval-major order, 1.5 MiB
        // and 4 MiB about 1.5× at 1024².
        // A small image fits the cache whole: there the strips are cut so that every thread has
        // about four in the pipeline (a 131-row frame once had 3, and the threads waited on each
        // other a quarter of the time).
        const int rowBytes = w * 96;
        const int forThreads = (h + 4 * threads_ - 1) / (4 * threads_);
        const int height =
            std::max(2 * reach,
                     std::min(std::clamp((4096 << 10) / std::max(rowBytes, 1), 2, 64), forThreads));
        const int64_t strips =
            (int64_t(h) + int64_t(std::max(intervals - 1, 0)) * reach) / height + 1;
        auto firstInterval = [&](int64_t strip) {  // the first m at which its rows enter the image
            const int64_t below = strip * height - h + 1;
            return int(std::max<int64_t>(0, below <= 0 ? 0 : (below + reach - 1) / reach));
        };
        auto lastInterval = [&](int64_t strip) {  // the last m at which it still has rows
            return int(std::min<int64_t>(intervals - 1, ((strip + 1) * height - 1) / reach));
        };
        // finished[s]: strip s is done with every interval before this one.
        std::vector<std::atomic<int>> finished(static_cast<std::size_t>(strips));
        std::atomic<int64_t> nextStrip{0};
        // The intervals run in about kEpochs epochs [epochStart, epochEnd). Between two, the
        // workers refresh the needs (scanForNeeds, transformNeeds, applyNeeds), so that the rays
        // that have terminated stop shading entries nobody will read again.
        const int epochLength = std::max(kMinEpochIntervals, (intervals + kEpochs - 1) / kEpochs);
        int epochStart = 0, epochEnd = 0;
        bool windowsReady = false;
        // Whether the workers leave the epoch loop: decided here only, while none of them runs
        // (a worker reading wasCancelled_ after the barrier could see another one's cancellation
        // of the epoch already begun, leave, and strand the others at the next barrier).
        bool stop = false;
        // Each epoch boundary is three barrier phases: the first waits for every strip of the
        // epoch (and computes the windows before the first epoch); the workers then scan their
        // rows for new terminations (scanForNeeds); the second's completion transforms the
        // blocks; the workers apply the result to their rows (applyNeeds); the third's sets up
        // the epoch. On one thread a refresh took a tenth of a 1024² frame.
        int phase = 0;
        bool refreshing = false, applying = false;
        std::vector<char> changedBy(static_cast<std::size_t>(threads_), 0);
        std::barrier sync(threads_, [&]() noexcept {
            if (phase == 0) {
                if (!windowsReady) {
                    computeWindows();  // serial: two raster sweeps
                    windowsReady = true;
                }
            } else if (phase == 1) {
                applying = refreshing && !wasCancelled_ &&
                           std::find(changedBy.begin(), changedBy.end(), 1) != changedBy.end();
                if (applying) transformNeeds();
            } else {
                epochStart = epochEnd;
                epochEnd = std::min(intervals, epochEnd + epochLength);
                for (int64_t s = 0; s < strips; ++s)
                    finished[static_cast<std::size_t>(s)].store(
                        lastInterval(s) < epochStart ? intervals
                                                     : std::max(firstInterval(s), epochStart),
                        std::memory_order_relaxed);
                nextStrip.store(0, std::memory_order_relaxed);
                stop = epochStart >= intervals || wasCancelled_;
                // The end of the epoch about to run is refreshed if another one follows it.
                refreshing = !stop && epochEnd < intervals;
            }
            phase = (phase + 1) % 3;
        });
        blockSteps_.resize(static_cast<std::size_t>(h) * rowBlocks());
        onWorkers([&](int worker) {
            constexpr int kRowsPerClaim = 2;
            for (int y0; (y0 = nextRow.fetch_add(kRowsPerClaim)) < h;)
                for (int y = y0; y < std::min(h, y0 + kRowsPerClaim); ++y) {
                    for (int x = 0; x < w; ++x) setUpRay(x, y);
                    summariseSteps(y);
                }
            uint64_t samples = 0;
            for (;;) {
                // (None of the flags changes while any worker runs: only the completions write
                // them, and a worker that read wasCancelled_ itself could leave the loop alone
                // and strand the others at the next barrier.)
                sync.arrive_and_wait();  // every strip done; → computeWindows() at first
                if (refreshing)
                    changedBy[static_cast<std::size_t>(worker)] = scanForNeeds(worker, epochEnd);
                sync.arrive_and_wait();  // → transformNeeds()
                if (applying) applyNeeds(worker);
                sync.arrive_and_wait();  // → the next epoch's bounds
                if (stop) break;
                const int start = epochStart, end = epochEnd;
                for (int64_t s; (s = nextStrip.fetch_add(1)) < strips;) {
                    if (wasCancelled_) break;
                    if (cancelled_ && cancelled_()) {
                        wasCancelled_ = true;  // a newer frame is wanted
                        break;
                    }
                    std::atomic<int>& mine = finished[static_cast<std::size_t>(s)];
                    const std::atomic<int>* above =
                        s > 0 ? &finished[static_cast<std::size_t>(s - 1)] : nullptr;
                    for (int m = std::max(firstInterval(s), start),
                             last = std::min(lastInterval(s), end - 1);
                         m <= last && !wasCancelled_;) {
                        const bool pair = m + 1 <= last;
                        // A pair (m, m + 1) reads B_{m+1} that strip s − 1 writes in interval m.
                        const int ready = pair ? m + 1 : m;
                        while (above && above->load(std::memory_order_acquire) < ready &&
                               !wasCancelled_)
                            std::this_thread::yield();
                        if (wasCancelled_) break;
                        const int64_t top = s * height - int64_t(m) * reach;
                        if (pair) {
                            samples += processIntervalPair(m, top, height, worker, buffers);
                            mine.store(m + 2, std::memory_order_release);
                            m += 2;
                            continue;
                        }
                        const int yFrom = int(std::max<int64_t>(0, top));
                        const int yTo = int(std::min<int64_t>(h, top + height));
                        const float* current = buffers[m % 2]->data();
                        float* next = buffers[(m + 1) % 2]->data();
                        for (int y = yFrom; y < yTo; ++y)
                            samples += processRow(m, y, worker, current, next);
                        mine.store(m + 1, std::memory_order_release);
                        ++m;
                    }
                    // Done for this epoch (or for good): nothing below may wait on it.
                    mine.store(lastInterval(s) < end ? intervals : std::max(end, firstInterval(s)),
                               std::memory_order_release);
                }
            }
            samples_[static_cast<std::size_t>(worker)] = samples;
        });
        intervalsRun_ = wasCancelled_ ? 0 : intervals;
        current_ = buffers[intervals % 2];
        next_ = buffers[(intervals + 1) % 2];
        current_->resize(static_cast<std::size_t>(w) * h);
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                writePixel(x, y, rays_.accumulator(static_cast<std::size_t>(y) * w + x));
    }

    // Which buffer entries can differ from 1, and which are still needed, per pixel, so that
    // the update skips the rest without changing any result:
    //  - B_j(p) is exactly 1 while no pixel within j·D of p (D: the per-interval reach) has had a
    //    sample: first(p) = min over q of (firstActive(q) + ⌈|p − q|∞ / D⌉), conservatively
    //    ⌊min(firstActive(q)·D + |p − q|∞) / D⌋;
    //  - B_j(p) is read again only if some pixel within (j' − j)·D reads its own entry in an
    //    interval j' ≥ j: needed(p) = max over q of (lastReading(q) − ⌈|p − q|∞ / D⌉),
    //    conservatively ⌈max(lastReading(q)·D − |p − q|∞) / D⌉ (scanForNeeds: lastReading(q) is
    //    q's last active interval until q terminates, then the interval it terminated in).
    // Both are chessboard distance transforms: two raster sweeps over the 8-neighbourhood.
    void computeWindows() {
        const int w = f_.width, h = f_.height;
        const int reach = render::tapReachPixels(f_);
        reach_ = reach;
        std::vector<int64_t>& first = first_;
        first.resize(static_cast<std::size_t>(w) * h);
        lastActive_.assign(first.size(), kNoInterval);
        knownTerminated_.assign(first.size(), 0);
        blockLastRead_.assign(
            static_cast<std::size_t>(needBlocksX()) * ((h + kNeedBlock - 1) / kNeedBlock),
            kNoTileActivity);
        for (std::size_t i = 0; i < first.size(); ++i) {
            int begin = std::max(rays_.kBegin[i], f_.kFirst),
                end = std::min(rays_.kEnd[i], f_.kLast);
            if (rays_.kHit[i] != kNoHit) {  // the plane's step slot is activity too
                if (begin > end) begin = end = rays_.kHit[i];
                begin = std::min(begin, rays_.kHit[i]);
                end = std::max(end, rays_.kHit[i]);
            }
            if (begin <= end) {
                first[i] = int64_t((begin - f_.kFirst) / f_.occlusionInterval) * reach;
                lastActive_[i] = (end - f_.kFirst) / f_.occlusionInterval;
            } else {
                first[i] = kNone;
            }
        }
        chessboardSweep(first, true);
        windows_.resize(first.size());
        for (std::size_t i = 0; i < first.size(); ++i) {
            const int64_t lo =
                first[i] >= kNone / 2 ? std::numeric_limits<int>::max() : first[i] / reach;
            windows_[i].first =
                static_cast<int>(std::min<int64_t>(lo, std::numeric_limits<int>::max()));
        }
        computeNeeds();
        rowSpans_.assign(static_cast<std::size_t>(h),
                         {std::numeric_limits<int>::max(), std::numeric_limits<int>::min(), w, -1});
        for (int y = 0; y < h; ++y) {
            RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
            for (int x = 0; x < w; ++x) {
                const Window& wdw = windows_[static_cast<std::size_t>(y) * w + x];
                if (wdw.first > wdw.needed) continue;
                span.first = std::min(span.first, wdw.first - 1);
                span.xFrom = std::min(span.xFrom, x);
                span.xTo = std::max(span.xTo, x);
            }
        }
        summariseNeeds();
    }

    // needed(p) (computeWindows) from lastActive_, capped for rays known to have terminated.
    void computeNeeds() {
        std::vector<int64_t>& last = needScratch_;
        last.resize(lastActive_.size());
        for (std::size_t i = 0; i < last.size(); ++i)
            last[i] = lastActive_[i] == kNoInterval ? -kNone : int64_t(lastActive_[i]) * reach_;
        chessboardSweep(last, false);
        for (std::size_t i = 0; i < last.size(); ++i) {
            const int64_t hi = last[i] <= -kNone / 2 ? std::numeric_limits<int>::min()
                                                     : (last[i] + reach_ - 1) / reach_;
            windows_[i].needed =
                static_cast<int>(std::max<int64_t>(hi, std::numeric_limits<int>::min()));
        }
    }

    // Each row's last interval with anything to do, and each block's union of windows (so that
    // the update range is found block by block: one window of the block at least contains the
    // interval, or none does), from windows_.
    void summariseNeeds() {
        const int w = f_.width, h = f_.height;
        const int blocks = rowBlocks();
        blockWindows_.assign(static_cast<std::size_t>(h) * blocks,
                             {std::numeric_limits<int>::max(), std::numeric_limits<int>::min()});
        for (int y = 0; y < h; ++y) {
            RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
            span.last = std::numeric_limits<int>::min();
            for (int x = 0; x < w; ++x) {
                const Window& wdw = windows_[static_cast<std::size_t>(y) * w + x];
                Window& block = blockWindows_[static_cast<std::size_t>(y) * blocks + x / kRowBlock];
                block.first = std::min(block.first, wdw.first);
                block.needed = std::max(block.needed, wdw.needed);
                if (wdw.first <= wdw.needed) span.last = std::max(span.last, wdw.needed);
            }
        }
    }

    // Between epochs (runDirectionalOcclusion): a ray that has terminated composites nothing
    // more, so it reads its own buffer entry no longer, and its neighbours' entries stop being
    // needed once no live ray within reach can read them. A terminated ray also stops sampling
    // once its own entry is no longer needed (its kEnd is cut there). Known terminations only
    // shrink needed(p), and any needed(p) at least the true one leaves the image the same bit for
    // bit: each entry a live ray reads is computed from entries that were themselves needed, so
    // computed.
    //
    // The transform runs on blocks of kNeedBlock² pixels: tileNeededIntervals (Frame.h), whose
    // bound never undercounts needed(p), on each block's latest lastReading. The scan and the
    // apply run on every worker, each on the blocks' rows b ≡ worker (mod threads).
    template <typename Body>
    void forWorkerRows(int worker, Body&& body) const {
        for (int blockRow = worker; blockRow * kNeedBlock < f_.height; blockRow += threads_)
            for (int y = blockRow * kNeedBlock;
                 y < std::min(f_.height, (blockRow + 1) * kNeedBlock); ++y)
                body(y);
    }
    int needBlocksX() const { return (f_.width + kNeedBlock - 1) / kNeedBlock; }

    // The worker's rows: records the rays terminated since the last scan (at the latest in
    // interval end − 1, the last of the epoch that ran) and each block's latest lastReading.
    // Returns whether any ray's lastReading moved.
    bool scanForNeeds(int worker, int end) {
        const int w = f_.width, bw = needBlocksX();  // (blockLastRead_: sized by computeWindows)
        bool changed = false;
        forWorkerRows(worker, [&](int y) {
            int* blockRow = blockLastRead_.data() + static_cast<std::size_t>(y / kNeedBlock) * bw;
            if (y % kNeedBlock == 0) std::fill(blockRow, blockRow + bw, kNoTileActivity);
            // (Only a row's span can hold rays with steps, or entries anyone updates.)
            const RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
            for (int x = span.xFrom; x <= span.xTo; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                int last = lastActive_[i];
                if (last == kNoInterval) continue;
                if (rays_.terminated[i] && !knownTerminated_[i]) {
                    knownTerminated_[i] = 1;
                    const int before = last;
                    last = std::min(last, end - 1);
                    // A surface's slot mixes its colour in even behind a terminated ray
                    // (surfaceReveal).
                    if (rays_.kHit[i] != kNoHit)
                        last = std::max(last, (rays_.kHit[i] - f_.kFirst) / f_.occlusionInterval);
                    if (last < before) lastActive_[i] = last, changed = true;
                }
                int& block = blockRow[x / kNeedBlock];
                block = std::max(block, last);
            }
        });
        return changed;
    }

    void transformNeeds() {
        tileNeededIntervals(blockLastRead_, needBlocksX(),
                            (f_.height + kNeedBlock - 1) / kNeedBlock, kNeedBlock, kNeedBlock,
                            reach_, blockNeeded_, transformScratch_);
    }

    // The worker's rows: each pixel's needed, its ray's last step if it has terminated, and the
    // rows' summaries.
    void applyNeeds(int worker) {
        const int w = f_.width, bw = needBlocksX();
        const int windowBlocks = rowBlocks();
        forWorkerRows(worker, [&](int y) {
            const int* neededRow =
                blockNeeded_.data() + static_cast<std::size_t>(y / kNeedBlock) * bw;
            Window* summary = blockWindows_.data() + static_cast<std::size_t>(y) * windowBlocks;
            for (int b = 0; b < windowBlocks; ++b)
                summary[b].needed = std::numeric_limits<int>::min();
            RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
            span.last = std::numeric_limits<int>::min();
            for (int x = span.xFrom; x <= span.xTo; ++x) {
                const std::size_t i = static_cast<std::size_t>(y) * w + x;
                Window& window = windows_[i];
                window.needed = std::min(window.needed, neededRow[x / kNeedBlock]);
                Window& block = summary[x / kRowBlock];
                block.needed = std::max(block.needed, window.needed);
                if (window.first <= window.needed) span.last = std::max(span.last, window.needed);
                if (!knownTerminated_[i]) continue;
                // Its samples of interval m serve B_{m+1} only.
                const int64_t lastStep =
                    int64_t(f_.kFirst) + int64_t(window.needed) * f_.occlusionInterval - 1;
                if (lastStep < rays_.kEnd[i])
                    rays_.kEnd[i] = static_cast<int>(
                        std::max<int64_t>(lastStep, std::numeric_limits<int>::min() / 2));
            }
        });
    }

    static constexpr int64_t kNone = int64_t{1} << 40;
    // Epochs of a frame: each refresh costs a pass over the image and two barriers, and each
    // epoch refills the strips' pipeline (a wait of about one interval pair per strip); sooner
    // refreshes let terminated rays stop sooner, but not by much: 6 epochs instead of 12 took
    // 0.2 % more samples on bench_render's scene and 2 % more with an opaque TF, and 4 % less
    // time at 1024² (3 epochs: 20 % more samples with the opaque TF; docs/performance.md).
    static constexpr int kEpochs = 6, kMinEpochIntervals = 16;
    static constexpr int kNeedBlock = 4;
    static constexpr int kNoInterval = std::numeric_limits<int>::min();

    // The chessboard distance transform of the image-sized v in place (Frame.h): each value
    // becomes the min (or max) over q of v(q) ± |p − q|∞.
    void chessboardSweep(std::vector<int64_t>& v, bool minimum) const {
        chessboardTransform(v, f_.width, f_.height, 1, minimum);
    }

    // Intervals m and m + 1 of the strip whose rows in interval m are [top, top + height),
    // interleaved row by row, so that a row's second march finds its rays and the voxels they
    // read still in the cache from its first: row y marches interval m and updates B_{m+1}(y),
    // then marches interval m + 1 (V = B_{m+1}(y), which depends on B_m and the row's own
    // transmittance only); B_{m+2}(y) waits until B_{m+1} is known R rows below, i.e. R rows
    // later. The strip's rows in interval m + 1 are R rows higher: [top − R, top + height − R).
    // Every row-interval runs exactly as in processRow; only the order changes, and B_m(y − R)
    // is overwritten with B_{m+2}(y − R) only once rows up to y have read it.
    uint64_t processIntervalPair(int m, int64_t top, int height, int worker,
                                 std::vector<float>* const buffers[2]) {
        const int h = f_.height, w = f_.width, reach = reach_;
        const int aFrom = int(std::max<int64_t>(0, top)),
                  aTo = int(std::min<int64_t>(h, top + height));
        const int bFrom = int(std::max<int64_t>(0, top - reach)),
                  bTo = int(std::min<int64_t>(h, top + height - reach));
        const float* bufferM = buffers[m % 2]->data();   // B_m, then B_{m+2}
        float* bufferM1 = buffers[(m + 1) % 2]->data();  // B_{m+1}
        float* bufferM2 = buffers[m % 2]->data();
        RowScratch& scratch = scratch_[static_cast<std::size_t>(worker)];
        // Interval m's transmittance in slot R + 1 (whose request allocates slots 0 … R too);
        // interval m + 1's of row y in slot y mod (R + 1), read R rows later.
        float* first = scratch.transmittanceRow(reach + 1, w);
        auto second = [&](int y) { return scratch.transmittanceRow(y % (reach + 1), w); };
        uint64_t samples = 0;
        for (int y = std::min(aFrom, bFrom); y < std::max(aTo, bTo); ++y) {
            const bool inA = y >= aFrom && y < aTo, inB = y >= bFrom && y < bTo;
            if (inA && inB) {
                samples += processRowPair(m, y, worker, bufferM, bufferM1, first, second(y));
            } else {
                if (inA) {
                    samples += marchRow(m, y, worker, bufferM, first);
                    updateRow(m, y, bufferM, bufferM1, first);
                }
                if (inB) samples += marchRow(m + 1, y, worker, bufferM1, second(y));
            }
            const int ready = y - reach;
            if (ready >= bFrom && ready < bTo)
                updateRow(m + 1, ready, bufferM1, bufferM2, second(ready));
        }
        for (int y = std::max(bFrom, std::max(aTo, bTo) - reach); y < bTo; ++y)
            updateRow(m + 1, y, bufferM1, bufferM2, second(y));
        return samples;
    }

    // Row y's intervals m and m + 1, both within its span: the pixels that need B_{m+1} and whose
    // taps lie inside the buffer in one visit each (marchPairAvx2), the rest as marchRow and
    // updateRow do them, in the same order for each pixel (march m, update, march m + 1), so with
    // the same results. The rest: the row's ends, and the pixels whose slice plane or surface
    // slot falls in either interval (their compositing is scalar, between march and update).
    uint64_t processRowPair(int m, int y, int worker, const float* bufferM, float* bufferM1,
                            float* first, float* second) {
        const RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
        const int w = f_.width, h = f_.height, reach = reach_;
        int updateFrom = 0, updateTo = -1;
        const bool both = m >= span.first && m + 1 <= span.last;
        const bool updates = both && updateRange(m, y, updateFrom, updateTo);
        // The pixels [a, b) that the visit may take: those needing B_{m+1} whose taps are interior.
        const int a = std::max(updateFrom, reach), b = std::min(updateTo + 1, w - 1 - reach);
        if (!updates || !vectorMarch_ || y < reach || y >= h - 1 - reach || a >= b) {
            uint64_t samples = marchRow(m, y, worker, bufferM, first);
            updateRow(m, y, bufferM, bufferM1, first);
            return samples + marchRow(m + 1, y, worker, bufferM1, second);
        }
        resetTransmittance(span, first);
        resetTransmittance(span, second);
        writtenRange(m, y) = {};
        const int kA = f_.kFirst + m * f_.occlusionInterval;
        const int kB = std::min(intervalLastStep(f_, m), f_.kLast);
        const int kA2 = f_.kFirst + (m + 1) * f_.occlusionInterval;
        const int kB2 = std::min(intervalLastStep(f_, m + 1), f_.kLast);
        const std::size_t rowStart = static_cast<std::size_t>(y) * w;
        uint64_t samples = 0;
        auto threePasses = [&](int from, int to) {  // pixels [from, to)
            samples += marchPixels(m, y, worker, bufferM, first, from, to);
            updatePixels(m, y, bufferM, bufferM1, first, std::max(from, updateFrom),
                         std::min(to - 1, updateTo));
            samples += marchPixels(m + 1, y, worker, bufferM1, second, from, to);
        };
        const cpu::PairUpdate update{&f_,
                                     bufferM,
                                     bufferM1,
                                     y,
                                     static_cast<float>(intervalLastStep(f_, m)),
                                     updateExtents(m, y)};
        auto oneVisit = [&](int from, int to) {
            if (from < to)
                samples += cpu::marchPairAvx2<Voxel>(
                    volumeAccess_, tableAccess_, f_.ambient, f_.earlyTermination, rays_,
                    rowStart + from, to - from, kA, kB, kA2, kB2, update, from, second + from);
        };
        threePasses(span.xFrom, a);
        if (f_.planeCount > 0 || f_.surfaceCount > 0) {
            // Runs of such pixels less than two groups apart share their three passes.
            int visitFrom = a;
            for (int x = a; x < b; ++x) {
                const int kHit = rays_.kHit[rowStart + x];
                if (kHit < kA || kHit > kB2) continue;
                int to = x + 1;
                for (int next = x + 1; next < std::min(b, to + 16); ++next) {
                    const int k = rays_.kHit[rowStart + next];
                    if (k >= kA && k <= kB2) to = next + 1;
                }
                oneVisit(visitFrom, x);
                threePasses(x, to);
                visitFrom = to;
                x = to - 1;
            }
            oneVisit(visitFrom, b);
        } else {
            oneVisit(a, b);
        }
        threePasses(b, span.xTo + 1);
        return samples;
    }

    // One row for interval m: its march, then its occlusion update.
    uint64_t processRow(int m, int y, int worker, const float* current, float* nextImage) {
        RowScratch& scratch = scratch_[static_cast<std::size_t>(worker)];
        float* transmittance = scratch.transmittanceRow(0, f_.width);
        const uint64_t samples = marchRow(m, y, worker, current, transmittance);
        updateRow(m, y, current, nextImage, transmittance);
        return samples;
    }

    // Pass 1 of a row in interval m: the rays with steps in this interval composite them with
    // V = B_m(pixel), then the slice planes and surfaces whose step slot falls in it. Writes each
    // span pixel's Π(1 − α) over the interval to transmittance[x].
    uint64_t marchRow(int m, int y, int worker, const float* current, float* transmittance) {
        const RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
        if (m < span.first || m > span.last) return 0;
        resetTransmittance(span, transmittance);
        // (Any ray with steps here lies in the span; rays without steps keep transmittance 1.)
        return marchPixels(m, y, worker, current, transmittance, span.xFrom, span.xTo + 1);
    }

    // Only the span is marched and updated (and a vector group may reach 7 past its end):
    // resetting the whole row cost a 4 KiB fill per row and interval at 1024 pixels. Copied from
    // a row of ones, which memcpy does a vector at a time (GCC's -O2 fills one float a store:
    // 3 % of a frame's instructions).
    void resetTransmittance(const cpu::RowSpan& span, float* transmittance) const {
        const int end = std::min(span.xTo + 9, f_.width + 8);
        if (end > span.xFrom)
            std::memcpy(transmittance + span.xFrom, ones_.data(),
                        static_cast<std::size_t>(end - span.xFrom) * sizeof(float));
    }

    // marchRow on pixels [from, to) of row y, their transmittance already reset.
    uint64_t marchPixels(int m, int y, int worker, const float* current, float* transmittance,
                         int from, int to) {
        const int w = f_.width;
        const int kA = f_.kFirst + m * f_.occlusionInterval;
        const int kB = std::min(intervalLastStep(f_, m), f_.kLast);
        withSteps(y, kA, kB, from, to);
        if (from >= to) return 0;
        const std::size_t rowStart = static_cast<std::size_t>(y) * w;
        uint64_t samples = 0;
        const int length = to - from;
        if (vectorMarch_) {
            samples += cpu::marchRangeAvx2<Voxel>(
                volumeAccess_, tableAccess_, f_.ambient, f_.earlyTermination, false, rays_,
                rowStart + from, length, kA, kB, current + rowStart + from, transmittance + from);
        } else if (vectorBricks_) {
            samples += cpu::marchBrickedRangeAvx2<Voxel>(
                cursors_[static_cast<std::size_t>(worker)].access, tableAccess_, f_.ambient,
                f_.earlyTermination, false, rays_, rowStart + from, length, kA, kB,
                current + rowStart + from, transmittance + from);
        } else {
            for (int x = from; x < to; ++x) {
                const std::size_t i = rowStart + x;
                const int first = std::max(kA, rays_.kBegin[i]), last = std::min(kB, rays_.kEnd[i]);
                if (first <= last)
                    transmittance[x] =
                        marchScalar(i, first, last, current[i], false, samples, worker);
            }
        }
        if (f_.planeCount > 0 || f_.surfaceCount > 0)
            for (int x = from; x < to; ++x) {
                const std::size_t i = rowStart + x;
                const int kHit = rays_.kHit[i];
                if (kHit >= kA && kHit <= kB)
                    transmittance[x] *= compositePlaneOf(i, current[i], worker);
            }
        return samples;
    }

    // Per block of kRowBlock pixels of row y, the first and last step of its rays (their plane
    // or surface step included): so that a march passes over the blocks without steps in its
    // interval without visiting their pixels (a row's span holds many such at its ends).
    void summariseSteps(int y) {
        const int w = f_.width, count = rowBlocks();
        const std::size_t rowStart = static_cast<std::size_t>(y) * w;
        IntervalRange* blocks = blockSteps_.data() + static_cast<std::size_t>(y) * count;
        for (int b = 0; b < count; ++b) {
            IntervalRange span{std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
            for (int x = b * kRowBlock; x < std::min(w, (b + 1) * kRowBlock); ++x) {
                const std::size_t i = rowStart + x;
                if (rays_.kBegin[i] <= rays_.kEnd[i]) {
                    span.first = std::min(span.first, rays_.kBegin[i]);
                    span.last = std::max(span.last, rays_.kEnd[i]);
                }
                if (rays_.kHit[i] != kNoHit) {
                    span.first = std::min(span.first, rays_.kHit[i]);
                    span.last = std::max(span.last, rays_.kHit[i]);
                }
            }
            blocks[b] = span;
        }
    }
    // [from, to) of row y without the blocks at either end that have no step in [kA, kB].
    void withSteps(int y, int kA, int kB, int& from, int& to) const {
        const IntervalRange* blocks =
            blockSteps_.data() + static_cast<std::size_t>(y) * rowBlocks();
        auto stepsIn = [&](int x) {
            const IntervalRange& b = blocks[x / kRowBlock];
            return b.first <= kB && b.last >= kA;
        };
        while (from < to && !stepsIn(from)) from = (from / kRowBlock + 1) * kRowBlock;
        while (to > from && !stepsIn(to - 1)) to = (to - 1) / kRowBlock * kRowBlock;
    }

    // Pass 2 of a row in interval m, after marchRow(m, y) gave `transmittance`: B_{m+1}(p) while
    // it may differ from 1 and is still needed (computeWindows), from B_m = `current`.
    void updateRow(int m, int y, const float* current, float* nextImage,
                   const float* transmittance) {
        int from, to;
        if (updateRange(m, y, from, to)) {
            writtenRange(m, y) = {};
            updatePixels(m, y, current, nextImage, transmittance, from, to);
        }
    }

    // The first and last pixel of row y whose B_{m+1} entry is needed and may differ from 1
    // (false: none).
    bool updateRange(int m, int y, int& updateFrom, int& updateTo) const {
        const RowSpan& span = rowSpans_[static_cast<std::size_t>(y)];
        if (m < span.first || m > span.last) return false;
        const int w = f_.width;
        const std::size_t rowStart = static_cast<std::size_t>(y) * w;
        // The first and last pixel that needs its entry, scanned in from either end of the
        // span, skipping blocks whose windows' union leaves out the interval (a whole-span scan
        // was 7 % of a frame).
        const int j = m + 1;
        auto needsUpdate = [&](int x) {
            const Window window = windows_[rowStart + x];
            return j >= window.first && j <= window.needed;
        };
        const int blocks = rowBlocks();
        const Window* block = blockWindows_.data() + static_cast<std::size_t>(y) * blocks;
        auto blockMayNeed = [&](int x) {
            const Window& b = block[x / kRowBlock];
            return j >= b.first && j <= b.needed;
        };
        // (A block that leaves the interval out is passed over without reading its pixels.)
        int x = span.xFrom;
        for (;;) {
            if (x > span.xTo) return false;
            const int blockEnd = std::min(span.xTo, (x / kRowBlock + 1) * kRowBlock - 1);
            if (blockMayNeed(x)) {
                while (x <= blockEnd && !needsUpdate(x)) ++x;
                if (x <= blockEnd) break;
            }
            x = blockEnd + 1;
        }
        updateFrom = x;
        x = span.xTo;  // a needed pixel lies at updateFrom ≤ x, so this scan ends there at latest
        for (;;) {
            const int blockStart = x / kRowBlock * kRowBlock;
            if (blockMayNeed(x)) {
                while (x >= blockStart && !needsUpdate(x)) --x;
                if (x >= blockStart) break;
            }
            x = blockStart - 1;
        }
        updateTo = x;
        return true;
    }

    // The extent of row y's entries of B_{m+1} other than 1, as the update of interval m writes
    // them (reset before it): per row and buffer, like the entries themselves, so written and
    // read under the same waits.
    cpu::PixelRange& writtenRange(int m, int y) {
        return bufferExtents_[static_cast<std::size_t>((m + 1) % 2) * f_.height + y];
    }
    // UpdateExtents for row y in interval m: the extents of B_m's rows within reach, widened by
    // the reach. (An entry a needed update reads is itself needed, so it was computed, and
    // counted if other than 1, or it is still the 1 it started as.)
    cpu::UpdateExtents updateExtents(int m, int y) {
        const int reach = std::max(1, reach_);
        const cpu::PixelRange* rows =
            bufferExtents_.data() + static_cast<std::size_t>(m % 2) * f_.height;
        cpu::PixelRange inputs;
        for (int r = std::max(0, y - reach); r <= std::min(f_.height - 1, y + reach); ++r)
            if (!rows[r].empty()) inputs.add(rows[r].from - reach, rows[r].to + reach);
        return {inputs, &writtenRange(m, y)};
    }

    // updateRow's work on pixels [updateFrom, updateTo] of row y.
    void updatePixels(int m, int y, const float* current, float* nextImage,
                      const float* transmittance, int updateFrom, int updateTo) {
        if (updateFrom > updateTo) return;
        const int w = f_.width;
        float* next = nextImage + static_cast<std::size_t>(y) * w;
        const float zStep = static_cast<float>(intervalLastStep(f_, m));
        const std::size_t rowStart = static_cast<std::size_t>(y) * w;
        const bool interiorRow = y >= reach_ && y < f_.height - 1 - reach_;
        const int interiorFrom = reach_, interiorTo = w - 1 - reach_;  // [from, to)
        auto scalarUpdate = [&](int px) {
            const Window window = windows_[rowStart + px];
            if (m + 1 < window.first || m + 1 > window.needed) return;
            const float zEye = rays_.z0[rowStart + px] + rays_.zs[rowStart + px] * zStep;
            const float t = transmittance[px];
            const float value =
                interiorRow && px >= interiorFrom && px < interiorTo
                    ? interiorOcclusionUpdate(f_, ImageBuffer{current, w}, px, y, zEye, t)
                    : occlusionUpdate(f_, current, px, y, zEye, t);
            next[px] = value;
            if (!(value == 1.0f)) writtenRange(m, y).add(px, px);  // NaN included
        };
        const cpu::UpdateExtents extents = updateExtents(m, y);
        int x = updateFrom;
        if (interiorRow && vectorised_) {
            for (; x <= updateTo && x < interiorFrom; ++x) scalarUpdate(x);
            // Whole groups of 8 inside the interior. A pixel of a group that does not need its
            // entry gets either exactly 1 (its occlusion front has not arrived: every tap reads 1
            // and its transmittance is 1) or a value nobody reads again, so the whole group can
            // be computed.
            const int vectorEnd = std::min(updateTo + 1, interiorTo);
            const int groupsEnd = x + std::max(0, vectorEnd - x) / 8 * 8;
            if (groupsEnd > x) {
                cpu::interiorOcclusionRowAvx2(
                    f_, current, next, y, x, groupsEnd - x, rays_.z0.data() + rowStart + x,
                    rays_.zs.data() + rowStart + x, zStep, transmittance + x, extents);
                // The last few pixels as one more group ending at vectorEnd, overlapping the
                // previous one (whose pixels it computes again, from the same inputs, to the
                // same values) rather than one by one in scalar code.
                if (groupsEnd < vectorEnd) {
                    const int last = vectorEnd - 8;
                    cpu::interiorOcclusionRowAvx2(
                        f_, current, next, y, last, 8, rays_.z0.data() + rowStart + last,
                        rays_.zs.data() + rowStart + last, zStep, transmittance + last, extents);
                }
                x = vectorEnd;
            }
        }
        for (; x <= updateTo; ++x) scalarUpdate(x);
    }

    using Window = cpu::Window;
    using RowSpan = cpu::RowSpan;
    using RowScratch = cpu::RowScratch;

    const FrameConstants& f_;
    const std::vector<Float4>& table_;
    Image& image_;
    int threads_;
    bool vectorised_;
    bool vectorMarch_ = false;
    cpu::VolumeAccess volumeAccess_{};
    cpu::TableAccess tableAccess_{};
    VolumeSampler<Voxel, Mode> sampler_{};
    using Bricked = BrickedSampler<Voxel, Mode>;
    std::unique_ptr<Bricked> bricked_;  // a streamed volume's sampler (Scene::bricks)
    std::vector<float> footprintAt_, footprintPerStep_;
    struct alignas(64) WorkerCursor {  // a cache line each: no false sharing
        typename Bricked::Cursor cursor;
        cpu::BrickAccess access;  // the vector march's view of the bricks, with this as context
        FrameRenderer* frame;
    };
    bool vectorBricks_ = false;
    // The scalar sample of ray i at step k, for the lanes the vector march leaves out.
    static float brickedFallback(void* context, std::size_t i, int k, int level, bool wanted) {
        WorkerCursor& w = *static_cast<WorkerCursor*>(context);
        const FrameRenderer& f = *w.frame;
        const Float3 u = samplePosition(f.rays_.setup(i), k);
        return wanted ? (*f.bricked_)(u, level, w.cursor)
                      : f.bricked_->fromLevel(u, level, w.cursor);
    }
    std::vector<WorkerCursor> cursors_;
    bool coarse_ = false;
    SurfaceSet surfaces_{};
    // (The per-pixel state lives in the renderer's FrameStorage, reused from frame to frame.)
    cpu::RayStates& rays_;
    std::vector<float> ones_;  // a row of transmittance 1, padded by 8 (resetTransmittance)
    // Per buffer and row, the extent of the entries other than 1 (writtenRange).
    std::vector<cpu::PixelRange> bufferExtents_;
    std::vector<uint64_t> samples_;
    std::vector<float>* current_;
    std::vector<float>* next_;
    std::vector<Window>& windows_;
    std::vector<int>& lastActive_;           // per ray: its last interval that reads its own entry
    std::vector<uint8_t>& knownTerminated_;  // rays scanForNeeds has seen terminated
    std::vector<int64_t>& first_;            // computeWindows' distance transform
    std::vector<int64_t>& needScratch_;
    std::vector<int>& blockLastRead_;  // per kNeedBlock² block
    std::vector<int>& blockNeeded_;
    TileTransformScratch& transformScratch_;
    // A row's pixels are summarised kRowBlock at a time (its windows' union, its rays' steps), so
    // that the update and march ranges are found a block at a time.
    static constexpr int kRowBlock = 32;
    int rowBlocks() const { return (f_.width + kRowBlock - 1) / kRowBlock; }
    std::vector<Window>& blockWindows_;  // per row, the union of each block's windows
    std::vector<RowSpan>& rowSpans_;
    std::vector<IntervalRange>& blockSteps_;  // per row, each block's steps (summariseSteps)
    std::vector<RowScratch>& scratch_;
    cpu::FrameStorage& storage_;
    const cpu::BlockedVolume* clearBlocked_ = nullptr;  // with storage_.clearBlocks, if any
    int reach_ = 1;
    int intervalsRun_ = 0;
    std::atomic<bool> wasCancelled_{false};
};

}  // namespace

CpuRenderer::CpuRenderer(int threads, Weights weights)
    : threads_(threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency())),
      weights_(weights) {}

namespace {

template <typename Voxel, CpuRenderer::Weights Mode>
std::vector<float>* renderWith(const PreparedFrame& prepared, const Scene& scene,
                               const VolumeView* coarse, const cpu::BlockedVolume* blocked,
                               int threads, bool vectorised, Image& image, std::vector<float>& a,
                               std::vector<float>& b, cpu::FrameStorage& storage,
                               RenderStats& stats, const std::function<bool()>& cancelled) {
    FrameRenderer<Voxel, Mode> frame(prepared, scene, coarse, blocked, threads, vectorised, image,
                                     a, b, storage, cancelled);
    stats.samples = frame.run();
    stats.intervals = frame.intervalsRun();
    stats.step = prepared.constants.step;
    stats.cancelled = frame.wasCancelled();
    stats.bricks = frame.brickUse();
    return frame.finalBuffer();
}

template <typename Voxel>
std::vector<float>* renderWithWeights(CpuRenderer::Weights weights, const PreparedFrame& prepared,
                                      const Scene& scene, const VolumeView* coarse,
                                      const cpu::BlockedVolume* blocked, int threads,
                                      bool vectorised, Image& image, std::vector<float>& a,
                                      std::vector<float>& b, cpu::FrameStorage& storage,
                                      RenderStats& stats, const std::function<bool()>& cancelled) {
    switch (weights) {
        case CpuRenderer::Weights::Fixed8Truncate:
            return renderWith<Voxel, CpuRenderer::Weights::Fixed8Truncate>(
                prepared, scene, coarse, blocked, threads, vectorised, image, a, b, storage, stats,
                cancelled);
        case CpuRenderer::Weights::Fixed8Round:
            return renderWith<Voxel, CpuRenderer::Weights::Fixed8Round>(
                prepared, scene, coarse, blocked, threads, vectorised, image, a, b, storage, stats,
                cancelled);
        default:
            return renderWith<Voxel, CpuRenderer::Weights::Exact>(prepared, scene, coarse, blocked,
                                                                  threads, vectorised, image, a, b,
                                                                  storage, stats, cancelled);
    }
}

}  // namespace

// What a copy of a volume was made from: a new identity or revision means new voxels.
struct CpuRenderer::VolumeKey {
    const void* source = nullptr;
    uint64_t revision = 0;
    glm::ivec3 dims{0};
    VoxelFormat format = VoxelFormat::UInt8;
    static VolumeKey of(const VolumeView& v) { return {v.voxels, v.revision, v.dims, v.format}; }
    bool operator==(const VolumeKey&) const = default;
};

struct CpuRenderer::CoarseLevel {
    VolumeKey key;
    DownsampledVolume level;
};

const VolumeView* CpuRenderer::coarseLevelFor(const Scene& scene) {
    const VolumeView& v = scene.volume;
    if (!coarseLevelOn_ || scene.params.quality != Quality::Interactive || !v.voxels ||
        scene.bricks || std::min(v.dims.y, v.dims.z) < kCoarseLevelMinEdge ||
        v.voxelCount() > kCoarseLevelMaxVoxels)
        return nullptr;
    if (!coarse_ || !(coarse_->key == VolumeKey::of(v))) {
        coarse_.reset();  // the old level goes before the new one is built
        auto level = std::make_shared<CoarseLevel>();
        level->key = VolumeKey::of(v);
        level->level = everyOtherTrace(v);
        coarse_ = std::move(level);
    }
    return &coarse_->level.view;
}

struct CpuRenderer::BlockedCopy {
    VolumeKey key;
    cpu::BlockedVolume blocks;
};

const cpu::BlockedVolume* CpuRenderer::blockedCopyFor(const VolumeView& v, int slot) {
    std::shared_ptr<BlockedCopy>& copy = blocked_[slot];
    // Only the vector march reads it (exact weights, AVX2, 32-bit voxel indices).
    if (!blockedCopiesOn_ || !vectorised_ || !cpu::haveAvx2() || weights_ != Weights::Exact ||
        !v.voxels || !cpu::vectorMarchReads(v.dims.x, v.voxelCount()) ||
        v.voxelCount() > kBlockedCopyMaxVoxels ||
        !cpu::blockedCopyFits(v.dims.x, v.dims.y, v.dims.z))
        return nullptr;
    if (!copy || !(copy->key == VolumeKey::of(v))) {
        copy.reset();  // the old copy goes before the new one is built
        auto made = std::make_shared<BlockedCopy>();
        made->key = VolumeKey::of(v);
        try {
            made->blocks = v.format == VoxelFormat::UInt8
                               ? cpu::blockVolume(static_cast<const uint8_t*>(v.voxels), v.dims.x,
                                                  v.dims.y, v.dims.z, threads_)
                               : cpu::blockVolume(static_cast<const float*>(v.voxels), v.dims.x,
                                                  v.dims.y, v.dims.z, threads_);
        } catch (const std::bad_alloc&) {
            return nullptr;  // a speed-up only: without the memory, sample the volume in place
        }
        copy = std::move(made);
    }
    return &copy->blocks;
}

cpu::FrameStorage& CpuRenderer::frameStorage() {
    if (!frameStorage_) frameStorage_ = std::make_shared<cpu::FrameStorage>();
    return *frameStorage_;
}

RenderStats CpuRenderer::render(const Scene& scene, Image& image) {
    const auto start = std::chrono::steady_clock::now();
    if (image.width <= 0 || image.height <= 0)
        throw RenderError("render: resize the image before rendering");
    PreparedFrame prepared = prepareFrame(scene, image.width, image.height);
    // The stencil where the frame allows it (not for a tilted light) and the peer does not ask
    // for the 8 taps.
    prepared.constants.occlusionStencil = occlusionStencil_ && prepared.constants.occlusionStencil;
    RenderStats stats;
    stats.backend = name();
    stats.width = image.width;
    stats.height = image.height;
    const std::function<bool()> cancelled = [this] { return cancelRequested(); };
    const VolumeView* coarse = coarseLevelFor(scene);
    const cpu::BlockedVolume* blocked =
        scene.bricks ? nullptr : blockedCopyFor(coarse ? *coarse : scene.volume, coarse ? 1 : 0);
    if (scene.volume.format == VoxelFormat::UInt8)
        current_ = renderWithWeights<uint8_t>(weights_, prepared, scene, coarse, blocked, threads_,
                                              vectorised_, image, bufferA_, bufferB_,
                                              frameStorage(), stats, cancelled);
    else
        current_ = renderWithWeights<float>(weights_, prepared, scene, coarse, blocked, threads_,
                                            vectorised_, image, bufferA_, bufferB_, frameStorage(),
                                            stats, cancelled);
    stats.milliseconds =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return stats;
}

namespace {

template <typename Voxel>
std::optional<glm::vec3> pickWith(const PreparedFrame& prepared, const Scene& scene, int px, int py,
                                  float alpha) {
    const FrameConstants& f = prepared.constants;
    const VolumeView& v = scene.volume;
    const VolumeSampler<Voxel, CpuRenderer::Weights::Exact> inCore{
        static_cast<const Voxel*>(v.voxels),
        v.dims.x,
        v.dims.y,
        v.dims.z,
        v.dims.x,
        static_cast<std::ptrdiff_t>(v.dims.x) * v.dims.y};
    // A streamed volume: the finest resident level at each sample.
    using Bricked = BrickedSampler<Voxel, CpuRenderer::Weights::Exact>;
    std::unique_ptr<Bricked> bricked;
    if (scene.bricks) bricked = std::make_unique<Bricked>(*scene.bricks);
    typename Bricked::Cursor cursor;
    auto sampler = [&](Float3 u) { return bricked ? (*bricked)(u, 0, cursor) : inCore(u); };
    const SurfaceSet surfaces = surfaceSet(scene);
    const RaySetup ray =
        setupRay(f, px, py, surfaces.count ? intersectSurfaces(f, surfaces, px, py).t : kNoSurface);
    auto toWorld = [&](Float3 u) {
        return glm::vec3(v.voxelToWorld * glm::vec4(u.x, u.y, u.z, 1.0f));
    };
    RayAccumulator acc;
    for (int k = ray.kBegin; k <= ray.kEnd; ++k) {
        const Float3 u = samplePosition(ray, k);
        const Float4 s =
            classify(prepared.table.data(), f.tfCount, sampler(u) * f.tfScale + f.tfOffset);
        composite(acc, s, 1.0f, 1.0f, 0);
        if (acc.a >= alpha) return toWorld(u);
    }
    if (ray.kHit != kNoHit) return toWorld(positionAtStep(ray, ray.hitStep));
    return std::nullopt;
}

}  // namespace

std::optional<glm::vec3> pickSurface(const Scene& scene, int width, int height, int px, int py,
                                     float alpha) {
    Scene s = scene;
    s.params.quality = Quality::Final;
    const PreparedFrame prepared = prepareFrame(s, width, height);
    if (px < 0 || py < 0 || px >= width || py >= height) return std::nullopt;
    return scene.volume.format == VoxelFormat::UInt8 ? pickWith<uint8_t>(prepared, s, px, py, alpha)
                                                     : pickWith<float>(prepared, s, px, py, alpha);
}

}  // namespace penumbra::render
