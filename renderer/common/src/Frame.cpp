#include "penumbra/render/Frame.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

#include "penumbra/render/PagedVolume.h"
#include "penumbra/render/RayMath.h"
#include "penumbra/render/Renderer.h"

namespace penumbra::render {
namespace {

Float3 toFloat3(glm::vec3 v) {
    return {v.x, v.y, v.z};
}

glm::vec3 unproject(const glm::mat4& inverseViewProjection, float x, float y, float z) {
    const glm::vec4 p = inverseViewProjection * glm::vec4(x, y, z, 1.0f);
    return glm::vec3(p) / p.w;
}

}  // namespace

void occlusionTapOffsets(float radius, float* tapX, float* tapY) {
    // Exact zeros on the axes (cos 90° is not 0 in floating point), so that axis taps need only
    // linear interpolation; diagonals exactly symmetric.
    const float ring = radius * static_cast<float>(std::numbers::sqrt2 / 2.0);
    const float diagonal = ring * static_cast<float>(std::numbers::sqrt2 / 2.0);
    const float x[kOcclusionTaps] = {ring,  diagonal,  0.0f, -diagonal,
                                     -ring, -diagonal, 0.0f, diagonal};
    const float y[kOcclusionTaps] = {0.0f, diagonal,  ring,  diagonal,
                                     0.0f, -diagonal, -ring, -diagonal};
    for (int j = 0; j < kOcclusionTaps; ++j) {
        tapX[j] = x[j];
        tapY[j] = y[j];
    }
}

void tiltedOcclusionTapOffsets(float radius, float intervalLength, const glm::vec3& light,
                               float* tapX, float* tapY) {
    // The headlight's ring mapped by the affine map that projects the cone's cross-section
    // (perpendicular to ℓ, radius r/ℓ_z where the axis meets the next slice) along ℓ onto the
    // slice: 1/ℓ_z² along the tilt, 1/ℓ_z across it, about the axis point
    // intervalLength · (ℓ_x, ℓ_y)/ℓ_z. Computed in double, rounded once per tap.
    const double lx = light.x, ly = light.y, lz = light.z;
    const double lateral = std::hypot(lx, ly);
    const double tx = lx / lateral, ty = ly / lateral;  // towards the light on the slice
    const double along = 1.0 / (lz * lz), across = 1.0 / lz;
    const double cx = intervalLength * lx / lz, cy = intervalLength * ly / lz;
    const double ring = static_cast<double>(radius) * std::numbers::sqrt2 / 2.0;
    for (int j = 0; j < kOcclusionTaps; ++j) {
        const double angle = j * std::numbers::pi / 4.0;
        const double qx = ring * std::cos(angle), qy = ring * std::sin(angle);
        const double qt = qx * tx + qy * ty, qn = -qx * ty + qy * tx;
        tapX[j] = static_cast<float>(cx + along * qt * tx - across * qn * ty);
        tapY[j] = static_cast<float>(cy + along * qt * ty + across * qn * tx);
    }
}

void shiftedStencilSums(FrameConstants& f) {
    // In double, rounded once per sum: each is a fixed property of the frame, not of the pixel.
    double side[4] = {}, sideCross[4] = {}, corner[4] = {}, reach[2] = {};
    for (int j = 0; j < kOcclusionTaps; ++j) {
        const double x = f.tapX[j], y = -static_cast<double>(f.tapY[j]);  // y down, as rows grow
        const double cross = std::fabs(x * y);
        const int horizontal = x > 0 ? 0 : 1, vertical = y > 0 ? 2 : 3;
        if (x != 0) side[horizontal] += std::fabs(x), sideCross[horizontal] += cross;
        if (y != 0) side[vertical] += std::fabs(y), sideCross[vertical] += cross;
        if (x != 0 && y != 0) corner[(y > 0 ? 2 : 0) + (x > 0 ? 1 : 0)] += cross;
        reach[0] = std::max(reach[0], std::fabs(x));
        reach[1] = std::max(reach[1], std::fabs(y));
    }
    for (int i = 0; i < 4; ++i) {
        f.stencilSide[i] = static_cast<float>(side[i] / kOcclusionTaps);
        f.stencilSideCross[i] = static_cast<float>(sideCross[i] / kOcclusionTaps);
        f.stencilCorner[i] = static_cast<float>(corner[i] / kOcclusionTaps);
    }
    f.stencilReach[0] = static_cast<float>(reach[0]);
    f.stencilReach[1] = static_cast<float>(reach[1]);
}

namespace {

// The eye depth of the frame's nearest (largest: eye z is negative) or farthest sample, over the
// image's corners at kFirst or kLast.
float cornerDepth(const FrameConstants& f, bool nearest) {
    float chosen = 0.0f;
    for (int i = 0; i < 4; ++i) {
        const RaySetup corner = setupRay(f, (i & 1) ? f.width - 1 : 0, (i & 2) ? f.height - 1 : 0);
        const float z =
            corner.zEye0 + corner.zEyeStep * static_cast<float>(nearest ? f.kFirst : f.kLast);
        chosen = i == 0 ? z : nearest ? std::max(chosen, z) : std::min(chosen, z);
    }
    return std::min(chosen, -1e-6f);
}

}  // namespace

int tapReachPixels(const FrameConstants& f) {
    float sx, sy;
    tapScale(f, cornerDepth(f, true), sx, sy);
    float reach = 0.0f;
    for (int j = 0; j < kOcclusionTaps; ++j)
        reach = std::max({reach, std::fabs(sx * f.tapX[j]), std::fabs(sy * f.tapY[j])});
    return static_cast<int>(std::floor(reach)) + 1;
}

TapReach tapReachPerSide(const FrameConstants& f) {
    const int reach = tapReachPixels(f);
    float sx, sy, farX, farY;
    tapScale(f, cornerDepth(f, true), sx, sy);
    tapScale(f, cornerDepth(f, false), farX, farY);
    // The scale keeps its sign between the two ends (it is a ratio of linear functions of the
    // depth, with no pole in front of the camera), so each side's extreme offset is the nearest
    // sample's.
    if (!(sx * farX > 0.0f && sy * farY > 0.0f)) return TapReach::symmetric(reach);
    float lowX = sx * f.tapX[0], highX = lowX, lowY = sy * f.tapY[0], highY = lowY;
    for (int j = 1; j < kOcclusionTaps; ++j) {
        lowX = std::min(lowX, sx * f.tapX[j]), highX = std::max(highX, sx * f.tapX[j]);
        lowY = std::min(lowY, sy * f.tapY[j]), highY = std::max(highY, sy * f.tapY[j]);
    }
    auto side = [reach](float cells) {
        return std::clamp(static_cast<int>(std::floor(cells)), 0, reach);
    };
    return {side(-std::floor(lowX)), side(std::floor(highX) + 1.0f), side(-std::floor(lowY)),
            side(std::floor(highY) + 1.0f)};
}

OcclusionMetric occlusionMetric(const TapReach& reach) {
    OcclusionMetric m{};
    m.unit = 1;
    for (int r : {reach.right, reach.left, reach.down, reach.up})
        if (r > 0) m.unit = std::lcm(m.unit, int64_t{r});
    auto axis = [&](int r) { return r > 0 ? m.unit / r : kNoOcclusionMove; };
    const int64_t x[3] = {axis(reach.left), 0, axis(reach.right)};
    const int64_t y[3] = {axis(reach.up), 0, axis(reach.down)};
    for (int my = 0; my < 3; ++my)
        for (int mx = 0; mx < 3; ++mx)
            // A diagonal where one side cannot move at all is no move either: its targets
            // beyond the other axis are out of reach, and the axis moves reach the rest.
            m.move[my][mx] = my == 1                                      ? x[mx]
                             : mx == 1                                    ? y[my]
                             : std::max(x[mx], y[my]) >= kNoOcclusionMove ? kNoOcclusionMove
                                                                          : std::min(x[mx], y[my]);
    return m;
}

std::vector<OcclusionMove> occlusionGaugeMoves(const OcclusionMetric& m, int64_t scaleX,
                                               int64_t scaleY) {
    auto scaled = [](int64_t cost, int64_t by) {
        return cost >= kNoOcclusionMove ? kNoOcclusionMove : cost * by;
    };
    // Per cell along each axis: right, left, down, up.
    const int64_t right = scaled(m.move[1][2], scaleX), left = scaled(m.move[1][0], scaleX);
    const int64_t down = scaled(m.move[2][1], scaleY), up = scaled(m.move[0][1], scaleY);
    std::vector<OcclusionMove> moves;
    auto add = [&](int dx, int dy) {
        const int64_t x = dx > 0 ? right * dx : dx < 0 ? left * -dx : 0;
        const int64_t y = dy > 0 ? down * dy : dy < 0 ? up * -dy : 0;
        moves.push_back({dx, dy, std::max(x, y)});
    };
    if (right < kNoOcclusionMove) add(1, 0);
    if (left < kNoOcclusionMove) add(-1, 0);
    if (down < kNoOcclusionMove) add(0, 1);
    if (up < kNoOcclusionMove) add(0, -1);
    for (int sy : {-1, 1})
        for (int sx : {-1, 1}) {
            const int64_t cx = sx > 0 ? right : left, cy = sy > 0 ? down : up;
            if (cx >= kNoOcclusionMove || cy >= kNoOcclusionMove) continue;  // axes only
            // The quadrant's two faces meet on the ray |dx| · cx = |dy| · cy, whose primitive
            // vector is (a, b); each of the cones [x axis, ray] and [ray, y axis] is generated
            // by its two edges and the lattice points of its fundamental parallelogram: (⌈k·a/b⌉,
            // k) for k < b, and (k, ⌈k·b/a⌉) for k < a.
            const int64_t g = std::gcd(cx, cy);
            const int64_t a = cy / g, b = cx / g;
            if (a + b > 32) {  // a long ray: the cheaper axis on the diagonal (a lower bound)
                moves.push_back({sx, sy, std::min(cx, cy)});
                continue;
            }
            add(static_cast<int>(sx * a), static_cast<int>(sy * b));
            for (int64_t k = 1; k < b; ++k)
                add(static_cast<int>(sx * ((k * a + b - 1) / b)), static_cast<int>(sy * k));
            for (int64_t k = 1; k < a; ++k)
                add(static_cast<int>(sx * k), static_cast<int>(sy * ((k * b + a - 1) / a)));
        }
    return moves;
}

namespace {

// The two raster sweeps over `take`: (dx, dy, cost) adds cost to the value at (x + dx, y + dy)
// (negative for the maximum). The first sweep takes the entries above and to the left, the
// second those below and to the right. Every target in a quadrant and a face of the gauge is a
// sum of that cone's generators, all within the quadrant, and such a path reordered with the
// first sweep's moves first is a monotone path of the same cost inside the rectangle between its
// ends: the sweeps find it, so the result is the gauge's exactly (or, for a quadrant that takes
// the diagonal bound, no more than it).
template <bool Minimum>
void metricPasses(std::vector<int64_t>& v, int w, int h, const std::vector<OcclusionMove>& take) {
    auto better = [](int64_t a, int64_t b) { return Minimum ? std::min(a, b) : std::max(a, b); };
    int64_t fromLeft = 0, fromRight = 0;
    bool haveLeft = false, haveRight = false;
    for (const OcclusionMove& t : take)
        if (t.dy == 0)
            (t.dx < 0 ? fromLeft : fromRight) = t.cost, (t.dx < 0 ? haveLeft : haveRight) = true;
    // (Each entry independent across the row, so that the loop vectorises.)
    // The three neighbours in the next row over (the only moves of a symmetric reach, and most
    // of any other) in one loop; any longer move in a loop of its own. An absent neighbour takes
    // a cost that never wins.
    const int64_t never = Minimum ? 4 * kNoOcclusionMove : -4 * kNoOcclusionMove;
    int64_t near[2][3] = {{never, never, never}, {never, never, never}};  // above, below
    for (const OcclusionMove& t : take)
        if ((t.dy == -1 || t.dy == 1) && t.dx >= -1 && t.dx <= 1) near[t.dy > 0][t.dx + 1] = t.cost;
    auto fromRow = [&](int y, bool above) {
        int64_t* row = v.data() + static_cast<std::size_t>(y) * w;
        const int next = above ? y - 1 : y + 1;
        if (next >= 0 && next < h) {
            const int64_t* other = v.data() + static_cast<std::size_t>(next) * w;
            const int64_t(&c)[3] = near[above ? 0 : 1];
            if (w == 1) {
                row[0] = better(row[0], other[0] + c[1]);
            } else {
                row[0] = better(row[0], better(other[0] + c[1], other[1] + c[2]));
                for (int x = 1; x + 1 < w; ++x)
                    row[x] = better(row[x], better(better(other[x - 1] + c[0], other[x] + c[1]),
                                                   other[x + 1] + c[2]));
                row[w - 1] = better(row[w - 1], better(other[w - 2] + c[0], other[w - 1] + c[1]));
            }
        }
        for (const OcclusionMove& t : take) {
            if (t.dy == 0 || (t.dy < 0) != above) continue;
            if ((t.dy == -1 || t.dy == 1) && t.dx >= -1 && t.dx <= 1) continue;  // done above
            const int from = y + t.dy;
            if (from < 0 || from >= h) continue;
            const int64_t* other = v.data() + static_cast<std::size_t>(from) * w + t.dx;
            const int x0 = std::max(0, -t.dx), x1 = std::min(w, w - t.dx);
            for (int x = x0; x < x1; ++x) row[x] = better(row[x], other[x] + t.cost);
        }
    };
    for (int y = 0; y < h; ++y) {
        fromRow(y, true);
        int64_t* row = v.data() + static_cast<std::size_t>(y) * w;
        if (haveLeft)
            for (int x = 1; x < w; ++x) row[x] = better(row[x], row[x - 1] + fromLeft);
    }
    for (int y = h - 1; y >= 0; --y) {
        fromRow(y, false);
        int64_t* row = v.data() + static_cast<std::size_t>(y) * w;
        if (haveRight)
            for (int x = w - 2; x >= 0; --x) row[x] = better(row[x], row[x + 1] + fromRight);
    }
}

}  // namespace

void occlusionDistanceTransform(std::vector<int64_t>& v, int width, int height,
                                const OcclusionMetric& metric, bool minimum, int64_t scaleX,
                                int64_t scaleY) {
    // Taking the value at p + d: for the minimum, occlusion moved from there to p, a move by −d;
    // for the maximum, p's entry is read there, a move by d.
    std::vector<OcclusionMove> take;
    for (const OcclusionMove& m : occlusionGaugeMoves(metric, scaleX, scaleY))
        take.push_back(minimum ? OcclusionMove{-m.dx, -m.dy, m.cost}
                               : OcclusionMove{m.dx, m.dy, -m.cost});
    if (minimum)
        metricPasses<true>(v, width, height, take);
    else
        metricPasses<false>(v, width, height, take);
}

namespace {

constexpr int64_t kNoTileValue = int64_t{1} << 40;

// The pixels of two different tiles c tiles apart across (in tiles) are at least (c − 1)·W + 1
// pixels apart across, W the tile width (likewise down). So with H the tiles' transform under
// the metric's moves scaled by the tile size, G = better(f, better over the 8 neighbours N of
// H(N) ± one pixel's move between N and the tile) is a conservative bound per tile: the
// staircase path to a neighbour, then one pixel's move into the tile.
//
// g receives G; h is scratch.
template <bool Minimum>
void conservativeTileTransform(const std::vector<int64_t>& f, int tilesX, int tilesY, int tileWidth,
                               int tileHeight, const OcclusionMetric& metric,
                               std::vector<int64_t>& h, std::vector<int64_t>& g) {
    auto better = [](int64_t a, int64_t b) { return Minimum ? std::min(a, b) : std::max(a, b); };
    const int w = tilesX;
    h = f;
    occlusionDistanceTransform(h, tilesX, tilesY, metric, Minimum, tileWidth, tileHeight);
    g.resize(f.size());
    for (int y = 0; y < tilesY; ++y)
        for (int x = 0; x < w; ++x) {
            const std::size_t at = static_cast<std::size_t>(y) * w + x;
            int64_t value = f[at];
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) {
                    const int nx = x + dx, ny = y + dy;
                    if ((dx == 0 && dy == 0) || nx < 0 || nx >= w || ny < 0 || ny >= tilesY)
                        continue;
                    const int64_t neighbour = h[static_cast<std::size_t>(ny) * w + nx];
                    value = better(value, Minimum ? neighbour + metric.move[1 - dy][1 - dx]
                                                  : neighbour - metric.move[dy + 1][dx + 1]);
                }
            g[at] = value;
        }
}

}  // namespace

