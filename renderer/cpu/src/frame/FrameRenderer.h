#pragma once

// The CPU backend's frame: one FrameRenderer per frame, instantiated per voxel type and
// trilinear weight mode. Its class is here; its stages are in the files beside it (docs/
// renderer.md, "CPU backend"): RaySetup.h (rays and their footprints), MarchComposite.h
// (sampling and compositing a row over an interval), OcclusionWindows.h (which buffer entries
// an interval must update and read), StripScheduler.h (the skewed strips over the workers);
// the update kernels are OcclusionKernels.h. FrameRenderers.cpp instantiates it.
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

namespace cpu {

// The scene's horizon surfaces as the shared ray code reads them.
inline SurfaceSet surfaceSet(const Scene& scene) {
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
        if (vectorised_ && f_.occlusionStencil == 2)
            tapPieces_ = cpu::tiltedTapPieces(f_, render::tapReachPixels(f_));
    }

    uint64_t run();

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
    void findClearBlocks(const cpu::BlockedVolume& blocked);

    // The ray's steps without its leading and trailing samples in transparent blocks: each would
    // add 0 to every channel and multiply its transmittance by 1, so leaving them out changes no
    // value; and the occlusion windows, computed from the steps, shrink with them.
    void trimClearEnds(RaySetup& ray) const;

    // The ray of pixel (x, y), stopped at the nearest horizon surface, if any (its shaded colour
    // is kept for compositing).
    void setUpRay(int x, int y);

    // A streamed volume's level of detail along ray i: its pixel footprint in level-0 voxels at
    // step k is footprintAt_[i] + footprintPerStep_[i] · k (rayFootprint, PagedVolume.h).
    void setUpFootprint(std::size_t i, int x, int y, const RaySetup& ray);
    int levelAt(std::size_t i, float k) const;

    // The ray with its sample positions in the coordinates of the volume sampled: the coarse
    // level's where there is one (its steps, hits and depths stay those of the scene's volume).
    RaySetup onSampledVolume(RaySetup ray) const;

    // The slice plane or surface of ray i (at its step slot kHit): an opaque sample with
    // V = visibility. Returns the factor it applies to the ray's transmittance (0).
    float compositePlaneOf(std::size_t i, float visibility, int worker);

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
    void runEmissionAbsorption();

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
    void runDirectionalOcclusion();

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
    void computeWindows();

    // needed(p) (computeWindows) from lastActive_, capped for rays known to have terminated.
    void computeNeeds();

    // Each row's last interval with anything to do, and each block's union of windows (so that
    // the update range is found block by block: one window of the block at least contains the
    // interval, or none does), from windows_.
    void summariseNeeds();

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
    bool scanForNeeds(int worker, int end);

    void transformNeeds();

    // The worker's rows: each pixel's needed, its ray's last step if it has terminated, and the
    // rows' summaries.
    void applyNeeds(int worker);

    static constexpr int64_t kNone = int64_t{1} << 40;
    // Epochs of a frame: each refresh costs a pass over the image and two barriers, and each
    // epoch refills the strips' pipeline (a wait of about one interval pair per strip); sooner
    // refreshes let terminated rays stop sooner, but not by much: 6 epochs instead of 12 took
    // 0.2 % more samples on bench_render's scene and 2 % more with an opaque TF, and 4 % less
    // time at 1024² (3 epochs: 20 % more samples with the opaque TF; docs/performance.md).
    static constexpr int kEpochs = 6, kMinEpochIntervals = 16;
    static constexpr int kNeedBlock = 4;
    static constexpr int kNoInterval = std::numeric_limits<int>::min();

