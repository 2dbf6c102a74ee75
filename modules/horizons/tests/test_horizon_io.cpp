// ASCII and .vtp exchange of horizons: round trips, X/Y placement, undefined values, bad files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <vtkDataArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/HorizonIO.h"
#include "penumbra/synthetic/Synthetic.h"

namespace penumbra {
namespace {

Survey testSurvey() {
    SyntheticSpec spec;
    spec.shape = {12, 9, 64};
    return SyntheticModel(spec).survey();  // F3 geometry: IL 100–111, XL 300–308, 4 ms
}

Horizon testHorizon(const Survey& s) {
    Horizon h = makeHorizon(s, "Top Chalk", HorizonEvent::Trough);
    for (int64_t il = 0; il < h.grid.inlines; ++il)
        for (int64_t xl = 0; xl < h.grid.crosslines; ++xl)
            if ((il + 2 * xl) % 7 != 3)  // some holes
                h.grid.set(il, xl, static_cast<float>(100.0 + 4.0 * il + 1.25 * xl + 0.125),
                           HorizonCell::Tracked);
    return h;
}

TEST(HorizonText, RoundTripsEveryColumnChoice) {
    const Survey s = testSurvey();
    const Horizon h = testHorizon(s);
    const auto dir = test::scratchDir();
    const std::vector<std::vector<HorizonColumn>> choices = {
        {HorizonColumn::Inline, HorizonColumn::Crossline, HorizonColumn::Z},
        {HorizonColumn::X, HorizonColumn::Y, HorizonColumn::Z},
        {HorizonColumn::Inline, HorizonColumn::Crossline, HorizonColumn::X, HorizonColumn::Y,
         HorizonColumn::Z},
        {HorizonColumn::Z, HorizonColumn::Crossline, HorizonColumn::Inline}};
    for (const auto& columns : choices) {
        for (const auto zAs : {HorizonZ::SurveyUnit, HorizonZ::Samples}) {
            HorizonTextOptions o;
            o.columns = columns;
            o.zAs = zAs;
            const auto path = dir / "h.txt";
            writeHorizonText(path, h, s, o);
            HorizonImportReport report;
            const Horizon back =
                readHorizonText(path, s, {}, &report);  // columns and unit from the header
            EXPECT_EQ(back.name, "Top Chalk");
            EXPECT_EQ(back.event, HorizonEvent::Trough);
            EXPECT_EQ(report.points, h.grid.definedCount());
            EXPECT_EQ(report.outsideSurvey, 0);
            ASSERT_EQ(back.grid.definedCount(), h.grid.definedCount());
            for (std::size_t t = 0; t < h.grid.z.size(); ++t) {
                ASSERT_EQ(std::isnan(back.grid.z[t]), std::isnan(h.grid.z[t])) << t;
                // 4 decimals are written: 5e-5 of the unit (ms, or samples of 4 ms).
                if (!std::isnan(h.grid.z[t])) {
                    EXPECT_NEAR(back.grid.z[t], h.grid.z[t], 4 * 5e-5 + 1e-4);
                }
            }
        }
    }
}

TEST(HorizonText, UndefinedValueIsWrittenAndSkipped) {
    const Survey s = testSurvey();
    const Horizon h = testHorizon(s);
    HorizonTextOptions o;
    o.undefinedValue = -999.25;
    const auto path = test::scratchDir() / "h.txt";
    writeHorizonText(path, h, s, o);
    HorizonImportReport report;
    const Horizon back = readHorizonText(path, s, {}, &report);
    EXPECT_EQ(report.points, h.grid.size());
    EXPECT_EQ(report.undefined, h.grid.size() - h.grid.definedCount());
    EXPECT_EQ(back.grid.definedCount(), h.grid.definedCount());
    EXPECT_NE(readTextFile(path).find("-999.25"), std::string::npos);
}

TEST(HorizonText, HeaderlessFilesUseTheGivenColumnsAndSkipPointsOutside) {
    const Survey s = testSurvey();
    const auto path = test::scratchDir() / "plain.txt";
    std::ofstream(path) << "101 302 250.5\n"
                           "100,300,100\n"     // comma-separated
                           "99 300 5\n"        // outside the survey
                           "101 302 251.5\n";  // a duplicate: the last one wins
    HorizonImportReport report;
    const Horizon h = readHorizonText(path, s, {}, &report);
    EXPECT_EQ(report.points, 4);
    EXPECT_EQ(report.outsideSurvey, 1);
    EXPECT_EQ(report.duplicates, 1);
    EXPECT_FLOAT_EQ(h.grid.at(1, 2), 251.5f);
    EXPECT_FLOAT_EQ(h.grid.at(0, 0), 100.0f);
}

TEST(HorizonText, BadFilesNameTheFileAndLine) {
    const Survey s = testSurvey();
    const auto dir = test::scratchDir();
    std::ofstream(dir / "words.txt") << "100 300 5\n100 three 7\n";
    try {
        readHorizonText(dir / "words.txt", s);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("words.txt"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos);
    }
    std::ofstream(dir / "short.txt") << "100 300\n";
    EXPECT_THROW(readHorizonText(dir / "short.txt", s), Error);
    std::ofstream(dir / "empty.txt") << "# nothing\n";
    EXPECT_THROW(readHorizonText(dir / "empty.txt", s), Error);
    EXPECT_THROW(readHorizonText(dir / "missing.txt", s), Error);
    Horizon wrong = makeHorizon(s, "w");
    wrong.grid = HorizonGrid(3, 3);
    EXPECT_THROW(writeHorizonText(dir / "w.txt", wrong, s), Error);
}

TEST(HorizonVtp, VtkReadsTheSurfaceBack) {
    const Survey s = testSurvey();
    const Horizon h = testHorizon(s);
    const auto path = test::scratchDir() / "h.vtp";
    writeHorizonVtp(path, h, s);
    vtkNew<vtkXMLPolyDataReader> reader;
    reader->SetFileName(path.string().c_str());
    reader->Update();
    vtkPolyData* surface = reader->GetOutput();
    ASSERT_EQ(surface->GetNumberOfPoints(), h.grid.definedCount());
    EXPECT_GT(surface->GetNumberOfPolys(), 0);
    vtkDataArray* il = surface->GetPointData()->GetArray("IL");
    vtkDataArray* xl = surface->GetPointData()->GetArray("XL");
    vtkDataArray* z = surface->GetPointData()->GetArray("Z");
    ASSERT_TRUE(il && xl && z);
    for (vtkIdType p = 0; p < surface->GetNumberOfPoints(); ++p) {
        const int lineIl = static_cast<int>(il->GetTuple1(p)),
                  lineXl = static_cast<int>(xl->GetTuple1(p));
        const int64_t i = lineIl - s.inlines.first, x = lineXl - s.crosslines.first;
        ASSERT_TRUE(h.grid.defined(i, x));
        EXPECT_FLOAT_EQ(static_cast<float>(z->GetTuple1(p)), h.grid.at(i, x));
        double xyz[3];
        surface->GetPoint(p, xyz);
        const XY expected = s.transform.toXY(lineIl, lineXl);
        EXPECT_NEAR(xyz[0], expected.x, 1e-6);
        EXPECT_NEAR(xyz[1], expected.y, 1e-6);
        EXPECT_NEAR(xyz[2], -h.grid.at(i, x), 1e-4);  // time points down
    }
    // Triangles only where three or four corners are defined: a full grid gives two per cell.
    Horizon full = makeHorizon(s, "full");
    for (auto& v : full.grid.z) v = 10.0f;
    std::fill(full.grid.cells.begin(), full.grid.cells.end(), HorizonCell::Tracked);
    writeHorizonVtp(path, full, s);
    reader->Modified();
    reader->Update();
    EXPECT_EQ(reader->GetOutput()->GetNumberOfPolys(), 2 * (12 - 1) * (9 - 1));
}

TEST(HorizonText, ZUnitComesFromTheHeaderOnly) {
    const auto dir = test::scratchDir();
    std::ofstream(dir / "samples.txt") << "# name: a\n# z: samples\n100 300 5\n";
    std::ofstream(dir / "ms.txt") << "# z: ms\n100 300 20\n";
    std::ofstream(dir / "plain.txt") << "100 300 5\n100 301 5\n";
    // A "# z:" comment after the data is not a header.
    std::ofstream(dir / "late.txt") << "100 300 5\n# z: samples\n";
    EXPECT_EQ(horizonTextZUnit(dir / "samples.txt"), HorizonZ::Samples);
    EXPECT_EQ(horizonTextZUnit(dir / "ms.txt"), HorizonZ::SurveyUnit);
    EXPECT_EQ(horizonTextZUnit(dir / "plain.txt"), std::nullopt);
    EXPECT_EQ(horizonTextZUnit(dir / "late.txt"), std::nullopt);
    EXPECT_THROW(horizonTextZUnit(dir / "missing.txt"), Error);
}

}  // namespace
}  // namespace penumbra