void tileNeededIntervals(const std::vector<int>& lastRead, int tilesX, int tilesY, int tileWidth,
                         int tileHeight, const TapReach& reach, std::vector<int>& needed,
                         TileTransformScratch& scratch) {
    const OcclusionMetric metric = occlusionMetric(reach);
    const int64_t unit = metric.unit;
    std::vector<int64_t>& last = scratch.values;
    last.resize(lastRead.size());
    for (std::size_t i = 0; i < last.size(); ++i)
        last[i] = lastRead[i] == kNoTileActivity ? -kNoTileValue : int64_t(lastRead[i]) * unit;
    conservativeTileTransform<false>(last, tilesX, tilesY, tileWidth, tileHeight, metric,
                                     scratch.transform, scratch.bound);
    const std::vector<int64_t>& h = scratch.bound;
    needed.resize(h.size());
    for (std::size_t i = 0; i < h.size(); ++i)
        needed[i] =
            h[i] <= -kNoTileValue / 2 ? -(1 << 30) : static_cast<int>((h[i] + unit - 1) / unit);
}

void tileNeededIntervals(const std::vector<int>& lastRead, int tilesX, int tilesY, int tileWidth,
                         int tileHeight, int reach, std::vector<int>& needed,
                         TileTransformScratch& scratch) {
    tileNeededIntervals(lastRead, tilesX, tilesY, tileWidth, tileHeight, TapReach::symmetric(reach),
                        needed, scratch);
}

