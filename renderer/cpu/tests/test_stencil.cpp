// The occlusion update's 3×3 stencil (RayMath.h, occlusionStencil): where every tap lies within
// one pixel it replaces the 8 bilinear lookups by one weighted sum of the pixel and its 8
// neighbours. It must give the mean of the taps up to float rounding, the clamp-free and the AVX2
// versions must give its bits exactly, and whole renders must stay within the bound that
// rounding allows.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <tuple>
#include <vector>

#include "OcclusionKernels.h"
#include "SceneBuilders.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/render/RayMath.h"

using namespace penumbra::render;
using namespace penumbra::render::test;

namespace {

using Fixture = OcclusionFixture;

std::vector<float> randomBuffer(int width, int height) {
    std::vector<float> buffer(static_cast<std::size_t>(width) * height);
    uint32_t state = 2024u;
    for (float& v : buffer) {
        state = state * 1664525u + 1013904223u;
        v = static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
    }
    return buffer;
}

// The mean of the 8 taps, each an edge-clamped bilinear lookup, in double precision: the
// definition, computed independently of RayMath's float code.
double meanOfTaps(const std::vector<float>& buffer, int width, int height, const FrameConstants& f,
                  int x, int y, float sx, float sy) {
    auto at = [&](int px, int py) {
        return static_cast<double>(buffer[static_cast<std::size_t>(py) * width + px]);
    };
    double sum = 0.0;
    for (int j = 0; j < kOcclusionTaps; ++j) {
        const double bx = std::clamp(x + double(sx) * f.tapX[j], 0.0, double(width - 1));
        const double by = std::clamp(y + double(sy) * f.tapY[j], 0.0, double(height - 1));
        const int x0 = static_cast<int>(bx), y0 = static_cast<int>(by);
        const int x1 = std::min(x0 + 1, width - 1), y1 = std::min(y0 + 1, height - 1);
        const double fx = bx - x0, fy = by - y0;
        sum += (1 - fy) * ((1 - fx) * at(x0, y0) + fx * at(x1, y0)) +
               fy * ((1 - fx) * at(x0, y1) + fx * at(x1, y1));
    }
    return sum / kOcclusionTaps;
}

// Whether f's stencil (either kind) replaces the taps at tap scale (sx, sy).
bool stencilApplies(const FrameConstants& f, float sx, float sy) {
    OcclusionStencil s;
    ShiftedOcclusionStencil shifted;
    return f.occlusionStencil == 1
               ? occlusionStencil(f, sx, sy, s)
               : f.occlusionStencil == 2 && shiftedOcclusionStencil(f, sx, sy, shifted);
}

// Lights tilted 35° (the benchmark's), 20° along the screen's x axis and 60° down the y axis:
// taps on every side, taps with an exact zero component, and a footprint wholly to one side.
const glm::vec3 kTiltedLights[] = {glm::normalize(glm::vec3(-0.41f, 0.41f, 0.82f)),
                                   glm::vec3(std::sin(0.349f), 0.0f, std::cos(0.349f)),
                                   glm::vec3(0.0f, -std::sin(1.047f), std::cos(1.047f))};

}  // namespace

