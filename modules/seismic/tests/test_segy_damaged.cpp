// Hand-damaged SEG-Y: every case gives a penumbra::Error naming the file and the problem, never a
// crash (the asan preset runs these too).
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <random>

#include "SegyTestFiles.h"
#include "TestSupport.h"
#include "penumbra/core/Error.h"
#include "penumbra/seismic/Import.h"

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
    // The field is unsigned: 65535 means 65535 samples (segyio returns −1), which this file
    // cannot hold.
    const auto file = dir / "samples65535.sgy";
    std::filesystem::copy_file(good, file);
    test::patchBinaryField(file, SEGY_BIN_SAMPLES, 65535);
    expectError(file, "65535 samples per trace");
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
    // Issue "Daily-use defects" 3.9: every trace in one bin is a gather, not a 2D line.
    const auto gather = dir / "gather.sgy";
    std::filesystem::copy_file(good, gather);
    test::patchTraceHeaders(gather, SegyEndianness::Big, [](int, char* h) {
        segy_set_field(h, SEGY_TR_INLINE, 7);
        segy_set_field(h, SEGY_TR_CROSSLINE, 9);
    });
    expectError(gather, "lie in one bin (inline 7, crossline 9): this is a prestack gather");
}

namespace {

// A 3 × 3 survey with `samples` samples per trace, amplitude = sample index + trace number / 10,
// so that every value says where it came from.
std::filesystem::path longTraceFile(const std::filesystem::path& dir, int samples,
                                    SegyEndianness endianness = SegyEndianness::Big) {
    Survey survey = test::smallSurvey().survey;
    survey.inlines = {10, 12, 1};
    survey.crosslines = {20, 22, 1};
    survey.z.count = samples;
    Volume volume = Volume::allocate({3, 3, samples}, VoxelType::Float32);
    for (int64_t il = 0; il < 3; ++il)
        for (int64_t xl = 0; xl < 3; ++xl)
            for (int64_t k = 0; k < samples; ++k)
                volume.mutableF32()[volume.index(il, xl, k)] = float(k) + float(il * 3 + xl) / 10;
    const auto file = dir / ("samples" + std::to_string(samples) + ".sgy");
    SegyWriteOptions options;
    options.endianness = endianness;
    writeSegy(file, volume, survey, options);
    return file;
}

// Writes 4 raw bytes at a 1-based SEG-Y byte position: rev 2's extended sample count has no
// segyio field, so a test sets it the way a rev 2 writer would.
void patchRawWord(const std::filesystem::path& file, int byte, uint32_t value,
                  SegyEndianness endianness) {
    unsigned char word[4];
    for (int i = 0; i < 4; ++i) {
        const int shift = endianness == SegyEndianness::Big ? 24 - 8 * i : 8 * i;
        word[i] = static_cast<unsigned char>(value >> shift);
    }
    std::fstream out(file, std::ios::in | std::ios::out | std::ios::binary);
    out.seekp(byte - 1);
    out.write(reinterpret_cast<const char*>(word), 4);
}

}  // namespace

// Sample counts of 32768–65535 are valid: the 2-byte field is unsigned (they were refused as
// "zero samples per trace").
TEST(DamagedSegy, SampleCountsAbove32767AreUnsigned) {
    const auto dir = test::scratchDir();
    for (int samples : {40000, 60000}) {
        const auto file = longTraceFile(dir, samples);
        const SegyInfo info = scanSegy(file);
        EXPECT_EQ(info.samples, samples);
        const Volume v = readSegyVolume(info);
        EXPECT_FLOAT_EQ(v.amplitude(2, 1, samples - 1), float(samples - 1) + 0.7f);
    }
}

