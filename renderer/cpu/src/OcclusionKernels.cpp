#include "OcclusionKernels.h"

#include "VolumeSampler.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>

namespace penumbra::render::cpu {

bool haveAvx2() {
    static const bool available = __builtin_cpu_supports("avx2");
    return available;
}

void RayStates::resize(std::size_t pixels) {
    // The arrays only grow: set() writes every field a ray's code reads (the surface colour where
    // it hits one) before it is read, so only the 8 entries of padding past the last pixel, which
    // vector loads read and then mask out, are set here.
    const std::size_t padded = pixels + 8;
    auto atLeast = [&](auto& v, auto value) {
        if (v.size() < padded) v.resize(padded, value);
        std::fill(v.begin() + static_cast<std::ptrdiff_t>(pixels),
                  v.begin() + static_cast<std::ptrdiff_t>(padded), value);
    };
    for (auto* v : {&ox, &oy, &oz, &sx, &sy, &sz, &z0, &zs, &hitStep, &r, &g, &b, &a, &surfaceR,
                    &surfaceG, &surfaceB})
        atLeast(*v, 0.0f);
    for (auto* v : {&kBegin, &kEnd, &terminated, &hitSurface}) atLeast(*v, 0);
    atLeast(kHit, kNoHit);
}

namespace {

// Floats in their order as integers (−0 and +0 both 0), and back.
int32_t floatOrder(float s) {
    int32_t bits;
    std::memcpy(&bits, &s, 4);
    return bits >= 0 ? bits : -(bits & 0x7fffffff);
}
float orderedFloat(int32_t key) {
    const uint32_t bits =
        key >= 0 ? static_cast<uint32_t>(key) : (static_cast<uint32_t>(-key) | 0x80000000u);
    float s;
    std::memcpy(&s, &bits, 4);
    return s;
}

// One axis of tiltedTapPieces: taps t[j] (8), scales s with |s · t_j| ≤ reach + 1 for all j.
TapPieces tapPieces(const float* t, int reach, std::ptrdiff_t unit) {
    float largest = 0.0f;
    for (int j = 0; j < kOcclusionTaps; ++j) largest = std::max(largest, std::fabs(t[j]));
    TapPieces pieces;
    if (!(largest > 0.0f) || !std::isfinite(largest)) return pieces;
    const float limit = static_cast<float>(reach + 1) / largest;
    auto floorOf = [&](int j, float s) { return std::floor(s * t[j]); };  // as tiltedTapsMean
    const int32_t lowest = floatOrder(-limit), highest = floatOrder(limit);
    std::vector<float> bounds{-limit, limit};
    for (int j = 0; j < kOcclusionTaps; ++j) {
        if (t[j] == 0.0f) continue;
        // The floor is monotonic in s (rounding keeps the product's order): find, for each value
        // it takes after the first, the first float that takes it, by bisection over the floats
        // (exactly, underflow near s = 0 and taps of nearly zero included).
        const bool rising = t[j] > 0.0f;
        const float first = floorOf(j, -limit), last = floorOf(j, limit);
        for (float value = rising ? first + 1 : first - 1; rising ? value <= last : value >= last;
             value += rising ? 1.0f : -1.0f) {
            int64_t below = lowest, at = highest;  // g(below) has not reached value, g(at) has
            auto reached = [&](int64_t key) {
                const float g = floorOf(j, orderedFloat(static_cast<int32_t>(key)));
                return rising ? g >= value : g <= value;
            };
            while (at - below > 1) {
                const int64_t middle = below + (at - below) / 2;
                (reached(middle) ? at : below) = middle;
            }
            bounds.push_back(orderedFloat(static_cast<int32_t>(at)));
        }
    }
    std::sort(bounds.begin(), bounds.end());
    bounds.erase(std::unique(bounds.begin(), bounds.end()), bounds.end());
    pieces.start = bounds;
    for (std::size_t i = 0; i + 1 < bounds.size(); ++i)
        for (int j = 0; j < kOcclusionTaps; ++j) {
            const float floor = floorOf(j, bounds[i]);
            pieces.floors.push_back(floor);
            pieces.offsets.push_back(static_cast<std::ptrdiff_t>(floor) * unit);
        }
    return pieces;
}

}  // namespace

TiltedTapPieces tiltedTapPieces(const FrameConstants& f, int reach) {
    return {tapPieces(f.tapX, reach, 1), tapPieces(f.tapY, reach, f.width)};
}

void transparentPairs(TableAccess& table) {
    table.clearFrom = 1, table.clearTo = 0;
    auto clear = [&](int e) { return table.entries[4 * e + 3] == 0.0f; };
    for (int ti = 0, runFrom = -1; ti <= table.count - 2; ++ti) {
        if (!(clear(ti) && clear(ti + 1))) {
            runFrom = -1;
            continue;
        }
        if (runFrom < 0) runFrom = ti;
        if (ti - runFrom > table.clearTo - table.clearFrom)
            table.clearFrom = runFrom, table.clearTo = ti;
    }
}

bool blockedCopyFits(int nx, int ny, int nz) {
    auto blocks = [](int n) { return int64_t((n - 1) / kBlockCells + 1); };
    return nx >= 1 && ny >= 1 && nz >= 1 &&
           blocks(nx) * blocks(ny) * blocks(nz) * kBlockVoxels < (int64_t{1} << 31);
}

template <typename Voxel>
BlockedVolume blockVolume(const Voxel* voxels, int nx, int ny, int nz, int threads) {
    static std::atomic<uint64_t> copiesMade{0};
    BlockedVolume b;
    b.serial = ++copiesMade;
    b.blocksX = (nx - 1) / kBlockCells + 1;
    b.blocksY = (ny - 1) / kBlockCells + 1;
    b.blocksZ = (nz - 1) / kBlockCells + 1;
    const std::size_t blocks = std::size_t(b.blocksX) * b.blocksY * b.blocksZ;
    b.bytes.reset(new unsigned char[blocks * kBlockVoxels * sizeof(Voxel)]);
    Voxel* out = reinterpret_cast<Voxel*>(b.bytes.get());
    // Block slab by slab, each source row once, in order: its 9-voxel pieces go to consecutive
    // blocks (reading a block's 81 rows in turn instead touched a page per row).
    auto fillSlab = [&](int bz) {
        for (int k = 0; k < kBlockEdge; ++k)
            for (int by = 0; by < b.blocksY; ++by)
                for (int j = 0; j < kBlockEdge; ++j) {
                    const int z = std::min(bz * kBlockCells + k, nz - 1),
                              y = std::min(by * kBlockCells + j, ny - 1);
                    const Voxel* row = voxels + (std::size_t(z) * ny + y) * nx;
                    Voxel* to = out +
                                (std::size_t(bz) * b.blocksY + by) * b.blocksX * kBlockVoxels +
                                (k * kBlockEdge + j) * kBlockEdge;
                    for (int bx = 0; bx < b.blocksX; ++bx, to += kBlockVoxels) {
                        const int x0 = bx * kBlockCells;
                        if (x0 + kBlockEdge <= nx) {
                            std::memcpy(to, row + x0, kBlockEdge * sizeof(Voxel));
                        } else {
                            for (int i = 0; i < kBlockEdge; ++i)
                                to[i] = row[std::min(x0 + i, nx - 1)];
                        }
                    }
                }
    };
    b.lowest.resize(blocks);
    b.highest.resize(blocks);
    // The slab's block ranges right after it is written, while its blocks are still in the cache.
    auto rangesOf = [&](int bz) {
        const std::size_t slab = std::size_t(b.blocksY) * b.blocksX;
        for (std::size_t i = std::size_t(bz) * slab; i < std::size_t(bz + 1) * slab; ++i) {
            const Voxel* v = out + i * kBlockVoxels;
            float lowest = VolumeSampler<Voxel, CpuRenderer::Weights::Exact>::load(v),
                  highest = lowest;
            bool nan = false;
            for (int j = 0; j < kBlockVoxels; ++j) {
                const float value = VolumeSampler<Voxel, CpuRenderer::Weights::Exact>::load(v + j);
                nan |= value != value;
                lowest = std::min(lowest, value);
                highest = std::max(highest, value);
            }
            b.lowest[i] = nan ? -std::numeric_limits<float>::infinity() : lowest;
            b.highest[i] = nan ? std::numeric_limits<float>::infinity() : highest;
        }
    };
    auto fillSlabs = [&](int from, int step) {  // block slabs bz = from, from + step, …
        for (int bz = from; bz < b.blocksZ; bz += step) {
            fillSlab(bz);
            rangesOf(bz);
        }
    };
    const int workers = std::clamp(threads, 1, std::max(1, b.blocksZ));
    std::vector<std::thread> pool;
    for (int t = 1; t < workers; ++t) pool.emplace_back(fillSlabs, t, workers);
    fillSlabs(0, workers);
    for (auto& t : pool) t.join();
    for (std::size_t i = 0; i < b.lowest.size() && b.allFinite; ++i)
        b.allFinite = std::isfinite(b.lowest[i]) && std::isfinite(b.highest[i]);
    return b;
}

void clearBlocks(const BlockedVolume& volume, const TableAccess& table, std::vector<uint8_t>& out) {
    out.assign(volume.lowest.size(), 0);
    if (table.clearFrom > table.clearTo) return;
    // The pair a sample reads, as classify() and the vector march compute it: monotonic in the
    // sample for either sign of the scale.
    auto pairOf = [&](float sample) {
        float tx = sample * table.scale + table.offset;
        tx = std::min(std::max(tx, 0.0f), static_cast<float>(table.count - 1));
        return std::min(static_cast<int>(tx), table.count - 2);
    };
    for (std::size_t i = 0; i < out.size(); ++i) {
        if (!(std::isfinite(volume.lowest[i]) && std::isfinite(volume.highest[i]))) continue;
        const int a = pairOf(volume.lowest[i]), b = pairOf(volume.highest[i]);
        out[i] = std::min(a, b) - 1 >= table.clearFrom && std::max(a, b) + 1 <= table.clearTo;
    }
}

template BlockedVolume blockVolume<uint8_t>(const uint8_t*, int, int, int, int);
template BlockedVolume blockVolume<float>(const float*, int, int, int, int);

}  // namespace penumbra::render::cpu
