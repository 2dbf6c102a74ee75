// Map grids in the industry's exchange formats (ZMAP+, CPS-3): a file written by hand from
// ZMAP+'s published description reads as it says (column-major from the north-west corner, the
// null value); both formats round-trip a grid; a horizon on a rotated survey exported as a grid
// and read back is the horizon wherever its grid nodes are defined; damaged files are refused
// with the file named.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "TestSupport.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/MapGrid.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

void writeText(const fs::path& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
}

// IL 100–140, XL 300–360 step 2, bins 25 m × 12.5 m (6.25 m per crossline number), rotated 30°, at
// UTM-like coordinates: the map grid is not aligned with the traces.
Survey rotatedSurvey() {
    Survey s;
    s.inlines = {100, 140, 1};
    s.crosslines = {300, 360, 2};
    const double a = 30.0 * std::numbers::pi / 180.0;
    // x = x0 + il·(25 cos a) + xl·(−6.25 sin a)… as an affine map of line numbers.
    s.transform.x0 = 605000.0, s.transform.y0 = 6080000.0;
    s.transform.xPerInline = 25.0 * std::sin(a), s.transform.yPerInline = 25.0 * std::cos(a);
    s.transform.xPerCrossline = 6.25 * std::cos(a), s.transform.yPerCrossline = -6.25 * std::sin(a);
    return s;
}

}  // namespace

// ZMAP+ as Landmark describes it: comment lines (!), the header between @ lines (name, GRID,
// nodes per line; field width, null value, null string, decimals, start column; rows, columns,
// x min, x max, y min, y max; three zeros), then the values a column at a time from the
// north-west corner, each column north to south and starting on a new line.
TEST(MapGrid, AHandWrittenZmapPlusFileReadsAsTheFormatSays) {
    const fs::path dir = test::scratchDir();
    writeText(dir / "hand.zmap",
              "! written by hand for the test\n"
              "! 3 rows (north to south) by 4 columns (west to east)\n"
              "@HAND HEADER, GRID, 3\n"
              "     15, 1.0E+30, , 7, 1\n"
              "     3, 4, 1000.0, 1300.0, 5000.0, 5200.0\n"
              "     0.0, 0.0, 0.0\n"
              "@\n"
              "  1.0  2.0  3.0\n"       // column x = 1000: y = 5200, 5100, 5000
              "  4.0  1.0E+30  6.0\n"   // x = 1100, with a null at y = 5100
              "  7.0  8.0  9.0\n"       // x = 1200
              "  10.0  11.0  12.0\n");  // x = 1300
    const MapGrid g = readMapGrid(dir / "hand.zmap", MapGridFormat::ZmapPlus);
    EXPECT_EQ(g.name, "HAND");
    EXPECT_EQ(g.rows, 3);
    EXPECT_EQ(g.columns, 4);
    EXPECT_DOUBLE_EQ(g.dx(), 100.0);
    EXPECT_DOUBLE_EQ(g.dy(), 100.0);
    EXPECT_EQ(g.at(0, 0), 1.0);   // north-west
    EXPECT_EQ(g.at(0, 2), 3.0);   // south-west
    EXPECT_EQ(g.at(3, 0), 10.0);  // north-east
    EXPECT_EQ(g.at(2, 1), 8.0);
    EXPECT_TRUE(std::isnan(g.at(1, 1)));
    EXPECT_DOUBLE_EQ(g.sample(1250.0, 5050.0), (8.0 + 9.0 + 11.0 + 12.0) / 4);
    EXPECT_TRUE(std::isnan(g.sample(1050.0, 5150.0)));  // next to the null
    EXPECT_TRUE(std::isnan(g.sample(999.0, 5100.0)));   // outside
}