std::vector<int> tileNeededIntervals(const std::vector<int>& lastRead, int tilesX, int tilesY,
                                     int tileWidth, int tileHeight, int reach) {
    std::vector<int> needed;
    TileTransformScratch scratch;
    tileNeededIntervals(lastRead, tilesX, tilesY, tileWidth, tileHeight, reach, needed, scratch);
    return needed;
}

std::vector<IntervalRange> tileOcclusionWindows(const std::vector<IntervalRange>& activity,
                                                int tilesX, int tilesY, int tileWidth,
                                                int tileHeight, const TapReach& reach) {
    const OcclusionMetric metric = occlusionMetric(reach);
    const int64_t unit = metric.unit;
    const std::size_t n = static_cast<std::size_t>(tilesX) * tilesY;
    std::vector<int64_t> first(n);
    std::vector<int> last(n);
    for (std::size_t i = 0; i < n; ++i) {
        const bool active = activity[i].first <= activity[i].last;
        first[i] = active ? int64_t(activity[i].first) * unit : kNoTileValue;
        last[i] = active ? activity[i].last : kNoTileActivity;
    }
    std::vector<int64_t> h, g;
    conservativeTileTransform<true>(first, tilesX, tilesY, tileWidth, tileHeight, metric, h, g);
    std::vector<int> needed;
    TileTransformScratch scratch;
    tileNeededIntervals(last, tilesX, tilesY, tileWidth, tileHeight, reach, needed, scratch);
    std::vector<IntervalRange> windows(n);
    for (std::size_t i = 0; i < n; ++i) {
        const int64_t lo =
            g[i] >= kNoTileValue / 2 ? int64_t{1} << 30 : (g[i] < 0 ? -1 : g[i] / unit);
        windows[i] = {static_cast<int>(lo), needed[i]};
    }
    return windows;
}

