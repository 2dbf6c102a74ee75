// SEG-Y written in every supported format, byte order and sorting (and with decreasing line
// numbers and non-standard header bytes) imports back to the volume that was written.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <tuple>

#include "SegyTestFiles.h"
#include "TestSupport.h"
#include "penumbra/core/Error.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/seismic/Import.h"

using namespace penumbra;

namespace {

// Largest error the format allows: exact for IEEE, 2⁻²⁰ relative for IBM (24-bit hexadecimal
// mantissa: up to 3 leading zero bits), half a quantum for the integers.
double tolerance(SegySampleFormat format, double value, double gain) {
    switch (format) {
        case SegySampleFormat::IeeeFloat:
            return 0.0;
        case SegySampleFormat::IbmFloat:
            return std::abs(value) * std::ldexp(1.0, -20) + 1e-30;
        // Half a quantum, plus float32's own rounding of the stored integer and of the division
        // by the gain (int32 codes near 2³¹ keep only 24 bits in a float).
        default:
            return 0.5 / gain + std::abs(value) * std::ldexp(1.0, -22) + 1e-12;
    }
}

void expectSameVolume(const Volume& original, const Volume& imported, SegySampleFormat format,
                      double gain, const std::string& label) {
    ASSERT_EQ(imported.shape(), original.shape()) << label;
    double worst = 0.0;
    for (int64_t il = 0; il < original.shape().inlines; ++il)
        for (int64_t xl = 0; xl < original.shape().crosslines; ++xl)
            for (int64_t z = 0; z < original.shape().samples; ++z) {
                const double a = original.amplitude(il, xl, z), b = imported.amplitude(il, xl, z);
                ASSERT_LE(std::abs(a - b), tolerance(format, a, gain))
                    << label << " at " << il << "," << xl << "," << z;
                worst = std::max(worst, std::abs(a - b));
            }
    if (format == SegySampleFormat::IeeeFloat) {
        EXPECT_EQ(worst, 0.0) << label;
    }
}

}  // namespace

class SegyRoundTrip
    : public ::testing::TestWithParam<std::tuple<SegySampleFormat, SegyEndianness, SegySorting>> {};

TEST_P(SegyRoundTrip, ImportEqualsGenerated) {
    const auto [format, endianness, sorting] = GetParam();
    const auto survey = test::smallSurvey();
    const auto dir = test::scratchDir();
    const auto file = dir / "synthetic.sgy";
    SegyWriteOptions write;
    write.format = format;
    write.endianness = endianness;
    write.sorting = sorting;
    const double gain = writeSegy(file, survey.volume, survey.survey, write);
    const std::string label =
        describe(format) + " " + toString(endianness) + " " + toString(sorting);

    const SegyInfo info = scanSegy(file);
    EXPECT_EQ(info.format, format) << label;
    EXPECT_EQ(info.endianness, endianness) << label;
    EXPECT_EQ(info.sorting, sorting) << label;
    EXPECT_EQ(info.survey.inlines, survey.survey.inlines) << label;
    EXPECT_EQ(info.survey.crosslines, survey.survey.crosslines) << label;
    EXPECT_EQ(info.samples, survey.survey.z.count);
    EXPECT_EQ(info.sampleIntervalUs, 4000);
    // CDP X/Y were written in centimetres: the fitted transform is good to ~1 cm.
    EXPECT_LT(info.fit.rmsResidual, 0.01) << label;
    const XY corner = info.survey.transform.toXY(100, 300);
    EXPECT_NEAR(corner.x, 605835.47, 0.01);
    EXPECT_NEAR(corner.y, 6073556.40, 0.01);

    // Integers come back as stored codes: divide by the gain used.
    Volume imported = readSegyVolume(info);
    if (gain != 1.0)
        for (int64_t i = 0; i < imported.shape().voxelCount(); ++i)
            imported.mutableF32()[i] = static_cast<float>(imported.f32()[i] / gain);
    expectSameVolume(survey.volume, imported, format, gain, label);
}

