// The real SEG-Y crops from segyio's test data (../shared/data): exact geometry and amplitudes.
#include <gtest/gtest.h>

#include "GeodesyReference.h"
#include "TestSupport.h"
#include "penumbra/seismic/Import.h"
#include "penumbra/survey/Geodesy.h"

using namespace penumbra;

TEST(RealSegy, SmallGeometryAndAmplitudes) {
    PENUMBRA_REQUIRE_DATA("small.sgy");
    const SegyInfo info = scanSegy(test::dataDir() / "small.sgy", {}, true);
    EXPECT_EQ(info.survey.inlines, (LineRange{1, 5, 1}));
    EXPECT_EQ(info.survey.crosslines, (LineRange{20, 24, 1}));
    EXPECT_EQ(info.samples, 50);
    EXPECT_EQ(info.sampleIntervalUs, 4000);
    EXPECT_EQ(info.format, SegySampleFormat::IbmFloat);
    EXPECT_EQ(info.sorting, SegySorting::Inline);
    EXPECT_EQ(info.endianness, SegyEndianness::Big);
    EXPECT_EQ(info.traceCount, 25);
    EXPECT_EQ(info.missingTraces, 0);
    EXPECT_FALSE(info.hasCoordinates);
    // segyio's small.sgy holds il + xl/100 + sample/10⁵ (IBM float: ~1e-6 relative precision).
    const Volume v = readSegyVolume(info);
    for (int il : {1, 3, 5})
        for (int xl : {20, 22, 24})
            for (int k : {0, 7, 49})
                EXPECT_NEAR(v.amplitude(il - 1, xl - 20, k), il + xl / 100.0 + k / 1e5, 1e-5)
                    << il << " " << xl << " " << k;
    ASSERT_TRUE(info.amplitudeRange);
    EXPECT_NEAR(info.amplitudeRange->first, 1.2, 1e-5);
    EXPECT_NEAR(info.amplitudeRange->second, 5.24049, 1e-5);
}

TEST(RealSegy, F3GeometryCoordinatesAndAmplitudes) {
    PENUMBRA_REQUIRE_DATA("f3.sgy");
    const SegyInfo info = scanSegy(test::dataDir() / "f3.sgy", {}, true);
    const Survey& s = info.survey;
    EXPECT_EQ(s.inlines, (LineRange{111, 133, 1}));
    EXPECT_EQ(s.crosslines, (LineRange{875, 892, 1}));
    EXPECT_EQ(info.samples, 75);
    EXPECT_EQ(info.sampleIntervalUs, 4000);
    EXPECT_EQ(info.format, SegySampleFormat::Int16);
    EXPECT_EQ(info.sorting, SegySorting::Inline);
    EXPECT_EQ(info.traceCount, 23 * 18);
    EXPECT_TRUE(info.hasCoordinates);
    // First trace: CDP X 6201972, Y 60742329 with scalar −10 (divide): 620197.2, 6074232.9.
    const XY first = s.transform.toXY(111, 875);
    EXPECT_NEAR(first.x, 620197.2, 0.1);
    EXPECT_NEAR(first.y, 6074232.9, 0.1);
    EXPECT_NEAR(s.binSize()[0], 25.0, 0.01);
    EXPECT_NEAR(s.binSize()[1], 25.0, 0.01);
    EXPECT_NEAR(s.rotationDegrees(), 88.4, 0.05);
    // Coordinates are stored to 0.1 m, so the fit cannot do better than ~0.03 m RMS.
    EXPECT_LT(info.fit.rmsResidual, 0.1);
    // Raw int16 amplitudes of trace 5 (IL 111, XL 880), read through segyio.
    const Volume v = readSegyVolume(info);
    EXPECT_FLOAT_EQ(v.amplitude(0, 5, 20), 262.0f);
    EXPECT_FLOAT_EQ(v.amplitude(0, 5, 26), 33.0f);
    EXPECT_FLOAT_EQ(v.amplitude(0, 5, 32), 6922.0f);
    EXPECT_FLOAT_EQ(v.amplitude(0, 5, 38), -2616.0f);
    EXPECT_FLOAT_EQ(v.amplitude(0, 5, 74), 1429.0f);
    ASSERT_TRUE(info.amplitudeRange);
    EXPECT_FLOAT_EQ(info.amplitudeRange->first, -10239.0f);
    EXPECT_FLOAT_EQ(info.amplitudeRange->second, 10827.0f);
    // The textual header (EBCDIC in this file) as segyio decodes it: its first line and the line
    // ranges it states.
    EXPECT_TRUE(info.textHeaderEbcdic);
    EXPECT_EQ(info.textHeader.substr(0, 38), "C 1 Cropped F3 2-byte integer data set");
    EXPECT_NE(info.textHeader.find("inlines:    111 .. 133"), std::string::npos) << info.textHeader;
    EXPECT_NE(info.textHeader.find("crosslines: 875 .. 892"), std::string::npos);
}

TEST(RealSegy, F3ImportWithCrsHasLatLon) {
    PENUMBRA_REQUIRE_DATA("f3.sgy");
    const auto dir = test::scratchDir() / "f3";
    ImportOptions options;
    options.epsg = 23031;
    const ImportResult result = importSegy(test::dataDir() / "f3.sgy", dir, options);
    const Dataset d = openDataset(dir);
    EXPECT_EQ(d.survey.epsg, 23031);
    EXPECT_EQ(d.volume.shape(), (VolumeShape{23, 18, 75}));
    EXPECT_FLOAT_EQ(d.volume.amplitude(0, 5, 32), 6922.0f);
    // The corner IL 111 / XL 875 from the fitted transform of the traces' CDP X/Y, to WGS 84
    // through PROJ, against the independent route of GeodesyReference.h: within 10 m (their datum
    // shifts differ by a few metres). Leaving the datum shift out would be 100–250 m off.
    GeoReference geo(23031);
    const XY corner = d.survey.transform.toXY(111, 875);
    const LatLon ll = geo.toWgs84(corner);
    EXPECT_LT(geodesicInverse(ll, test::referenceEd50Utm31ToWgs84(corner)).distance, 10.0);
    EXPECT_GT(geodesicInverse(ll, test::referenceEd50Utm31ToWgs84(corner, false)).distance, 100.0);
    EXPECT_EQ(toMgrs(ll).substr(0, 5), "31UFA");
}