std::vector<IntervalRange> tileOcclusionWindows(const std::vector<IntervalRange>& activity,
                                                int tilesX, int tilesY, int tileWidth,
                                                int tileHeight, int reach) {
    return tileOcclusionWindows(activity, tilesX, tilesY, tileWidth, tileHeight,
                                TapReach::symmetric(reach));
}

std::vector<IntervalRange> coarsenActivity(const std::vector<IntervalRange>& activity, int tilesX,
                                           int tilesY, int factorX, int factorY, int& coarseX,
                                           int& coarseY) {
    coarseX = (tilesX + factorX - 1) / factorX;
    coarseY = (tilesY + factorY - 1) / factorY;
    std::vector<IntervalRange> coarse(static_cast<std::size_t>(coarseX) * coarseY,
                                      IntervalRange{0x7fffffff, -0x7fffffff});
    for (int y = 0; y < tilesY; ++y)
        for (int x = 0; x < tilesX; ++x) {
            const IntervalRange& a = activity[static_cast<std::size_t>(y) * tilesX + x];
            if (a.first > a.last) continue;
            IntervalRange& c =
                coarse[static_cast<std::size_t>(y / factorY) * coarseX + x / factorX];
            c.first = std::min(c.first, a.first);
            c.last = std::max(c.last, a.last);
        }
    return coarse;
}