INSTANTIATE_TEST_SUITE_P(
    EveryFormat, SegyRoundTrip,
    ::testing::Combine(::testing::Values(SegySampleFormat::IbmFloat, SegySampleFormat::Int32,
                                         SegySampleFormat::Int16, SegySampleFormat::IeeeFloat,
                                         SegySampleFormat::Int8),
                       ::testing::Values(SegyEndianness::Big, SegyEndianness::Little),
                       ::testing::Values(SegySorting::Inline, SegySorting::Crossline)),
    [](const auto& info) {
        return "format" + std::to_string(static_cast<int>(std::get<0>(info.param))) + "_" +
               toString(std::get<1>(info.param)) + "_" + toString(std::get<2>(info.param));
    });

TEST(Segy, DecreasingLineNumbersImportInIncreasingOrder) {
    const auto survey = test::smallSurvey();
    const auto file = test::scratchDir() / "decreasing.sgy";
    SegyWriteOptions write;
    write.decreasingInlines = true;
    write.decreasingCrosslines = true;
    write.sorting = SegySorting::Crossline;
    writeSegy(file, survey.volume, survey.survey, write);
    const SegyInfo info = scanSegy(file);
    EXPECT_TRUE(info.inlinesDecreasing);
    EXPECT_TRUE(info.crosslinesDecreasing);
    EXPECT_EQ(info.survey.inlines, survey.survey.inlines);
    expectSameVolume(survey.volume, readSegyVolume(info), SegySampleFormat::IeeeFloat, 1.0,
                     "decreasing");
}

TEST(Segy, NonStandardHeaderBytesAreConfigurable) {
    const auto survey = test::smallSurvey();
    const auto file = test::scratchDir() / "bytes.sgy";
    SegyWriteOptions write;
    write.headerBytes = {9, 21, 73, 77,
                         69};  // field record, CDP ensemble, source X/Y, elevation scalar
    writeSegy(file, survey.volume, survey.survey, write);
    // With the defaults, inline/crossline (189/193) are all zero: every trace in one bin, refused
    // as a gather, with a hint at the header bytes.
    try {
        scanSegy(file);
        FAIL() << "default header bytes should not find a 3D geometry";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("wrong inline/crossline header bytes 189/193"),
                  std::string::npos)
            << e.what();
    }
    SegyReadOptions read;
    read.headerBytes = write.headerBytes;
    const SegyInfo info = scanSegy(file, read);
    EXPECT_EQ(info.survey.inlines, survey.survey.inlines);
    EXPECT_EQ(info.survey.headerBytes, write.headerBytes);
    EXPECT_LT(info.fit.rmsResidual, 0.01);
    expectSameVolume(survey.volume, readSegyVolume(info, read), SegySampleFormat::IeeeFloat, 1.0,
                     "bytes");
    EXPECT_THROW(({
                     SegyReadOptions bad;
                     bad.headerBytes.inlineNumber = 190;  // not the start of a field
                     scanSegy(file, bad);
                 }),
                 Error);
}

TEST(Segy, CoordinateScalarRule) {
    // Negative divides, positive multiplies, 0 means 1: write with each and read back the X/Y.
    const auto survey = test::smallSurvey();
    for (int scalar : {-100, -10, -1, 0, 1, 10}) {
        const auto file = test::scratchDir() / ("scalar" + std::to_string(scalar) + ".sgy");
        SegyWriteOptions write;
        write.coordinateScalar = scalar;
        writeSegy(file, survey.volume, survey.survey, write);
        const SegyInfo info = scanSegy(file);
        const double quantum = scalar < 0 ? 1.0 / -scalar : std::max(scalar, 1);
        const XY corner = info.survey.transform.toXY(100, 300);
        EXPECT_NEAR(corner.x, 605835.47, quantum) << scalar;
        EXPECT_NEAR(corner.y, 6073556.40, quantum) << scalar;
    }
}