TEST(MapGrid, BothFormatsRoundTrip) {
    const fs::path dir = test::scratchDir();
    MapGrid g;
    g.name = "Top, reservoir @ 2";  // characters the headers cannot hold are replaced
    g.columns = 7, g.rows = 5;
    g.xMin = 601234.5, g.xMax = 601234.5 + 6 * 12.5, g.yMin = 6079000.25,
    g.yMax = 6079000.25 + 4 * 25;
    for (int64_t r = 0; r < g.rows; ++r)
        for (int64_t c = 0; c < g.columns; ++c)
            g.z.push_back((r == 2 && c == 3) ? std::nan("") : 1234.567 + 10.1 * c - 3.3 * r);
    for (MapGridFormat format : {MapGridFormat::ZmapPlus, MapGridFormat::Cps3}) {
        const fs::path path = dir / (std::string("g.") + toString(format));
        writeMapGrid(path, g, format);
        const MapGrid back = readMapGrid(path, format);
        EXPECT_EQ(back.rows, g.rows);
        EXPECT_EQ(back.columns, g.columns);
        EXPECT_NEAR(back.xMin, g.xMin, 1e-6);
        EXPECT_NEAR(back.yMax, g.yMax, 1e-6);
        EXPECT_NEAR(back.dx(), g.dx(), 1e-9);
        EXPECT_NEAR(back.dy(), g.dy(), 1e-9);
        EXPECT_EQ(back.name, "Top_ reservoir _ 2");
        for (std::size_t i = 0; i < g.z.size(); ++i) {
            if (std::isnan(g.z[i])) {
                EXPECT_TRUE(std::isnan(back.z[i])) << toString(format) << " " << i;
            } else {
                // %15.7E keeps 8 significant digits: 1234.567 to within 5e-5.
                EXPECT_NEAR(back.z[i], g.z[i], 1e-4) << toString(format) << " " << i;
            }
        }
    }
    EXPECT_EQ(mapGridFormatOf("a/top.ZMAP"), MapGridFormat::ZmapPlus);
    EXPECT_EQ(mapGridFormatOf("top.cps3"), MapGridFormat::Cps3);
    EXPECT_FALSE(mapGridFormatOf("top.txt").has_value());
}

// A plane z = a + b·x + c·y over a rotated survey, with a hole: each grid node is bilinear in
// the traces around it, which reproduces a plane exactly, and each trace bilinear in the nodes
// around it, so the horizon comes back to the files' 8 digits wherever the nodes around a trace
// are defined. The nodes next to the hole are null, and so are the traces next to those.
TEST(MapGrid, AHorizonOnARotatedSurveyRoundTripsThroughAGrid) {
    const fs::path dir = test::scratchDir();
    const Survey survey = rotatedSurvey();
    HorizonGrid h(survey.inlines.count(), survey.crosslines.count());
    auto plane = [](double x, double y) {
        return 1500.0 + 0.01 * (x - 605000.0) - 0.02 * (y - 6080000.0);
    };
    for (int64_t il = 0; il < h.inlines; ++il)
        for (int64_t xl = 0; xl < h.crosslines; ++xl) {
            if (il >= 18 && il <= 20 && xl >= 14 && xl <= 16) continue;  // the hole
            const InlineCrossline lines = survey.linesAt(double(il), double(xl));
            const XY p = survey.transform.toXY(lines.il, lines.xl);
            h.set(il, xl, static_cast<float>(plane(p.x, p.y)), HorizonCell::Tracked);
        }
    const MapGrid grid = mapGridFromHorizon(h, survey, "plane");
    EXPECT_NEAR(grid.dx(), 12.5, 1e-9);  // the smaller bin: crosslines 2 numbers × 6.25 m apart
    int64_t definedNodes = 0;
    for (int64_t r = 0; r < grid.rows; ++r)
        for (int64_t c = 0; c < grid.columns; ++c) {
            const double z = grid.at(c, r);
            if (std::isnan(z)) continue;
            ++definedNodes;
            ASSERT_NEAR(z, plane(grid.xMin + c * grid.dx(), grid.yMax - r * grid.dy()), 2e-4);
        }
    // The survey covers about half of its rotated bounding box.
    EXPECT_GT(definedNodes, grid.rows * grid.columns / 3);
    for (MapGridFormat format : {MapGridFormat::ZmapPlus, MapGridFormat::Cps3}) {
        writeMapGrid(dir / "plane.grid", grid, format);
        const HorizonGrid back =
            horizonFromMapGrid(readMapGrid(dir / "plane.grid", format), survey);
        int64_t compared = 0;
        for (int64_t il = 0; il < h.inlines; ++il)
            for (int64_t xl = 0; xl < h.crosslines; ++xl) {
                if (!back.defined(il, xl)) continue;
                ASSERT_TRUE(h.defined(il, xl)) << il << "," << xl;  // never invented in the hole
                EXPECT_NEAR(back.at(il, xl), h.at(il, xl), 1e-3) << il << "," << xl;
                ++compared;
            }
        // All but the survey's outermost traces and those around the hole.
        EXPECT_GT(compared, h.definedCount() * 8 / 10) << toString(format);
        EXPECT_FALSE(back.defined(19, 15));
    }
}