std::vector<IntervalRange> grownTileActivity(const std::vector<IntervalRange>& fine, int fineTilesX,
                                             int fineTilesY, int fineWidth, int fineHeight,
                                             int tileWidth, int tileHeight, int margin, int width,
                                             int height) {
    const int tilesX = (width + tileWidth - 1) / tileWidth,
              tilesY = (height + tileHeight - 1) / tileHeight;
    std::vector<IntervalRange> grown(static_cast<std::size_t>(tilesX) * tilesY,
                                     IntervalRange{0x7fffffff, -0x7fffffff});
    for (int ty = 0; ty < tilesY; ++ty)
        for (int tx = 0; tx < tilesX; ++tx) {
            const int x0 = std::max(tx * tileWidth - margin, 0),
                      y0 = std::max(ty * tileHeight - margin, 0);
            const int x1 = std::min((tx + 1) * tileWidth + margin, width) - 1,
                      y1 = std::min((ty + 1) * tileHeight + margin, height) - 1;
            IntervalRange& g = grown[static_cast<std::size_t>(ty) * tilesX + tx];
            for (int fy = y0 / fineHeight; fy <= std::min(y1 / fineHeight, fineTilesY - 1); ++fy)
                for (int fx = x0 / fineWidth; fx <= std::min(x1 / fineWidth, fineTilesX - 1);
                     ++fx) {
                    const IntervalRange& a = fine[static_cast<std::size_t>(fy) * fineTilesX + fx];
                    if (a.first > a.last) continue;
                    g.first = std::min(g.first, a.first);
                    g.last = std::max(g.last, a.last);
                }
        }
    return grown;
}