TEST(OcclusionStencil, IsTheMeanOfTheBilinearTaps) {
    Fixture fx;
    fx.view(40, 25, false, 0.6f);
    const int width = 37, height = 29;
    FrameConstants f = prepareFrame(fx.scene, width, height).constants;
    ASSERT_EQ(f.occlusionStencil, 1);  // the default
    const std::vector<float> buffer = randomBuffer(width, height);
    const std::vector<float> ones(buffer.size(), 1.0f);
    // The stencil sums 9 products of values ≤ 1 with weights that sum to 1, and its weights take
    // ~10 operations: ~20 roundings of at most 2^-24 relative each, hence 1.5e-6. (A wrong weight
    // is off by ~1e-2.)
    const double tolerance = 1.5e-6;
    int stencilPixels = 0, tapPixels = 0;
    for (float radius : {0.0f, 0.3f, 0.9f, 2.5f}) {
        occlusionTapOffsets(radius, f.tapX, f.tapY);
        for (float zEye : {-2.0f, -6.0f, -20.0f, -60.0f})
            for (int y = 0; y < height; ++y)
                for (int x = 0; x < width; ++x) {
                    float sx, sy;
                    tapScale(f, zEye, sx, sy);
                    OcclusionStencil s;
                    const bool stencil = occlusionStencil(f, sx, sy, s);
                    stencilPixels += stencil;
                    tapPixels += !stencil;
                    const float value = occlusionUpdate(f, buffer.data(), x, y, zEye, 1.0f);
                    const double error =
                        std::fabs(value - meanOfTaps(buffer, width, height, f, x, y, sx, sy));
                    ASSERT_LE(error, tolerance)
                        << "radius " << radius << " z " << zEye << " pixel " << x << "," << y;
                    // The 8 lookups are within the same bound (so the two differ by at most
                    // twice it).
                    f.occlusionStencil = 0;
                    const double tapError =
                        std::fabs(occlusionUpdate(f, buffer.data(), x, y, zEye, 1.0f) -
                                  meanOfTaps(buffer, width, height, f, x, y, sx, sy));
                    f.occlusionStencil = 1;
                    ASSERT_LE(tapError, tolerance) << "8 taps, radius " << radius << " z " << zEye
                                                   << " pixel " << x << "," << y;
                    // The clamp-free version, where its neighbours are inside: the same bits.
                    if (stencil && interiorPixel(f, 1, x, y)) {
                        ASSERT_EQ(interiorOcclusionUpdate(f, ImageBuffer{buffer.data(), width}, x,
                                                          y, zEye, 0.75f),
                                  occlusionUpdate(f, buffer.data(), x, y, zEye, 0.75f))
                            << "interior, radius " << radius << " pixel " << x << "," << y;
                    }
                    // Ones stay exactly one (the occlusion windows rely on it).
                    ASSERT_EQ(occlusionUpdate(f, ones.data(), x, y, zEye, 1.0f), 1.0f);
                }
    }
    // Both paths were exercised, and the taps beyond a pixel still go through the 8 lookups.
    EXPECT_GT(stencilPixels, width * height * 4);
    EXPECT_GT(tapPixels, width * height * 4);
}

// The tilted light's shifted stencil, on every pixel of a buffer: within the same bound of the
// exact mean of its taps, ones stay one, the clamp-free version gives the same bits, and taps
// that reach a pixel or more still go through the 8 lookups.
TEST(OcclusionStencil, TheShiftedStencilIsTheMeanOfTheTiltedTaps) {
    Fixture fx;
    fx.view(40, 25, false, 0.6f);
    const int width = 37, height = 29;
    FrameConstants f = prepareFrame(fx.scene, width, height).constants;
    const std::vector<float> buffer = randomBuffer(width, height);
    const std::vector<float> ones(buffer.size(), 1.0f);
    // ~25 roundings of at most 2^-24 relative each (weights of ~8 operations, 17 products and
    // sums of values and differences ≤ 1): within the headlight's 1.5e-6. A weight that takes a
    // tap to the wrong side is off by ~1e-2.
    // The 8 lookups beyond the stencil read each tap from its offset's floor and fraction
    // (tiltedTapsMean), so they are held to the same bound: reading it at x + offset instead, as
    // the headlight's taps do, rounds the position to the ulp of x (up to 2^-19 at x = 36), which
    // times the buffer's slope exceeds it.
    const double tolerance = 1.5e-6;
    int stencilPixels = 0, tapPixels = 0;
    for (const glm::vec3& light : kTiltedLights)
        for (float radius : {0.0f, 0.3f, 0.9f}) {
            tiltedOcclusionTapOffsets(radius, 0.6f, light, f.tapX, f.tapY);
            shiftedStencilSums(f);
            f.occlusionStencil = 2;
            for (float zEye : {-2.0f, -6.0f, -20.0f, -60.0f})
                for (int y = 0; y < height; ++y)
                    for (int x = 0; x < width; ++x) {
                        float sx, sy;
                        tapScale(f, zEye, sx, sy);
                        const bool stencil = stencilApplies(f, sx, sy);
                        stencilPixels += stencil;
                        tapPixels += !stencil;
                        const double error =
                            std::fabs(occlusionUpdate(f, buffer.data(), x, y, zEye, 1.0f) -
                                      meanOfTaps(buffer, width, height, f, x, y, sx, sy));
                        ASSERT_LE(error, tolerance)
                            << "stencil " << stencil << " light " << light.x << "," << light.y
                            << " radius " << radius << " z " << zEye << " pixel " << x << "," << y;
                        if (stencil && interiorPixel(f, 1, x, y)) {
                            ASSERT_EQ(interiorOcclusionUpdate(f, ImageBuffer{buffer.data(), width},
                                                              x, y, zEye, 0.75f),
                                      occlusionUpdate(f, buffer.data(), x, y, zEye, 0.75f))
                                << "interior, radius " << radius << " pixel " << x << "," << y;
                        }
                        ASSERT_EQ(occlusionUpdate(f, ones.data(), x, y, zEye, 1.0f), 1.0f);
                    }
        }
    EXPECT_GT(stencilPixels, width * height * 8);
    EXPECT_GT(tapPixels, width * height * 8);
}

