// Hand-damaged SEG-Y: every case gives a penumbra::Error naming the file and the problem, never a
// crash (the asan preset runs these too).
#include <gtest/gtest.h>

#include <fstream>
#include <random>

#include "SegyTestFiles.h"
#include "TestSupport.h"
#include "penumbra/core/Error.h"

using namespace penumbra;

namespace {

std::filesystem::path goodFile(const std::filesystem::path& dir) {
    const auto survey = test::smallSurvey();
    const auto file = dir / "good.sgy";
    writeSegy(file, survey.volume, survey.survey);
    return file;
}

void expectError(const std::filesystem::path& file, const std::string& fragment,
                 const SegyReadOptions& options = {}) {
    try {
        const SegyInfo info = scanSegy(file, options, true);
        readSegyVolume(info, options);
        FAIL() << file << ": expected an error mentioning '" << fragment << "'";
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_EQ(message.rfind(file.string(), 0), 0u)
            << "message must start with the file name: " << message;
        EXPECT_NE(message.find(fragment), std::string::npos) << message;
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
}

}  // namespace

TEST(DamagedSegy, TruncatedAtSeveralOffsets) {
    const auto dir = test::scratchDir();
    const auto good = goodFile(dir);
    const auto size = std::filesystem::file_size(good);
    const int traceBytes = 240 + 4 * 40;
    struct Cut {
        std::uintmax_t keep;
        const char* fragment;
    };
    for (const Cut cut : {Cut{0, "too small"}, Cut{100, "too small"}, Cut{3599, "too small"},
                          Cut{3600, "no traces"}, Cut{3600 + 240 + 17, "more than the file holds"},
                          Cut{size - 1, "truncated"}, Cut{size - traceBytes / 2, "truncated"}}) {
        const auto file = dir / ("cut" + std::to_string(cut.keep) + ".sgy");
        std::filesystem::copy_file(good, file);
        std::filesystem::resize_file(file, cut.keep);
        expectError(file, cut.fragment);
    }
    // Cut at a trace boundary: the file is consistent, but the grid lacks its last trace.
    const auto file = dir / "lasttrace.sgy";
    std::filesystem::copy_file(good, file);
    std::filesystem::resize_file(file, size - traceBytes);
    expectError(file, "irregular geometry: 1 of");
    SegyReadOptions fill;
    fill.fillMissingTraces = true;
    const SegyInfo info = scanSegy(file, fill);
    EXPECT_EQ(info.missingTraces, 1);
    const Volume v = readSegyVolume(info, fill);
    EXPECT_EQ(v.amplitude(v.shape().inlines - 1, v.shape().crosslines - 1, 10), 0.0f);
}

TEST(DamagedSegy, WrongFormatCodes) {
    const auto dir = test::scratchDir();
    const auto good = goodFile(dir);
    for (int code : {0, 4, 6, 7, 9, 16, 255, -3}) {
        const auto file = dir / ("format" + std::to_string(code) + ".sgy");
        std::filesystem::copy_file(good, file);
        test::patchBinaryField(file, SEGY_BIN_FORMAT, code);
        expectError(file, "unsupported sample format code");
    }
}

TEST(DamagedSegy, ZeroAndAbsurdSampleCounts) {
    const auto dir = test::scratchDir();
    const auto good = goodFile(dir);
    const auto zero = dir / "zero.sgy";
    std::filesystem::copy_file(good, zero);
    test::patchBinaryField(zero, SEGY_BIN_SAMPLES, 0);
    test::patchTraceHeaders(zero, SegyEndianness::Big,
                            [](int, char* h) { segy_set_field(h, SEGY_TR_SAMPLE_COUNT, 0); });
    expectError(zero, "zero samples per trace");
    for (int samples : {41, 39, 30000}) {
        const auto file = dir / ("samples" + std::to_string(samples) + ".sgy");
        std::filesystem::copy_file(good, file);
        test::patchBinaryField(file, SEGY_BIN_SAMPLES, samples);
        expectError(file, samples > 1000 ? "more than the file holds" : "whole number of");
    }
    // 65535 reads back as −1 from the 2-byte field: unusable, so the first trace header's count
    // (bytes 115–116) is taken instead, and the file imports correctly.
    const auto file = dir / "samples65535.sgy";
    std::filesystem::copy_file(good, file);
    test::patchBinaryField(file, SEGY_BIN_SAMPLES, 65535);
    EXPECT_EQ(scanSegy(file).samples, 40);
}

TEST(DamagedSegy, GarbageBytes) {
    const auto dir = test::scratchDir();
    std::mt19937 rng(42);
    for (std::size_t size : {std::size_t{3600}, std::size_t{5000}, std::size_t{64 * 1024}}) {
        const auto file = dir / ("garbage" + std::to_string(size) + ".sgy");
        std::ofstream out(file, std::ios::binary);
        for (std::size_t i = 0; i < size; ++i) out.put(static_cast<char>(rng() & 0xff));
        out.close();
        try {
            scanSegy(file, {}, true);
            FAIL() << "garbage accepted";
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(file.string(), 0), 0u) << e.what();
        }
    }
    expectError(dir / "missing.sgy", "file not found");
}

TEST(DamagedSegy, PrestackAndTwoDimensionalAreRefused) {
    const auto dir = test::scratchDir();
    const auto good = goodFile(dir);
    const auto prestack = dir / "prestack.sgy";
    std::filesystem::copy_file(good, prestack);
    // Every pair of traces shares one bin, as two offsets would.
    test::patchTraceHeaders(prestack, SegyEndianness::Big, [](int t, char* h) {
        int xl = 0;
        segy_get_field(h, SEGY_TR_CROSSLINE, &xl);
        if (t % 2 == 1) segy_set_field(h, SEGY_TR_CROSSLINE, xl - 1);
    });
    expectError(prestack, "prestack");
    const auto line = dir / "line.sgy";
    std::filesystem::copy_file(good, line);
    test::patchTraceHeaders(line, SegyEndianness::Big,
                            [](int, char* h) { segy_set_field(h, SEGY_TR_INLINE, 7); });
    expectError(line, "2D line");
}