// Rev 2: a non-zero extended count (bytes 3269–3272) overrides bytes 3221–3222, in either byte
// order; in a rev 1 file those bytes are unassigned and ignored.
TEST(DamagedSegy, RevisionTwoExtendedSampleCount) {
    const auto dir = test::scratchDir();
    for (const auto endianness : {SegyEndianness::Big, SegyEndianness::Little}) {
        const auto file = longTraceFile(dir, 100, endianness);
        const auto rev2 = dir / (std::string("rev2-") + toString(endianness) + ".sgy");
        std::filesystem::copy_file(file, rev2);
        test::patchTraceHeaders(rev2, endianness,
                                [](int, char* h) { segy_set_field(h, SEGY_TR_SAMPLE_COUNT, 0); });
        segy_file* fp = segy_open(rev2.c_str(), "r+b");
        ASSERT_TRUE(fp);
        segy_set_format(fp, endianness == SegyEndianness::Little ? SEGY_LSB : SEGY_MSB);
        char binary[SEGY_BINARY_HEADER_SIZE];
        segy_binheader(fp, binary);
        segy_set_bfield(binary, SEGY_BIN_SAMPLES, 0);
        segy_set_bfield(binary, SEGY_BIN_SEGY_REVISION, 0x0200);
        segy_write_binheader(fp, binary);
        segy_close(fp);
        patchRawWord(rev2, 3269, 100, endianness);
        EXPECT_EQ(scanSegy(rev2).samples, 100) << rev2;

        const auto rev1 = dir / (std::string("rev1-") + toString(endianness) + ".sgy");
        std::filesystem::copy_file(file, rev1);
        patchRawWord(rev1, 3269, 12345, endianness);
        EXPECT_EQ(scanSegy(rev1).samples, 100) << rev1;
    }
}