// The shifted stencil's orientation: a projection that mirrors the image (sx < 0 or sy > 0)
// takes the 8 taps rather than weights meant for the other side.
TEST(OcclusionStencil, TheShiftedStencilRefusesAMirroredScale) {
    Fixture fx;
    fx.view(40, 25, false, 0.6f);
    FrameConstants f = prepareFrame(fx.scene, 37, 29).constants;
    tiltedOcclusionTapOffsets(0.3f, 0.6f, kTiltedLights[0], f.tapX, f.tapY);
    shiftedStencilSums(f);
    f.occlusionStencil = 2;
    ShiftedOcclusionStencil s;
    EXPECT_TRUE(shiftedOcclusionStencil(f, 0.5f, -0.5f, s));
    EXPECT_FALSE(shiftedOcclusionStencil(f, -0.5f, -0.5f, s));
    EXPECT_FALSE(shiftedOcclusionStencil(f, 0.5f, 0.5f, s));
    EXPECT_FALSE(shiftedOcclusionStencil(f, std::nanf(""), -0.5f, s));
}

// The vector row kernel's test frame: pixels x0 … x0 + count − 1 of row y, every tap inside a
// buffer of random entries (nowhere exactly 1).
struct VectorRow {
    static constexpr int x0 = 8, count = 80, y = 8, width = x0 + count + 8, height = 17;
    FrameConstants f;
    std::vector<float> buffer = randomBuffer(width, height);
    VectorRow() {
        Fixture fx;
        fx.view(40, 25, false, 0.6f);
        f = prepareFrame(fx.scene, width, height).constants;
    }
};

// The vector row over the test frame's pixels, lane by lane against the scalar code; every input
// within reach may differ from 1, so every group is computed. `written` receives its extent.
testing::AssertionResult vectorRowIsScalar(const VectorRow& row, const FrameConstants& f,
                                           const std::vector<float>& z0,
                                           const std::vector<float>& zs,
                                           const std::vector<float>& zEye, float zStep,
                                           const std::vector<float>& transmittance,
                                           const cpu::TiltedTapPieces* pieces,
                                           cpu::PixelRange& written) {
    std::vector<float> next(row.width, -1.0f);
    written = {};
    cpu::interiorOcclusionRowAvx2(f, row.buffer.data(), next.data(), row.y, row.x0, row.count,
                                  z0.data(), zs.data(), zStep, transmittance.data(),
                                  {{0, row.width - 1}, &written}, pieces);
    for (int i = 0; i < row.count; ++i) {
        const float scalar = interiorOcclusionUpdate(f, ImageBuffer{row.buffer.data(), row.width},
                                                     row.x0 + i, row.y, zEye[i], transmittance[i]);
        if (next[row.x0 + i] != scalar)
            return testing::AssertionFailure()
                   << "lane " << i << ": " << next[row.x0 + i] << " against " << scalar
                   << (pieces ? ", pieces" : "");
    }
    return testing::AssertionSuccess();
}