namespace {

// The frame at RenderParams' step × 2^stepLevel.
PreparedFrame prepareFrameAt(const Scene& scene, int width, int height, int stepLevel) {
    const VolumeView& volume = scene.volume;
    if ((!volume.voxels && !scene.bricks) || volume.dims.x <= 0 || volume.dims.y <= 0 ||
        volume.dims.z <= 0)
        throw RenderError("render: the scene has no volume");
    if (scene.bricks) validateBricks(*scene.bricks, volume.dims);
    if (width <= 0 || height <= 0) throw RenderError("render: image size must be positive");
    RenderParams p = scene.params.atQuality(scene.params.quality);
    p.step = std::ldexp(p.step, stepLevel);
    if (!(p.step > 0.0f) || !(p.referenceStep > 0.0f))
        throw RenderError("render: the step Δt must be positive");
    if (p.occlusionInterval < 1)
        throw RenderError("render: the occlusion interval Δb must be at least 1");
    if (!(p.coneAngleDegrees >= 0.0f && p.coneAngleDegrees < 89.0f))
        throw RenderError("render: the cone angle θ must be in [0°, 89°)");
    const auto& entries = scene.transfer.entries;
    if (entries.size() < 2)
        throw RenderError("render: the transfer function needs at least two entries");
    if (volume.format == VoxelFormat::UInt8 && entries.size() != 256)
        throw RenderError("render: uint8 volumes need a 256-entry transfer table");
    if (volume.format == VoxelFormat::Float32 &&
        !(scene.transfer.valueMax > scene.transfer.valueMin))
        throw RenderError("render: the transfer function's value range is empty");
    if (volume.format == VoxelFormat::Float32 &&
        !std::isfinite(static_cast<float>(entries.size() - 1) /
                       (scene.transfer.valueMax - scene.transfer.valueMin)))
        throw RenderError("render: the transfer function's value range is not finite in float32");

    PreparedFrame out;
    FrameConstants& f = out.constants;
    f.width = width;
    f.height = height;
    const glm::mat4 view = scene.camera.view();
    const glm::mat4 projection =
        scene.camera.projection(static_cast<float>(width) / static_cast<float>(height));
    const glm::mat4 inverseVP = glm::inverse(projection * view);
    auto ndcX = [&](float px) { return (px + 0.5f) * 2.0f / static_cast<float>(width) - 1.0f; };
    auto ndcY = [&](float py) { return 1.0f - (py + 0.5f) * 2.0f / static_cast<float>(height); };
    // Both planes are affine in pixel coordinates; take the deltas over the whole image.
    const float lastX = static_cast<float>(std::max(width - 1, 1)),
                lastY = static_cast<float>(std::max(height - 1, 1));
    for (int plane = 0; plane < 2; ++plane) {
        const float z = plane == 0 ? -1.0f : 1.0f;
        const glm::vec3 o = unproject(inverseVP, ndcX(0), ndcY(0), z);
        const glm::vec3 ox = (unproject(inverseVP, ndcX(lastX), ndcY(0), z) - o) / lastX;
        const glm::vec3 oy = (unproject(inverseVP, ndcX(0), ndcY(lastY), z) - o) / lastY;
        (plane == 0 ? f.nearOrigin : f.farOrigin) = toFloat3(o);
        (plane == 0 ? f.nearPerPixelX : f.farPerPixelX) = toFloat3(ox);
        (plane == 0 ? f.nearPerPixelY : f.farPerPixelY) = toFloat3(oy);
    }
    const glm::mat4 worldToVoxel = glm::inverse(volume.voxelToWorld);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c) f.worldToVoxel[r * 4 + c] = worldToVoxel[c][r];
    f.dims[0] = volume.dims.x;
    f.dims[1] = volume.dims.y;
    f.dims[2] = volume.dims.z;
    f.boxMin = {-0.5f, -0.5f, -0.5f};
    f.boxMax = {volume.dims.x - 0.5f, volume.dims.y - 0.5f, volume.dims.z - 0.5f};
    f.step = p.step;
    f.stepLevel = stepLevel;
    for (int c = 0; c < 4; ++c) {
        f.viewZ[c] = view[c][2];
        f.projRow0[c] = projection[c][0];
        f.projRow1[c] = projection[c][1];
        f.projRow3[c] = projection[c][3];
    }
    const float radius =
        static_cast<float>(p.occlusionInterval) * p.step *
        std::tan(p.coneAngleDegrees * static_cast<float>(std::numbers::pi) / 180.0f);
    // The headlight keeps the ring and its 3×3 stencil bit for bit; a tilted light takes the
    // ellipse's 8 taps (docs/renderer.md, "Light direction").
    const EffectiveLight light = effectiveLight(p.light, p.coneAngleDegrees);
    if (light.headlight())
        occlusionTapOffsets(radius, f.tapX, f.tapY);
    else
        tiltedOcclusionTapOffsets(radius, static_cast<float>(p.occlusionInterval) * p.step,
                                  light.direction, f.tapX, f.tapY);
    f.halfWidth = 0.5f * static_cast<float>(width);
    f.halfHeight = 0.5f * static_cast<float>(height);
    f.occlusionStencil = light.headlight() ? 1 : 2;
    shiftedStencilSums(f);
    f.occlusionInterval = p.occlusionInterval;
    f.directionalOcclusion = p.shading == Shading::DirectionalOcclusion ? 1 : 0;
    f.earlyTermination = p.earlyTermination ? 1 : 0;
    f.ambient = p.ambient;
    if (!(p.surfaceReveal >= 0.0f && p.surfaceReveal <= 1.0f))
        throw RenderError("render: the horizon reveal must be in [0, 1]");
    f.surfaceReveal = p.surfaceReveal;
    if (scene.planes.size() > static_cast<std::size_t>(kMaxSlicePlanes))
        throw RenderError("render: at most " + std::to_string(kMaxSlicePlanes) + " slice planes");
    f.planeCount = static_cast<int>(scene.planes.size());
    for (int i = 0; i < f.planeCount; ++i) {
        const SlicePlane& plane = scene.planes[static_cast<std::size_t>(i)];
        if (plane.axis < 0 || plane.axis > 2)
            throw RenderError("render: a slice plane's axis must be 0, 1 or 2");
        f.planeAxis[i] = plane.axis;
        f.planePosition[i] = plane.position;
    }
    if (scene.curtain.size() > static_cast<std::size_t>(kMaxCurtainWalls))
        throw RenderError("render: at most " + std::to_string(kMaxCurtainWalls) + " curtain walls");
    f.curtainCount = static_cast<int>(scene.curtain.size());
    for (int i = 0; i < f.curtainCount; ++i) {
        const CurtainWall& w = scene.curtain[static_cast<std::size_t>(i)];
        if (!std::isfinite(w.y0) || !std::isfinite(w.z0) || !std::isfinite(w.y1) ||
            !std::isfinite(w.z1))
            throw RenderError("render: a curtain wall's ends must be finite");
        f.curtainWall[i][0] = w.y0;
        f.curtainWall[i][1] = w.z0;
        f.curtainWall[i][2] = w.y1;
        f.curtainWall[i][3] = w.z1;
    }
    if (scene.surfaces.size() > static_cast<std::size_t>(kMaxSurfaces))
        throw RenderError("render: at most " + std::to_string(kMaxSurfaces) + " horizon surfaces");
    for (const HeightFieldSurface& s : scene.surfaces)
        if (!s.heights || !s.colours) throw RenderError("render: a horizon surface has no data");
    f.surfaceCount = static_cast<int>(scene.surfaces.size());

