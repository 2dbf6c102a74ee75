#pragma once

// Everything one frame needs, as plain data shared by the CPU backend and the CUDA kernels.
#include <cstdint>
#include <vector>

#include "penumbra/render/Scene.h"
#include "penumbra/render/Vec.h"

namespace penumbra::render {

inline constexpr int kOcclusionTaps = 8;
inline constexpr float kTerminationAlpha = 0.99f;

// Trivial (no member initialisers), so that it can live in CUDA __constant__ memory.
struct FrameConstants {
    int width, height;
    // World-space near- and far-plane points of pixel (px, py)'s centre are
    // origin + px · perPixelX + py · perPixelY (both planes are affine in pixel coordinates).
    Float3 nearOrigin, nearPerPixelX, nearPerPixelY;
    Float3 farOrigin, farPerPixelX, farPerPixelY;
    float worldToVoxel[12];  // row-major 3×4: voxel coordinates (voxel centres at integers)
    Float3 boxMin, boxMax;   // the volume in voxel coordinates: [−0.5, dims − 0.5]
    int dims[3];
    float step;     // Δt, world units
    int stepLevel;  // step = RenderParams' step × 2^stepLevel (streamed volumes: finestWantedLevel)
    float viewZ[4];  // eye-space z of a world point: dot(viewZ, (w, 1)); negative in front
    float projRow0[4], projRow1[4], projRow3[4];       // rows 0, 1 and 3 of the projection matrix P
    float tapX[kOcclusionTaps], tapY[kOcclusionTaps];  // eye-space disk offsets of the 8 taps
    float halfWidth, halfHeight;                       // NDC → pixel scale
    // Taps within one pixel read as a 3×3 stencil (RayMath.h): 1 the headlight's symmetric one,
    // 2 the shifted one of a tilted light; 0: always the 8 taps.
    int occlusionStencil;
    // The shifted stencil's per-frame sums over the taps (shiftedStencilSums, Frame.cpp), with the
    // pixel offsets (sx · tapX, sy · tapY) written as (a · x_j, b · y_j), a = sx > 0, b = −sy > 0,
    // x_j = tapX_j, y_j = −tapY_j (x right, y down), all divided by 8:
    //   stencilSide       right, left, down, up: Σ |x_j| (right, left) or |y_j| of that side's taps
    //   stencilSideCross  the same sides: Σ |x_j · y_j| of that side's taps
    //   stencilCorner     up-left, up-right, down-left, down-right: Σ |x_j · y_j| of its taps
    //   stencilReach      max |x_j| and max |y_j| (undivided)
    float stencilSide[4], stencilSideCross[4], stencilCorner[4], stencilReach[2];
    int occlusionInterval;     // Δb
    int directionalOcclusion;  // 0: emission-absorption (V ≡ 1)
    int earlyTermination;
    float ambient;
    float surfaceReveal;                     // RenderParams::surfaceReveal
    int tfCount;                             // entries in the (opacity-corrected) transfer table
    int planeTableOffset;                    // where the slice planes' colours start in the table
    float tfScale, tfOffset;                 // table coordinate x = sample · tfScale + tfOffset
    int planeCount;                          // opaque slice planes the rays stop at
    int planeAxis[kMaxSlicePlanes];          // voxel axis the plane is perpendicular to
    float planePosition[kMaxSlicePlanes];    // its voxel coordinate along that axis
    int curtainCount;                        // walls of an arbitrary line's curtain
    float curtainWall[kMaxCurtainWalls][4];  // y0, z0, y1, z1 (voxel coordinates, Scene.h)
    int surfaceCount;   // height-field surfaces (their data is passed separately)
    int kFirst, kLast;  // global step range any ray samples (kLast < kFirst: empty)
    int intervals;      // ⌈(kLast − kFirst + 1) / Δb⌉
};

// Host-side preparation: frame constants, the transfer table with absorption and the step's
// opacity correction applied to every entry, and the global step range.
struct PreparedFrame {
    FrameConstants constants{};
    std::vector<Float4> table;
};

// A streamed volume's step grows with its level of detail: where the finest level any sample of
// the frame wants is L, the frame steps 2^L × RenderParams' step (the step counted in level-L
// voxels rather than level-0 ones), so that no level is sampled more finely than its voxels ask.
PreparedFrame prepareFrame(const Scene& scene, int width, int height);

// The finest level of detail a frame's samples want (0 without the level of detail): from the
// footprints (footprintAt, PagedVolume.h) at the ends of a grid of rays, taken 10 % smaller.
int finestWantedLevel(const FrameConstants& f, const BrickedVolume& bricks);

// Upper bound, in pixels (Chebyshev), of how far one interval's occlusion taps reach, bilinear
// footprint included (a tap at offset o reads pixels up to ⌊|o|⌋ + 1 away). The nearest samples
// (at kFirst, on the most oblique ray) have the largest footprint on screen.
int tapReachPixels(const FrameConstants& f);

// How far one interval's occlusion can travel on screen in each direction, in pixels. Pixel p's
// taps read the cells p + c with c from ⌊min u⌋ to ⌊max u⌋ + 1 across the screen (u the taps'
// pixel offsets, their bilinear footprint included; likewise down it), so a value other than 1
// at a cell reaches, in one interval, the pixels up to −⌊min u⌋ to its right and ⌊max u⌋ + 1 to
// its left (never less than 0). A tilted light's footprint lies towards the light: its occlusion
// travels fast away from the light and slowly towards it, and the occlusion windows follow it.
// From the nearest samples, as tapReachPixels (the largest side is tapReachPixels, or less);
// where the tap scale changes sign over the frame's depths, every side is tapReachPixels.
struct TapReach {
    int right, left, down, up;
    static TapReach symmetric(int reach) { return {reach, reach, reach, reach}; }
};
TapReach tapReachPerSide(const FrameConstants& f);

// The occlusion windows' metric: window values are intervals × unit, and occlusion moving by
// (dx, dy) pixels takes max(|dx| · x cost, |dy| · y cost) of them (x right, y down), the gauge of
// the rectangle one interval reaches: unit / reach per pixel on each side (kNoOcclusionMove where
// that side's reach is 0). move[my + 1][mx + 1] holds one pixel's moves, a diagonal at the
// cheaper of its two axes (none if either has none): a lower bound of its gauge for the tiles'
// first step (tileOcclusionWindows). With the same reach r on every side it is the chessboard
// metric, unit r and 1 per move.
inline constexpr int64_t kNoOcclusionMove = int64_t{1} << 41;
struct OcclusionMetric {
    int64_t unit;
    int64_t move[3][3];
};
OcclusionMetric occlusionMetric(const TapReach& reach);

// The moves that generate the gauge on a grid of cells scaleX × scaleY pixels large, each at its
// gauge's cost: the axes, and in each quadrant the generators of its two faces' cones (a long
// face ray, over 32 cells, takes the diagonal at the cheaper axis instead: a lower bound).
struct OcclusionMove {
    int dx, dy;
    int64_t cost;
};
std::vector<OcclusionMove> occlusionGaugeMoves(const OcclusionMetric& metric, int64_t scaleX,
                                               int64_t scaleY);

// The distance transform of the width × height grid v (row-major) in place, under the gauge on
// cells scaleX × scaleY pixels large: each value becomes the min (minimum) over q of v(q) +
// gauge(p − q), or the max (maximum) over q of v(q) − gauge(q − p), exactly, in two raster
// sweeps (occlusionGaugeMoves).
void occlusionDistanceTransform(std::vector<int64_t>& v, int width, int height,
                                const OcclusionMetric& metric, bool minimum, int64_t scaleX = 1,
                                int64_t scaleY = 1);

// Occlusion windows per tile of tileWidth × tileHeight pixels (the CUDA backend's thread blocks):
// from each tile's first and last active interval (first > last: never active), the first
// interval whose buffer entries in the tile may differ from 1 and the last in which they are still
// read, conservatively, as the CPU backend computes per pixel (see docs/renderer.md). Both vectors
// are tilesX × tilesY, row-major; activity holds {first, last}, the result {first, needed}.
struct IntervalRange {
    int first, last;
};
std::vector<IntervalRange> tileOcclusionWindows(const std::vector<IntervalRange>& activity,
                                                int tilesX, int tilesY, int tileWidth,
                                                int tileHeight, int reachPixels);
// The same with a reach per side (tapReachPerSide): the product's windows.
std::vector<IntervalRange> tileOcclusionWindows(const std::vector<IntervalRange>& activity,
                                                int tilesX, int tilesY, int tileWidth,
                                                int tileHeight, const TapReach& reach);

// The `needed` half of tileOcclusionWindows alone, from each tile's last interval in which one
// of its pixels reads its own entry (kNoTileActivity: none; needed is then −2^30). The CPU
// backend refreshes it on 4 × 4 blocks as rays terminate.
inline constexpr int kNoTileActivity = -0x7fffffff;
std::vector<int> tileNeededIntervals(const std::vector<int>& lastRead, int tilesX, int tilesY,
                                     int tileWidth, int tileHeight, int reachPixels);
// The same into `needed`, with scratch kept by the caller (no allocation once they have grown).
struct TileTransformScratch {
    std::vector<int64_t> values, transform, bound;
};
void tileNeededIntervals(const std::vector<int>& lastRead, int tilesX, int tilesY, int tileWidth,
                         int tileHeight, int reachPixels, std::vector<int>& needed,
                         TileTransformScratch& scratch);
void tileNeededIntervals(const std::vector<int>& lastRead, int tilesX, int tilesY, int tileWidth,
                         int tileHeight, const TapReach& reach, std::vector<int>& needed,
                         TileTransformScratch& scratch);

// Activity per tile of factorX × factorY fine tiles (first = min, last = max over them), for the
// batched schedule's larger tiles; coarseX and coarseY receive the coarse grid's size.
std::vector<IntervalRange> coarsenActivity(const std::vector<IntervalRange>& activity, int tilesX,
                                           int tilesY, int factorX, int factorY, int& coarseX,
                                           int& coarseY);

// Activity of each tileWidth × tileHeight tile grown by `margin` pixels (clipped to the
// width × height image), from the activity of the fineWidth × fineHeight tiles it overlaps: the
// batched schedule's test for a batch in which no ray of a tile's window has a sample.
std::vector<IntervalRange> grownTileActivity(const std::vector<IntervalRange>& fine, int fineTilesX,
                                             int fineTilesY, int fineWidth, int fineHeight,
                                             int tileWidth, int tileHeight, int margin, int width,
                                             int height);

// Eye-space offsets of the occlusion taps for a disk of radius r: 8 taps at angles k·45°, on the
// ring of radius r/√2 that halves the disk's area (each tap stands for an equal share of it).
void occlusionTapOffsets(float radius, float* tapX, float* tapY);
// The same for a light tilted to the unit eye-space direction `light` (effectiveLight, not the
// headlight): the ring's taps under the affine map of the ellipse, about the axis point
// intervalLength · (ℓ_x, ℓ_y)/ℓ_z, with intervalLength = Δb·Δt (docs/renderer.md).
void tiltedOcclusionTapOffsets(float radius, float intervalLength, const glm::vec3& light,
                               float* tapX, float* tapY);
// The shifted stencil's sums (FrameConstants::stencilSide and the rest) for f's taps.
void shiftedStencilSums(FrameConstants& f);

}  // namespace penumbra::render