// More traces than an int counts: segyio's segy_traces asserts (SIGABRT in Debian's build), so the
// size is checked first. The file is sparse: 1.2 TB of holes.
TEST(DamagedSegy, MoreTracesThanSegyioCountsIsAnError) {
    const auto dir = test::scratchDir();
    const auto file = dir / "huge.sgy";
    std::filesystem::copy_file(goodFile(dir), file);
    const std::uintmax_t traceBytes = 240 + 4 * 40;
    std::filesystem::resize_file(file, 3600 + traceBytes * 3'000'000'000ull);
    expectError(file, "more than the 2147483647");
}

// A FIFO would block open() forever; a folder is no file. Both are refused before segyio opens
// them. (alarm: a hang fails the test instead of stalling the suite.)
TEST(DamagedSegy, FifosAndFoldersAreRefusedWithoutBlocking) {
    const auto dir = test::scratchDir();
    const auto fifo = dir / "pipe.sgy";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
    ::alarm(20);
    expectError(fifo, "is a FIFO (named pipe), not a regular file");
    expectError(dir, "is a folder, not a file");
    ::alarm(0);
}

// CDP X/Y that are all the same point, or all on one line, cannot georeference the survey: the
// scan says why and falls back on line-number geometry, so that the import opens.
TEST(DamagedSegy, DegenerateCoordinatesGiveLineNumberGeometry) {
    const auto dir = test::scratchDir();
    const auto good = goodFile(dir);
    struct Case {
        const char* name;
        std::function<std::pair<int, int>(int il, int xl)> xy;
        const char* problem;
    };
    for (const Case& c : {Case{"same",
                               [](int, int) {
                                   return std::pair{61000000, 69300000};
                               },
                               "every trace has the same CDP X/Y"},
                          Case{"line",
                               [](int il, int xl) {
                                   return std::pair{1000 * (il + xl), 500 * (il + xl)};
                               },
                               "lie on one line"},
                          // Issue "Daily-use defects" 3.8: random coordinates (fit RMS of
                          // 88 km) imported georeferenced, with no note.
                          Case{"random",
                               [](int il, int xl) {
                                   const uint32_t h = uint32_t(il) * 2654435761u ^
                                                      uint32_t(xl) * 40503u * 2246822519u;
                                   return std::pair{int(h % 90000000u), int((h >> 7) % 90000000u)};
                               },
                               "do not fit a regular grid"}}) {
        const auto file = dir / (std::string(c.name) + ".sgy");
        std::filesystem::copy_file(good, file);
        test::patchTraceHeaders(file, SegyEndianness::Big, [&](int, char* h) {
            int il = 0, xl = 0;
            segy_get_field(h, SEGY_TR_INLINE, &il);
            segy_get_field(h, SEGY_TR_CROSSLINE, &xl);
            const auto [x, y] = c.xy(il, xl);
            segy_set_field(h, SEGY_TR_CDP_X, x);
            segy_set_field(h, SEGY_TR_CDP_Y, y);
        });
        const SegyInfo info = scanSegy(file);
        EXPECT_FALSE(info.hasCoordinates) << c.name;
        EXPECT_NE(info.coordinateProblem.find(c.problem), std::string::npos)
            << info.coordinateProblem;
        // Line-number geometry: X = crossline, Y = inline.
        const XY corner =
            info.survey.transform.toXY(info.survey.inlines.first, info.survey.crosslines.first);
        EXPECT_DOUBLE_EQ(corner.x, info.survey.crosslines.first);
        EXPECT_DOUBLE_EQ(corner.y, info.survey.inlines.first);
        ImportOptions options;
        options.epsg = 23031;
        const ImportResult imported =
            importSegy(file, dir / (std::string(c.name) + "-ds"), options);
        EXPECT_TRUE(imported.crsDropped);
        const Dataset d = openDataset(dir / (std::string(c.name) + "-ds"));
        EXPECT_FALSE(d.survey.epsg.has_value());
        EXPECT_EQ(d.volume.shape().inlines, info.survey.inlines.count());
    }
}

// Coordinates a few centimetres off the grid (rounding, survey noise) still georeference it: the
// misfit limit is half a bin.
TEST(DamagedSegy, CoordinatesWithSmallNoiseStillGeoreference) {
    const auto dir = test::scratchDir();
    const auto file = dir / "noisy.sgy";
    std::filesystem::copy_file(goodFile(dir), file);
    test::patchTraceHeaders(file, SegyEndianness::Big, [&](int trace, char* h) {
        int x = 0, y = 0;
        segy_get_field(h, SEGY_TR_CDP_X, &x);
        segy_get_field(h, SEGY_TR_CDP_Y, &y);
        segy_set_field(h, SEGY_TR_CDP_X, x + (trace % 7) * 30 - 90);  // ±0.9 m (centimetres)
        segy_set_field(h, SEGY_TR_CDP_Y, y - (trace % 5) * 40 + 80);
    });
    const SegyInfo info = scanSegy(file);
    EXPECT_TRUE(info.hasCoordinates) << info.coordinateProblem;
    EXPECT_GT(info.fit.rmsResidual, 0.1);
}

// A file whose traces are truncated still shows its headers (an import dialog shows them with
// the scan's error); one too small for them, or not a file, gets the scan's own messages.
TEST(DamagedSegy, HeadersReadWhereTheTracesAreDamaged) {
    const auto dir = test::scratchDir();
    const auto good = goodFile(dir);
    const auto file = dir / "cut.sgy";
    std::filesystem::copy_file(good, file);
    std::filesystem::resize_file(file, std::filesystem::file_size(good) - 37);
    expectError(file, "truncated");
    const SegyHeaders headers = readSegyHeaders(file);
    EXPECT_EQ(headers.textHeader, scanSegy(good).textHeader);
    EXPECT_EQ(headers.binaryHeader, scanSegy(good).binaryHeader);
    EXPECT_EQ(headers.endianness, SegyEndianness::Big);
    std::filesystem::resize_file(file, 3599);
    for (const auto& [bad, fragment] :
         {std::pair{file, "too small to be SEG-Y"}, std::pair{dir, "is a folder, not a file"},
          std::pair{dir / "absent.sgy", "not found"}}) {
        try {
            readSegyHeaders(bad);
            ADD_FAILURE() << bad;
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(bad.string(), 0), 0u) << e.what();
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    }
}