    // Transfer table with absorption and the opacity correction for this step applied per entry.
    const double exponent = static_cast<double>(p.step) / p.referenceStep;
    out.table.resize(entries.size());
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const auto& e = entries[i];
        const double alpha = std::clamp(static_cast<double>(e[3]) * p.absorption, 0.0, 1.0);
        const double corrected = 1.0 - std::pow(1.0 - alpha, exponent);
        out.table[i] = {e[0], e[1], e[2], static_cast<float>(corrected)};
    }
    f.tfCount = static_cast<int>(entries.size());
    // Plane colours follow the transfer entries in the same table (one upload, one texture).
    f.planeTableOffset = 0;
    if (!scene.planeColours.empty()) {
        if (scene.planeColours.size() != entries.size())
            throw RenderError("render: the slice planes' colour table needs " +
                              std::to_string(entries.size()) + " entries, like the transfer table");
        f.planeTableOffset = f.tfCount;
        for (const auto& c : scene.planeColours) out.table.push_back({c[0], c[1], c[2], 1.0f});
    }
    if (volume.format == VoxelFormat::UInt8) {
        f.tfScale = 255.0f;  // samples are normalised codes in [0, 1]
        f.tfOffset = 0.0f;
    } else {
        f.tfScale =
            static_cast<float>(f.tfCount - 1) / (scene.transfer.valueMax - scene.transfer.valueMin);
        f.tfOffset = -scene.transfer.valueMin * f.tfScale;
    }

    // A conservative global step range, computed here once so that every backend anchors its
    // occlusion intervals at the same step. t along a ray through box point q is
    // |q − eye| − near / cos(angle of the ray to the view axis) (perspective), or the depth of q
    // in front of the near plane (orthographic).
    const glm::vec3 eye = scene.camera.eye();
    const glm::vec3 forward = scene.camera.forward();
    float tMin = std::numeric_limits<float>::max(), tMax = 0.0f;
    glm::vec3 centre(0.0f);
    glm::vec3 corners[8];
    for (int c = 0; c < 8; ++c) {
        const glm::vec3 v((c & 1) ? f.boxMax.x : f.boxMin.x, (c & 2) ? f.boxMax.y : f.boxMin.y,
                          (c & 4) ? f.boxMax.z : f.boxMin.z);
        corners[c] = glm::vec3(volume.voxelToWorld * glm::vec4(v, 1.0f));
        centre += corners[c] / 8.0f;
    }
    if (scene.camera.orthographic) {
        for (const auto& q : corners) {
            const float depth = glm::dot(q - eye, forward) - scene.camera.nearPlane;
            tMin = std::min(tMin, depth);
            tMax = std::max(tMax, depth);
        }
    } else {
        float radius2 = 0.0f;
        for (const auto& q : corners) {
            radius2 = std::max(radius2, glm::length(q - centre));
            tMax = std::max(tMax, glm::length(q - eye) - scene.camera.nearPlane);
        }
        // The most oblique ray is through a corner pixel.
        float minCos = 1.0f;
        for (int c = 0; c < 4; ++c) {
            const glm::vec3 n =
                unproject(inverseVP, (c & 1) ? 1.0f : -1.0f, (c & 2) ? 1.0f : -1.0f, -1.0f);
            minCos = std::min(minCos, glm::dot(glm::normalize(n - eye), forward));
        }
        const float closest = std::max(0.0f, glm::length(centre - eye) - radius2);
        tMin = closest - scene.camera.nearPlane / std::max(minCos, 1e-3f);
    }
    tMin = std::max(tMin, 0.0f);
    tMax = std::max(tMax, 0.0f) + p.step;
    f.kFirst = static_cast<int>(std::floor(tMin / p.step));
    f.kLast = static_cast<int>(std::ceil(tMax / p.step));
    const int64_t stepCount = int64_t(f.kLast) - f.kFirst + 1;
    if (stepCount > 1 << 24)
        throw RenderError("render: more than 16 million steps per ray; increase the step Δt");
    f.intervals = static_cast<int>((stepCount + p.occlusionInterval - 1) / p.occlusionInterval);
    return out;
}