TEST(Segy, ImportWritesQuantisedUInt8AndSurvey) {
    const auto survey = test::smallSurvey();
    const auto dir = test::scratchDir();
    writeSegy(dir / "in.sgy", survey.volume, survey.survey);
    ImportOptions options;
    options.output = VoxelType::UInt8;
    options.epsg = 23031;
    const ImportResult result = importSegy(dir / "in.sgy", dir / "out", options);
    const Dataset d = openDataset(dir / "out");
    ASSERT_EQ(d.volume.type(), VoxelType::UInt8);
    EXPECT_EQ(d.survey.epsg, 23031);
    const VolumeStatistics stats = computeStatistics(survey.volume);
    const auto [lo, hi] = quantizeRange(stats, options.quantize);
    const double step = (hi - lo) / 255.0;
    for (int64_t i = 0; i < survey.volume.shape().voxelCount(); i += 13) {
        const double v = std::clamp<double>(survey.volume.f32()[i], lo, hi);
        const double q = d.volume.mapping().offset + d.volume.mapping().scale * d.volume.u8()[i];
        ASSERT_LE(std::abs(v - q), 0.5 * step + 1e-9);
    }
    // Nothing but the dataset files.
    for (const auto& e : std::filesystem::directory_iterator(dir / "out"))
        EXPECT_NE(e.path().filename().string().front(), '.') << e.path();
}

TEST(Segy, CancelledImportLeavesNothingBehind) {
    const auto survey = test::smallSurvey({24, 20, 64});
    const auto dir = test::scratchDir();
    writeSegy(dir / "in.sgy", survey.volume, survey.survey);
    for (double stopAt : {0.05, 0.5, 0.85}) {
        EXPECT_THROW(
            importSegy(dir / "in.sgy", dir / "out", {}, [&](double f) { return f < stopAt; }),
            Cancelled);
        EXPECT_FALSE(std::filesystem::exists(dir / "out")) << "stopped at " << stopAt;
    }
    // An existing folder survives a cancelled import, without any volume in it.
    std::filesystem::create_directories(dir / "existing");
    EXPECT_THROW(
        importSegy(dir / "in.sgy", dir / "existing", {}, [&](double f) { return f < 0.5; }),
        Cancelled);
    EXPECT_TRUE(std::filesystem::is_empty(dir / "existing"));
}

// Issue "Daily-use defects" 3.3: NaN and infinite IEEE samples import as they are (no data),
// counted, and kept out of the statistics, which stay finite.
TEST(SegyImport, NonFiniteSamplesAreKeptCountedAndLeftOutOfTheStatistics) {
    const auto survey = test::smallSurvey();
    const auto dir = test::scratchDir();
    Volume salted =
        Volume::allocate(survey.volume.shape(), VoxelType::Float32, survey.volume.mapping());
    const VolumeShape shape = survey.volume.shape();
    for (int64_t il = 0; il < shape.inlines; ++il)
        for (int64_t xl = 0; xl < shape.crosslines; ++xl)
            for (int64_t z = 0; z < shape.samples; ++z)
                salted.mutableF32()[salted.index(il, xl, z)] =
                    static_cast<float>(survey.volume.amplitude(il, xl, z));
    uint64_t bad = 0;
    for (int64_t il = 0; il < shape.inlines; il += 2)
        for (int64_t z = 3; z < 8; ++z, ++bad)
            salted.mutableF32()[salted.index(il, 1, z)] =
                z == 7 ? -std::numeric_limits<float>::infinity() : std::nanf("");
    const auto file = dir / "nan.sgy";
    writeSegy(file, salted, survey.survey, {});
    const ImportResult result = importSegy(file, dir / "ds");
    EXPECT_EQ(result.noDataSamples(), bad);
    EXPECT_EQ(result.statistics.count, uint64_t(shape.voxelCount()) - bad);
    EXPECT_TRUE(std::isfinite(result.statistics.min) && std::isfinite(result.statistics.max) &&
                std::isfinite(result.statistics.mean) && std::isfinite(result.statistics.rms));
    const Dataset imported = openDataset(dir / "ds");
    EXPECT_TRUE(std::isnan(imported.volume.f32()[imported.volume.index(0, 1, 3)]));
    EXPECT_EQ(imported.volume.f32()[imported.volume.index(0, 1, 7)],
              -std::numeric_limits<float>::infinity());
}
