// A scan's heap does not grow with the trace count: survey-info on 10⁸ traces took 4.4 GB when
// the scan kept every trace header and control point (about 44 bytes a trace). Its own binary,
// because it counts every allocation of the process.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "SegyTestFiles.h"
#include "TestSupport.h"
#include "penumbra/seismic/Segy.h"

namespace {
std::atomic<std::size_t> liveBytes{0}, peakBytes{0};
}  // namespace

// Every allocation carries its size in front, so that delete can subtract it.
void* operator new(std::size_t size) {
    auto* block = static_cast<std::size_t*>(std::malloc(size + sizeof(std::max_align_t)));
    if (!block) throw std::bad_alloc();
    *block = size;
    const std::size_t now = liveBytes += size;
    std::size_t peak = peakBytes.load();
    while (now > peak && !peakBytes.compare_exchange_weak(peak, now)) {
    }
    return reinterpret_cast<char*>(block) + sizeof(std::max_align_t);
}
void operator delete(void* p) noexcept {
    if (!p) return;
    auto* block = reinterpret_cast<std::size_t*>(static_cast<char*>(p) - sizeof(std::max_align_t));
    liveBytes -= *block;
    std::free(block);
}
void operator delete(void* p, std::size_t) noexcept {
    operator delete(p);
}

using namespace penumbra;

TEST(SegyScan, HeapStaysFarBelowABytePerTrace) {
    // 640 × 320 traces of 4 samples (53 MB): big enough that a few bytes kept per trace show.
    Survey survey = test::smallSurvey().survey;
    survey.inlines = {1001, 1640, 1};
    survey.crosslines = {2001, 2320, 1};
    survey.z.count = 4;
    const VolumeShape shape{survey.inlines.count(), survey.crosslines.count(), 4};
    const auto file = test::scratchDir() / "many-traces.sgy";
    writeSegy(
        file, shape,
        [](int64_t il, int64_t xl, float* out) {
            for (int k = 0; k < 4; ++k) out[k] = float(il - xl + k);
        },
        survey);
    const int64_t traces = shape.inlines * shape.crosslines;

    peakBytes = liveBytes.load();
    const std::size_t before = liveBytes;
    const SegyInfo info = scanSegy(file);
    const std::size_t peak = peakBytes - before;
    EXPECT_EQ(info.traceCount, traces);
    EXPECT_EQ(info.survey.inlines, survey.inlines);
    EXPECT_EQ(info.survey.crosslines, survey.crosslines);
    EXPECT_TRUE(info.hasCoordinates);
    EXPECT_LT(info.fit.rmsResidual, 0.01);  // CDP X/Y are stored in centimetres
    // One bit a bin (25.6 kB here) and the headers' fixed buffers; a scan that kept even one
    // 32-bit value a trace would take 819 kB.
    EXPECT_LT(peak, traces / 4) << peak << " bytes of heap for " << traces << " traces";
    std::filesystem::remove(file);
}