// About this many rays along the image's longer side, and its last row and column, stand for the
// frame's footprints (1.3 ms a frame for 128 rays, 0.06 ms for 32).
constexpr int kFootprintGridRays = 32;
// The smallest footprint among them is taken this much smaller, for the rays between them: every
// ray's smallest was at most 2.6 % below the grid's over 360 views of three surveys (close,
// framed and far, perspective and orthographic, 960 and 1920 pixels wide).
constexpr float kFootprintGridMargin = 0.9f;

}  // namespace

int finestWantedLevel(const FrameConstants& f, const BrickedVolume& bricks) {
    const int coarsest = static_cast<int>(bricks.levels.size()) - 1;
    if (!bricks.levelOfDetail || coarsest <= 0) return 0;
    const int spacing = std::max(1, std::max(f.width, f.height) / kFootprintGridRays);
    float smallest = std::numeric_limits<float>::infinity();
    auto visit = [&](int x, int y) {
        const RayGeometry g = rayGeometry(f, x, y);
        if (g.t1 < g.t0) return;
        const RayGeometry right = rayGeometry(f, x + 1, y), below = rayGeometry(f, x, y + 1);
        // Linear in t along the ray (nearly, in perspective), so smallest at an end.
        smallest = std::min({smallest, footprintAt(g, right, below, g.t0),
                             footprintAt(g, right, below, std::min(g.t1, g.tPlane))});
    };
    for (int y = 0;; y = std::min(y + spacing, f.height - 1)) {
        for (int x = 0;; x = std::min(x + spacing, f.width - 1)) {
            visit(x, y);
            if (x == f.width - 1) break;
        }
        if (y == f.height - 1) break;
    }
    return levelForFootprint(kFootprintGridMargin * smallest, true, coarsest);
}

PreparedFrame prepareFrame(const Scene& scene, int width, int height) {
    PreparedFrame frame = prepareFrameAt(scene, width, height, 0);
    if (!scene.bricks) return frame;
    const int level = finestWantedLevel(frame.constants, *scene.bricks);
    return level > 0 ? prepareFrameAt(scene, width, height, level) : frame;
}

}  // namespace penumbra::render
