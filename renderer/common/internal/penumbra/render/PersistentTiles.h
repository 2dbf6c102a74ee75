#pragma once

// The persistent-tile schedule of the occlusion intervals, the design for the CUDA backend's next
// schedule (docs/gpu.md), shared by the host replay that checks it (renderer/cpu/tests/
// test_persistent_tiles.cpp) and the Tiles peer of the benchmark (tests/gpu/SchedulePeers.cu).
//
// Each tile of the image keeps B_m on its own pixels, plus a halo R = tapReachPixels wide, in its
// own memory (a block's shared memory) for the whole frame, and its rays' accumulators, tile-major
// (in global memory on the device at full size, where they do not fit on chip).
// Between intervals it exchanges only the ring of its pixels within R of its edges: it writes
// that ring of B_{m+1} into an image-sized exchange buffer (two of them, by interval parity),
// publishes a progress counter (release), and before interval m + 1 waits for its 8 neighbours'
// counters (acquire) and reads their rings into its halo. No barrier spans the image.
//
// One wait covers both hazards: a tile starts interval m only once every neighbour has finished
// interval m − 1, i.e. has written its ring of B_m (which this tile reads) and has read this
// tile's ring of B_{m − 1} (which this tile is about to overwrite with B_{m + 1}, in the same
// parity buffer). Neighbours therefore never drift apart by more than one interval.
//
// Every value is computed by occlusionIntervalPixel, like every other schedule, so the image is
// the interval-major image bit for bit.
#include "penumbra/render/OcclusionBatch.h"

namespace penumbra::render {

// Tiles of tileWidth × tileHeight pixels over the image, row-major, the last row and column
// clipped.
struct TileGrid {
    int tileWidth, tileHeight, tilesX, tilesY;

    PENUMBRA_HD PENUMBRA_FORCEINLINE int count() const { return tilesX * tilesY; }
    PENUMBRA_HD PENUMBRA_FORCEINLINE PixelRect tile(const FrameConstants& f, int t) const {
        const int tx = t % tilesX, ty = t / tilesX;
        return {tx * tileWidth, ty * tileHeight, mini((tx + 1) * tileWidth, f.width),
                mini((ty + 1) * tileHeight, f.height)};
    }
    // The tiles a tile's halo reads from: those meeting the tile grown by the reach, itself
    // included (its 8 neighbours where every tile, clipped ones too, is at least R wide and
    // high; more where an edge tile is narrower).
    PENUMBRA_HD PENUMBRA_FORCEINLINE PixelRect touching(const FrameConstants& f, int t,
                                                        int reach) const {
        const PixelRect window = growClipped(tile(f, t), reach, f.width, f.height);
        return {window.x0 / tileWidth, window.y0 / tileHeight, (window.x1 - 1) / tileWidth + 1,
                (window.y1 - 1) / tileHeight + 1};  // in tile indices, [x0, x1) × [y0, y1)
    }
};

PENUMBRA_HD PENUMBRA_FORCEINLINE TileGrid tileGrid(const FrameConstants& f, int tileWidth,
                                                   int tileHeight) {
    return {tileWidth, tileHeight, (f.width + tileWidth - 1) / tileWidth,
            (f.height + tileHeight - 1) / tileHeight};
}

// The tile's memory: B_m over the tile grown by the reach (clipped to the image), in `local`,
// and B_{m+1} being computed, in `localNext` (both rectArea(growClipped(tile, reach)) floats);
// the tile's accumulators, row-major over the tile.
// Interval m of one tile, by the threads of `team` (see occlusionBatch), after the neighbours'
// counters say they have finished interval m − 1: reads the halo of B_m from `exchangeIn`,
// computes B_{m+1} on the tile into localNext (marching its rays' samples of the interval), and
// writes the ring of B_{m+1} into `exchangeOut`. The caller then swaps local and localNext and
// publishes the tile's counter.
template <typename Team, typename Ops, typename Slot>
PENUMBRA_HD void persistentTileInterval(const FrameConstants& f, const Team& team, const Ops& ops,
                                        PixelRect tile, int m, int reach, const float* exchangeIn,
                                        float* exchangeOut, float* local, float* localNext,
                                        Slot* accumulators) {
    const int w = f.width, h = f.height;
    const PixelRect window = growClipped(tile, reach, w, h);
    const int stride = rectWidth(window), tileWidth = rectWidth(tile);
    const int tilePixels = rectArea(tile);
    // The halo: the neighbours' rings of B_m.
    team.forEach(rectArea(window) - tilePixels, [&](int i) {
        int x, y;
        marginPixel(window, tile, i, x, y);
        local[(y - window.y0) * stride + (x - window.x0)] = exchangeIn[y * w + x];
    });
    team.sync();
    const WindowBuffer current{local, window.x0, window.y0, stride};
    team.forEach(tilePixels, [&](int i) {
        const int x = tile.x0 + i % tileWidth, y = tile.y0 + i / tileWidth;
        const float next =
            occlusionIntervalPixel(f, ops, m, x, y, current, &accumulators[i], reach);
        localNext[(y - window.y0) * stride + (x - window.x0)] = next;
        // Only the ring within R of the tile's edges is read by anyone else.
        if (x - tile.x0 < reach || tile.x1 - 1 - x < reach || y - tile.y0 < reach ||
            tile.y1 - 1 - y < reach)
            exchangeOut[y * w + x] = next;
    });
    team.sync();
}

}  // namespace penumbra::render