TEST(OcclusionStencil, VectorRowIsBitIdenticalToScalar) {
    if (!cpu::haveAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
    VectorRow row;
    const int x0 = row.x0, count = row.count, width = row.width;
    FrameConstants& f = row.f;
    for (int kind : {1, 2}) {  // the headlight's stencil, the tilted light's
        if (kind == 1) {
            occlusionTapOffsets(0.3f, f.tapX, f.tapY);
        } else {
            tiltedOcclusionTapOffsets(0.3f, 0.2f, kTiltedLights[0], f.tapX, f.tapY);
            shiftedStencilSums(f);
        }
        f.occlusionStencil = kind;
        // Depths that sweep the axis taps' offset from about 3 pixels down to 0.3 (it scales as
        // 1/|z|), lane by lane, so that groups of 8 mix stencil lanes and 8-tap lanes; every tap
        // stays inside the buffer, as interiorOcclusionRowAvx2 requires.
        float sx1, sy1;
        tapScale(f, -1.0f, sx1, sy1);
        const float offsetAtOne = std::fabs(sx1 * f.tapX[0]);
        // Each depth as the renderer passes it: an eye depth at step 0 and one per step, at zStep.
        const float zStep = 37.0f;
        std::vector<float> zEye(count), z0(count), zs(count), transmittance(count),
            next(width, -1.0f);
        int stencilLanes = 0, mixedGroups = 0;
        const float reach = kind == 1 ? 7.0f : 9.0f;
        for (int i = 0; i < count; ++i) {
            zs[i] = -0.01f * static_cast<float>(i % 5);
            z0[i] = -offsetAtOne / 3.0f * std::pow(10.0f, static_cast<float>(i) / (count - 1)) -
                    zs[i] * zStep;
            zEye[i] = z0[i] + zs[i] * zStep;
            transmittance[i] = 1.0f - 0.01f * static_cast<float>(i % 7);
            float sx, sy;
            tapScale(f, zEye[i], sx, sy);
            for (int j = 0; j < kOcclusionTaps; ++j)
                ASSERT_LT(std::max(std::fabs(sx * f.tapX[j]), std::fabs(sy * f.tapY[j])), reach);
        }
        for (int g = 0; g < count; g += 8) {
            int inGroup = 0;
            for (int i = g; i < g + 8; ++i) {
                float sx, sy;
                tapScale(f, zEye[i], sx, sy);
                inGroup += stencilApplies(f, sx, sy);
            }
            stencilLanes += inGroup;
            mixedGroups += inGroup > 0 && inGroup < 8;
        }
        ASSERT_GT(stencilLanes, 8);
        ASSERT_LT(stencilLanes, count - 8);
        ASSERT_GE(mixedGroups, 1);
        const cpu::TiltedTapPieces pieces = cpu::tiltedTapPieces(f, static_cast<int>(reach));
        for (int stencil : {kind, 0})
            for (const cpu::TiltedTapPieces* tapPieces :
                 {&pieces, (const cpu::TiltedTapPieces*)0}) {
                f.occlusionStencil = stencil;
                cpu::PixelRange written;
                EXPECT_TRUE(vectorRowIsScalar(row, f, z0, zs, zEye, zStep, transmittance, tapPieces,
                                              written))
                    << "stencil " << stencil;
                EXPECT_EQ(written.from, x0) << "stencil " << stencil;
                EXPECT_EQ(written.to, x0 + count - 1) << "stencil " << stencil;
            }
    }
}

// A tilted light's taps on a row as the renderer sees it: depths that change by a fraction of a
// percent from pixel to pixel, so that most groups of 8 lie in one of the frame's pieces
// (TiltedTapPieces) and take its floors, and a few straddle a boundary. The vector row gives the
// scalar code's bits either way, and with the pieces or without them.
TEST(OcclusionStencil, TiltedVectorRowInPiecesIsBitIdenticalToScalar) {
    if (!cpu::haveAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
    VectorRow row;
    const int count = row.count, width = row.width;
    FrameConstants& f = row.f;
    const float zStep = 37.0f;
    int groupsInOnePiece = 0, groupsAcross = 0;
    for (const glm::vec3& light : kTiltedLights)
        for (float radius : {0.3f, 0.9f}) {
            tiltedOcclusionTapOffsets(radius, 0.2f, light, f.tapX, f.tapY);
            shiftedStencilSums(f);
            f.occlusionStencil = 2;
            float sx1, sy1;
            tapScale(f, -1.0f, sx1, sy1);
            float tapAtOne = 0.0f;
            for (int j = 0; j < kOcclusionTaps; ++j)
                tapAtOne =
                    std::max({tapAtOne, std::fabs(sx1 * f.tapX[j]), std::fabs(sy1 * f.tapY[j])});
            const cpu::TiltedTapPieces pieces = cpu::tiltedTapPieces(f, 7);
            // The largest tap from 1.1 to 6.6 pixels over 12 rows, 0.05 % more per pixel.
            for (int sweep = 0; sweep < 12; ++sweep) {
                std::vector<float> zEye(count), z0(count), zs(count, -0.001f),
                    transmittance(count, 0.9f), next(width, -1.0f);
                for (int i = 0; i < count; ++i) {
                    const float largest =
                        1.1f * std::pow(6.0f, sweep / 11.0f) * (1.0f + 0.0005f * i);
                    zEye[i] = -tapAtOne / largest;
                    z0[i] = zEye[i] - zs[i] * zStep;
                    zEye[i] = z0[i] + zs[i] * zStep;  // as the renderer computes it
                }
                for (int g = 0; g < count; g += 8) {
                    float lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
                    for (int i = g; i < g + 8; ++i) {
                        float sx, sy;
                        tapScale(f, zEye[i], sx, sy);
                        lo[0] = std::min(lo[0], sx), hi[0] = std::max(hi[0], sx);
                        lo[1] = std::min(lo[1], sy), hi[1] = std::max(hi[1], sy);
                    }
                    const bool inOne = pieces.x.find(lo[0], hi[0], -1) >= 0 &&
                                       pieces.y.find(lo[1], hi[1], -1) >= 0;
                    groupsInOnePiece += inOne;
                    groupsAcross += !inOne;
                }
                for (const cpu::TiltedTapPieces* tapPieces :
                     {&pieces, (const cpu::TiltedTapPieces*)0}) {
                    cpu::PixelRange written;
                    EXPECT_TRUE(vectorRowIsScalar(row, f, z0, zs, zEye, zStep, transmittance,
                                                  tapPieces, written))
                        << "sweep " << sweep;
                }
            }
        }
    EXPECT_GT(groupsInOnePiece, 5 * groupsAcross);
    EXPECT_GT(groupsAcross, 0);
}

// The pieces hold exactly the floors the scalar code computes, at and next to every boundary
// (the floats at which some tap's floor changes) and at random scales in between.
TEST(OcclusionStencil, TapPiecesHoldTheScalarFloors) {
    FrameConstants f{};
    f.width = 37;
    int boundaries = 0;
    for (const glm::vec3& light : kTiltedLights)
        for (float radius : {0.3f, 0.9f}) {
            tiltedOcclusionTapOffsets(radius, 0.6f, light, f.tapX, f.tapY);
            const cpu::TiltedTapPieces pieces = cpu::tiltedTapPieces(f, 5);
            for (int axis = 0; axis < 2; ++axis) {
                const cpu::TapPieces& p = axis == 0 ? pieces.x : pieces.y;
                const float* taps = axis == 0 ? f.tapX : f.tapY;
                const std::ptrdiff_t unit = axis == 0 ? 1 : f.width;  // across, or rows down
                ASSERT_GE(p.start.size(), 2u);
                ASSERT_EQ(p.floors.size(), 8 * (p.start.size() - 1));
                auto check = [&](float s) {
                    const int i = p.find(s, s, -1);
                    if (i < 0) {
                        ASSERT_TRUE(s < p.start.front() || s >= p.start.back()) << s;
                        return;
                    }
                    for (int j = 0; j < kOcclusionTaps; ++j) {
                        ASSERT_EQ(p.floors[8 * i + j], std::floor(s * taps[j]))
                            << "s " << s << " tap " << j;
                        ASSERT_EQ(p.offsets[8 * i + j],
                                  static_cast<std::ptrdiff_t>(std::floor(s * taps[j])) * unit);
                    }
                };
                for (float b : p.start) {
                    ++boundaries;
                    float s = b;
                    for (int u = 0; u < 3; ++u) s = std::nextafter(s, -INFINITY);
                    for (int u = 0; u < 7; ++u, s = std::nextafter(s, INFINITY)) check(s);
                }
                uint32_t state = 7u;
                for (int k = 0; k < 20000; ++k) {
                    state = state * 1664525u + 1013904223u;
                    const float u = static_cast<float>(state >> 8) / static_cast<float>(1u << 24);
                    check(p.start.front() + u * (p.start.back() - p.start.front()));
                }
                // Every taps' reach up to 5 pixels is covered, on both signs of the scale.
                float largest = 0.0f;
                for (int j = 0; j < kOcclusionTaps; ++j)
                    largest = std::max(largest, std::fabs(taps[j]));
                EXPECT_LE(p.start.front() * largest, -5.0f);
                EXPECT_GE(p.start.back() * largest, 5.0f);
                // A range across a boundary is in no piece.
                EXPECT_EQ(p.find(std::nextafter(p.start[1], -INFINITY), p.start[1], -1), -1);
            }
        }
    EXPECT_GT(boundaries, 100);
}

// UpdateExtents: a group outside the input extent whose transmittance is 1 in every lane is
// written as ones without being computed (so a buffer that is not 1 there shows which groups
// were left out), every other group is computed, and `written` is the extent of the entries
// other than 1 that were computed.
TEST(OcclusionStencil, VectorRowLeavesOutTheGroupsOutsideTheExtents) {
    if (!cpu::haveAvx2()) GTEST_SKIP() << "no AVX2 on this CPU";
    const VectorRow row;
    const int x0 = row.x0, count = row.count, y = row.y, width = row.width;
    const FrameConstants& f = row.f;
    const std::vector<float>& buffer = row.buffer;
    const float zStep = 37.0f;
    std::vector<float> z0(count, -40.0f), zs(count, -0.01f), transmittance(count, 1.0f);
    transmittance[44] = 0.5f;  // the group of pixels 48 … 55: computed although outside
    const cpu::PixelRange inputs{x0 + 16, x0 + 23};  // pixels 24 … 31: the group 24 … 31
    std::vector<float> next(width, -1.0f);
    cpu::PixelRange written;
    cpu::interiorOcclusionRowAvx2(f, buffer.data(), next.data(), y, x0, count, z0.data(), zs.data(),
                                  zStep, transmittance.data(), {inputs, &written}, nullptr);
    for (int i = 0; i < count; ++i) {
        const int x = x0 + i;
        const bool computed = (x >= 24 && x <= 31) || (x >= 48 && x <= 55);
        const float expected =
            computed ? interiorOcclusionUpdate(f, ImageBuffer{buffer.data(), width}, x, y,
                                               z0[i] + zs[i] * zStep, transmittance[i])
                     : 1.0f;
        ASSERT_EQ(next[x], expected) << "pixel " << x;
        if (computed) {
            ASSERT_NE(expected, 1.0f) << "pixel " << x;  // told apart from a skip
        }
    }
    EXPECT_EQ(written.from, 24);
    EXPECT_EQ(written.to, 55);
    // An input extent that touches a group by one pixel at either end computes it.
    for (const cpu::PixelRange touching : {cpu::PixelRange{31, 40}, cpu::PixelRange{10, 24}}) {
        std::fill(transmittance.begin(), transmittance.end(), 1.0f);
        std::fill(next.begin(), next.end(), -1.0f);
        written = {};
        cpu::interiorOcclusionRowAvx2(f, buffer.data(), next.data(), y, x0, count, z0.data(),
                                      zs.data(), zStep, transmittance.data(), {touching, &written},
                                      nullptr);
        EXPECT_EQ(written.from, touching.from == 31 ? 24 : 8);
        EXPECT_EQ(written.to, touching.from == 31 ? 47 : 31);
    }
}

TEST(OcclusionStencil, RendersAsTheEightTapsUpToRounding) {
    Fixture fx;
    CpuRenderer renderer(2);
    int stencilViews = 0, tiltedStencilViews = 0;
    for (auto [az, el, ortho, interval, tilted] : {std::tuple{30.f, 20.f, false, 1, false},
                                                   {140.f, -30.f, false, 2, false},
                                                   {60.f, 50.f, true, 1, false},
                                                   {30.f, 20.f, false, 1, true},
                                                   {60.f, 50.f, true, 1, true}}) {
        fx.view(az, el, ortho);
        fx.scene.params.occlusionInterval = interval;
        fx.scene.params.light = tilted ? kTiltedLights[0] : glm::vec3(0.0f, 0.0f, 1.0f);
        Image withStencil, withTaps;
        withStencil.resize(61, 47);
        withTaps.resize(61, 47);
        renderer.setOcclusionStencil(true);
        const RenderStats stats = renderer.render(fx.scene, withStencil);
        renderer.setOcclusionStencil(false);
        renderer.render(fx.scene, withTaps);
        // Each update differs by at most 2 · 1.5e-6 (both are within 1.5e-6 of the exact mean,
        // above); the update is a mean times a transmittance ≤ 1, so a difference carries on
        // undiminished at worst and adds up over the intervals; a pixel's colour is a convex
        // combination of V-weighted samples.
        const double bound = 3e-6 * stats.intervals;
        double largest = 0.0;
        for (std::size_t i = 0; i < withStencil.pixels.size(); ++i)
            for (int c = 0; c < 4; ++c)
                largest = std::max<double>(
                    largest, std::fabs(withStencil.pixels[i][c] - withTaps.pixels[i][c]));
        EXPECT_LE(largest, bound) << "az " << az;
        stencilViews += largest > 0.0;  // the stencil did run (rounding differs somewhere)
        tiltedStencilViews += tilted && largest > 0.0;
    }
    EXPECT_GE(stencilViews, 2);
    EXPECT_GE(tiltedStencilViews, 1);
    renderer.setOcclusionStencil(true);
}

// The run of transparent entry pairs that lets the vector march skip the table: the longest run
// of ti with entries ti and ti + 1 both of opacity 0, none where no two neighbours are clear.
TEST(TransparentPairs, AreTheLongestRunOfClearNeighbours) {
    auto run = [](std::vector<int> clearEntries, int count) {
        std::vector<float> rgba(static_cast<std::size_t>(count) * 4, 0.5f);
        for (int e : clearEntries) rgba[static_cast<std::size_t>(e) * 4 + 3] = 0.0f;
        cpu::TableAccess table{rgba.data(), count, 1.0f, 0.0f};
        cpu::transparentPairs(table);
        return std::pair{table.clearFrom, table.clearTo};
    };
    EXPECT_EQ(run({3, 4, 5, 6, 7, 10, 11}, 16), std::pair(3, 6));
    EXPECT_EQ(run({0, 1, 2, 9, 10, 11, 12, 13, 14, 15}, 16), std::pair(9, 14));  // up to count − 2
    EXPECT_GT(run({}, 16).first, run({}, 16).second);
    EXPECT_GT(run({2, 4, 6, 8}, 16).first, run({2, 4, 6, 8}, 16).second);  // no clear neighbours
    EXPECT_EQ(run({5, 6}, 16), std::pair(5, 5));
}

// The blocks of the blocked copy in which every sample reads a transparent pair: a block's
// voxels (its far faces included, shared with the next block) must all map inside the run, one
// entry clear of either end; a NaN leaves its block out.
TEST(ClearBlocks, AreTheBlocksWhoseSamplesAllReadTheTransparentRun) {
    std::vector<float> rgba(256 * 4, 0.5f);
    for (int e = 100; e <= 160; ++e) rgba[static_cast<std::size_t>(e) * 4 + 3] = 0.0f;
    cpu::TableAccess table{rgba.data(), 256, 255.0f, 0.0f};
    cpu::transparentPairs(table);
    ASSERT_EQ(std::pair(table.clearFrom, table.clearTo), std::pair(100, 159));
    const int nx = 24, ny = 8, nz = 8;  // three blocks along x: cells 0–7, 8–15, 16–22
    auto flags = [&](auto voxels) {
        const cpu::BlockedVolume blocked = cpu::blockVolume(voxels.data(), nx, ny, nz, 2);
        std::vector<uint8_t> clear;
        cpu::clearBlocks(blocked, table, clear);
        return clear;
    };
    std::vector<uint8_t> bytes(static_cast<std::size_t>(nx) * ny * nz, 128);
    EXPECT_EQ(flags(bytes), (std::vector<uint8_t>{1, 1, 1}));
    bytes[16] = 200;  // x = 16: the far face of the second block, the first voxel of the third
    EXPECT_EQ(flags(bytes), (std::vector<uint8_t>{1, 0, 0}));
    bytes[16] = 100;  // pair 100 lies in the run, but without a margin of one entry
    EXPECT_EQ(flags(bytes), (std::vector<uint8_t>{1, 0, 0}));
    bytes[16] = 101;
    EXPECT_EQ(flags(bytes), (std::vector<uint8_t>{1, 1, 1}));
    bytes[16] = 159;  // and at the other end
    EXPECT_EQ(flags(bytes), (std::vector<uint8_t>{1, 0, 0}));
    bytes[16] = 158;
    EXPECT_EQ(flags(bytes), (std::vector<uint8_t>{1, 1, 1}));
    std::vector<float> floats(bytes.size(), 128.0f / 255.0f);
    floats[3] = std::nanf("");
    EXPECT_EQ(flags(floats), (std::vector<uint8_t>{0, 1, 1}));
}