    // The windows' distance transform of the image-sized v in place, under the frame's per-side
    // metric (occlusionDistanceTransform, Frame.h).
    void windowSweep(std::vector<int64_t>& v, bool minimum) const;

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
                                     updateExtents(m, y),
                                     &tapPieces_};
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
    uint64_t processRow(int m, int y, int worker, const float* current, float* nextImage);

    // Pass 1 of a row in interval m: the rays with steps in this interval composite them with
    // V = B_m(pixel), then the slice planes and surfaces whose step slot falls in it. Writes each
    // span pixel's Π(1 − α) over the interval to transmittance[x].
    uint64_t marchRow(int m, int y, int worker, const float* current, float* transmittance);

    // Only the span is marched and updated (and a vector group may reach 7 past its end):
    // resetting the whole row cost a 4 KiB fill per row and interval at 1024 pixels. Copied from
    // a row of ones, which memcpy does a vector at a time (GCC's -O2 fills one float a store:
    // 3 % of a frame's instructions).
    void resetTransmittance(const cpu::RowSpan& span, float* transmittance) const;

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
    void summariseSteps(int y);
    // [from, to) of row y without the blocks at either end that have no step in [kA, kB].
    void withSteps(int y, int kA, int kB, int& from, int& to) const;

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
    bool updateRange(int m, int y, int& updateFrom, int& updateTo) const;

    // The extent of row y's entries of B_{m+1} other than 1, as the update of interval m writes
    // them (reset before it): per row and buffer, like the entries themselves, so written and
    // read under the same waits.
    cpu::PixelRange& writtenRange(int m, int y);
    // UpdateExtents for row y in interval m: the extents of B_m's rows within reach, widened by
    // the reach. (An entry a needed update reads is itself needed, so it was computed, and
    // counted if other than 1, or it is still the 1 it started as.)
    cpu::UpdateExtents updateExtents(int m, int y);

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
                    rays_.zs.data() + rowStart + x, zStep, transmittance + x, extents, &tapPieces_);
                // The last few pixels as one more group ending at vectorEnd, overlapping the
                // previous one (whose pixels it computes again, from the same inputs, to the
                // same values) rather than one by one in scalar code.
                if (groupsEnd < vectorEnd) {
                    const int last = vectorEnd - 8;
                    cpu::interiorOcclusionRowAvx2(f_, current, next, y, last, 8,
                                                  rays_.z0.data() + rowStart + last,
                                                  rays_.zs.data() + rowStart + last, zStep,
                                                  transmittance + last, extents, &tapPieces_);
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
    render::TapReach reachPerSide_{1, 1, 1, 1};  // the windows' (tapReachPerSide)
    cpu::TiltedTapPieces tapPieces_;             // a tilted light's (vector code only)
    render::OcclusionMetric metric_{};
    int intervalsRun_ = 0;
    std::atomic<bool> wasCancelled_{false};
};

// What CpuRenderer::render hands the frame renderer of one voxel type and weight mode.
struct FrameJob {
    const PreparedFrame& prepared;
    const Scene& scene;
    const VolumeView* coarse;
    const BlockedVolume* blocked;
    int threads;
    bool vectorised;
    Image& image;
    std::vector<float>& a;
    std::vector<float>& b;
    FrameStorage& storage;
    RenderStats& stats;
    const std::function<bool()>& cancelled;
};

// Renders the job with FrameRenderer<Voxel, Mode> (instantiated where the stages are included:
// FrameRenderers.cpp for exact weights, the tests for the 8-bit ones) and returns the final
// occlusion buffer.
template <typename Voxel, CpuRenderer::Weights Mode>
std::vector<float>* renderFrameWith(const FrameJob& job) {
    FrameRenderer<Voxel, Mode> frame(job.prepared, job.scene, job.coarse, job.blocked, job.threads,
                                     job.vectorised, job.image, job.a, job.b, job.storage,
                                     job.cancelled);
    job.stats.samples = frame.run();
    job.stats.intervals = frame.intervalsRun();
    job.stats.step = job.prepared.constants.step;
    job.stats.cancelled = frame.wasCancelled();
    job.stats.bricks = frame.brickUse();
    return frame.finalBuffer();
}

}  // namespace cpu
}  // namespace penumbra::render