TEST(MapGrid, DamagedFilesAreRefusedWithTheFileNamed) {
    const fs::path dir = test::scratchDir();
    const std::string header =
        "@G, GRID, 5\n 15, 1.0E+30, , 7, 1\n 2, 2, 0, 1, 0, 1\n 0.0, 0.0, 0.0\n@\n";
    writeText(dir / "short.zmap", header + "1 2 3\n");
    writeText(dir / "long.zmap", header + "1 2 3 4 5\n");
    writeText(dir / "word.zmap", header + "1 2 x 4\n");
    writeText(dir / "nogrid.zmap", "just text\n");
    writeText(
        dir / "huge.zmap",
        "@G, GRID, 5\n 15, 1.0E+30, , 7, 1\n 100000, 100000, 0, 1, 0, 1\n 0.0, 0.0, 0.0\n@\n");
    writeText(dir / "reversed.cps",
              "FSASCI 0 1 COMPUTED 0 1.0E+30\nFSLIMI 10 0 0 1 0 0\nFSNROW 2 2\n1 2 3 4\n");
    writeText(dir / "nolimits.cps", "FSASCI 0 1 COMPUTED 0 1.0E+30\nFSNROW 2 2\n1 2 3 4\n");
    for (const char* name : {"short.zmap", "long.zmap", "word.zmap", "nogrid.zmap", "huge.zmap"})
        try {
            readMapGrid(dir / name, MapGridFormat::ZmapPlus);
            ADD_FAILURE() << name << " was read";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    for (const char* name : {"reversed.cps", "nolimits.cps", "short.zmap"}) try {
            readMapGrid(dir / name, MapGridFormat::Cps3);
            ADD_FAILURE() << name << " was read";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
}

TEST(MapGrid, TheIsochronIsBaseMinusTopWhereBothAreDefined) {
    HorizonGrid top(3, 4), base(3, 4);
    for (int64_t il = 0; il < 3; ++il)
        for (int64_t xl = 0; xl < 4; ++xl) {
            top.set(il, xl, float(100 + il), HorizonCell::Tracked);
            base.set(il, xl, float(150 + 10 * xl), HorizonCell::Seed);
        }
    top.clear(1, 1);
    base.clear(2, 3);
    const HorizonGrid thickness = isochronGrid(top, base);
    for (int64_t il = 0; il < 3; ++il)
        for (int64_t xl = 0; xl < 4; ++xl) {
            const bool hole = (il == 1 && xl == 1) || (il == 2 && xl == 3);
            EXPECT_EQ(thickness.defined(il, xl), !hole) << il << "," << xl;
            if (!hole) EXPECT_FLOAT_EQ(thickness.at(il, xl), float(50 + 10 * xl - il));
        }
    EXPECT_THROW(isochronGrid(top, HorizonGrid(3, 5)), Error);
}
