// Arbitrary lines: the traces along a polyline and the section through them (docs/lines.md).
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "TestSupport.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/ArbitraryLine.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

// A noisy synthetic survey at the F3 location: two traces are never equal by chance.
struct SmallSurvey {
    Volume volume;
    Survey survey;
};
const SmallSurvey& survey() {
    static const SmallSurvey s = [] {
        SyntheticSpec spec;
        spec.shape = {12, 10, 40};
        spec.seed = 7;
        spec.snr = 3.0;
        const SyntheticModel model(spec);
        SmallSurvey made{Volume::allocate(spec.shape, VoxelType::Float32), model.survey()};
        model.fill(made.volume);
        return made;
    }();
    return s;
}

LineNode nodeAt(double ilIndex, double xlIndex) {
    const Survey& s = survey().survey;
    return {s.inlines.lineAt(ilIndex), s.crosslines.lineAt(xlIndex)};
}

std::vector<float> traceAt(int64_t il, int64_t xl) {
    std::vector<float> t(static_cast<std::size_t>(survey().volume.shape().samples));
    survey().volume.readTrace(il, xl, t.data());
    return t;
}

std::vector<float> column(const Slice2D& s, int64_t c) {
    std::vector<float> out(static_cast<std::size_t>(s.height));
    for (int64_t r = 0; r < s.height; ++r) out[static_cast<std::size_t>(r)] = s.at(c, r);
    return out;
}

}  // namespace

// Along an inline, one trace per bin: the section is the inline's own traces, bit for bit.
TEST(ArbitraryLine, AlongAnInlineItsTracesAreTheSurveys) {
    const Survey& s = survey().survey;
    const ArbitraryLine line{"along IL", {nodeAt(3, 0), nodeAt(3, 9)}};
    const LinePath path = linePath(s, line);
    ASSERT_EQ(path.traces.size(), 10u);
    EXPECT_NEAR(path.length, 9 * s.binSize()[1], 1e-6);
    EXPECT_NEAR(path.traces[4].distance, 4 * s.binSize()[1], 1e-6);
    const Slice2D section = lineSection(survey().volume, path);
    ASSERT_EQ(section.width, 10);
    ASSERT_EQ(section.height, 40);
    for (int64_t xl = 0; xl < 10; ++xl) EXPECT_EQ(column(section, xl), traceAt(3, xl)) << xl;
}

// A diagonal passes through traces at its nodes and wherever it crosses a trace exactly; between
// them each trace is the bilinear mix of its four neighbours.
TEST(ArbitraryLine, ThroughTracesExactBetweenThemBilinear) {
    const Survey& s = survey().survey;
    const ArbitraryLine line{"diagonal", {nodeAt(1, 2), nodeAt(7, 8), nodeAt(7, 3), nodeAt(2, 5)}};
    const LinePath path = linePath(s, line);
    const Slice2D section = lineSection(survey().volume, path);
    ASSERT_EQ(path.nodeTraces.size(), 4u);
    EXPECT_EQ(path.nodeTraces.front(), 0);
    EXPECT_EQ(path.nodeTraces.back(), static_cast<int>(path.traces.size()) - 1);
    int exact = 0, mixed = 0;
    for (std::size_t c = 0; c < path.traces.size(); ++c) {
        const LineTrace& t = path.traces[c];
        const double i0 = std::floor(t.il), x0 = std::floor(t.xl);
        const double fi = t.il - i0, fx = t.xl - x0;
        if (std::abs(fi) < 1e-12 && std::abs(fx) < 1e-12) {
            EXPECT_EQ(column(section, static_cast<int64_t>(c)),
                      traceAt(static_cast<int64_t>(i0), static_cast<int64_t>(x0)))
                << "trace " << c;
            ++exact;
            continue;
        }
        ++mixed;
        // The bilinear mix, written out.
        const auto a = traceAt(int64_t(i0), int64_t(x0)), b = traceAt(int64_t(i0), int64_t(x0) + 1),
                   cc = traceAt(int64_t(i0) + 1, int64_t(x0)),
                   d = traceAt(int64_t(i0) + 1, int64_t(x0) + 1);
        const auto got = column(section, static_cast<int64_t>(c));
        for (std::size_t z = 0; z < got.size(); ++z) {
            const double want =
                (1 - fi) * ((1 - fx) * a[z] + fx * b[z]) + fi * ((1 - fx) * cc[z] + fx * d[z]);
            ASSERT_NEAR(got[z], want, 1e-5 * (1.0 + std::abs(want))) << c << " " << z;
        }
    }
    // The nodes, the diagonal's traces and the crossline leg's are survey traces; the last
    // leg's (5 inlines, 2 crosslines) mostly are not.
    EXPECT_GE(exact, 3 + 5);
    EXPECT_GT(mixed, 0);
    // A step crosses at most one inline and one crossline.
    for (std::size_t c = 1; c < path.traces.size(); ++c) {
        EXPECT_LE(std::abs(path.traces[c].il - path.traces[c - 1].il), 1.0 + 1e-12);
        EXPECT_LE(std::abs(path.traces[c].xl - path.traces[c - 1].xl), 1.0 + 1e-12);
    }
}

TEST(ArbitraryLine, OutsideTheSurveyIsNoData) {
    const ArbitraryLine line{"out", {nodeAt(-3, 4), nodeAt(5, 4)}};
    const LinePath path = linePath(survey().survey, line);
    const Slice2D section = lineSection(survey().volume, path);
    EXPECT_TRUE(std::isnan(section.at(0, 10)));  // 3 inlines before the first
    EXPECT_EQ(column(section, static_cast<int64_t>(path.traces.size()) - 1), traceAt(5, 4));
}

TEST(ArbitraryLine, HorizonZAlongTheLine) {
    const int64_t ni = 12, nx = 10;
    std::vector<float> z(ni * nx);
    for (int64_t i = 0; i < ni; ++i)
        for (int64_t x = 0; x < nx; ++x) z[i * nx + x] = static_cast<float>(10 + 2 * i + 3 * x);
    z[5 * nx + 5] = std::nanf("");
    const LinePath path =
        linePath(survey().survey, {"h", {nodeAt(0, 0), nodeAt(8.5, 0.5), nodeAt(4, 4)}});
    const auto along = gridAlongLine(z, ni, nx, path);
    for (std::size_t c = 0; c < along.size(); ++c)
        EXPECT_NEAR(along[c], 10 + 2 * path.traces[c].il + 3 * path.traces[c].xl, 1e-9) << c;
    const LinePath hole = linePath(survey().survey, {"hole", {nodeAt(5, 3), nodeAt(5, 7)}});
    const auto holed = gridAlongLine(z, ni, nx, hole);
    EXPECT_TRUE(std::isnan(holed[2]));  // on the undefined cell
    EXPECT_FALSE(std::isnan(holed[0]));
}

TEST(ArbitraryLine, BadLinesAreRefusedWithTheirProblem) {
    const Survey& s = survey().survey;
    auto problem = [&](const ArbitraryLine& line) {
        try {
            linePath(s, line);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    EXPECT_NE(problem({"one", {nodeAt(1, 1)}}).find("at least 2 nodes"), std::string::npos);
    EXPECT_NE(problem({"nan", {nodeAt(1, 1), {std::nan(""), 3.0}}}).find("node 2"),
              std::string::npos);
    EXPECT_NE(problem({"same", {nodeAt(1, 1), nodeAt(1, 1)}}).find("one place"), std::string::npos);
    EXPECT_NE(problem({"huge", {nodeAt(1, 1), {1e300, 3.0}}}).find("beyond any survey"),
              std::string::npos);
    EXPECT_NE(problem({"far", {nodeAt(1, 1), nodeAt(1e7, 1)}}).find("traces long"),
              std::string::npos);
    // A repeated node is one trace, not an error.
    const LinePath path = linePath(s, {"repeat", {nodeAt(1, 1), nodeAt(1, 1), nodeAt(1, 4)}});
    EXPECT_EQ(path.traces.size(), 4u);
    EXPECT_EQ(path.nodeTraces, (std::vector<int>{0, 0, 3}));
}

TEST(ArbitraryLine, AsciiRoundTripsInLineNumbersAndXY) {
    const fs::path dir = test::scratchDir();
    const Survey& s = survey().survey;
    const ArbitraryLine line{"L1", {nodeAt(1, 2), nodeAt(7.25, 8), nodeAt(7, 3.5)}};
    writeLineText(dir / "l1.txt", line, s, LineColumns::InlineCrossline);
    EXPECT_EQ(readLineText(dir / "l1.txt", s, LineColumns::InlineCrossline, "L1"), line);
    writeLineText(dir / "l1-xy.txt", line, s, LineColumns::XY);
    const ArbitraryLine back = readLineText(dir / "l1-xy.txt", s, LineColumns::XY);
    EXPECT_EQ(back.name, "l1-xy");
    ASSERT_EQ(back.nodes.size(), line.nodes.size());
    // X/Y are written to the millimetre: a bin is 25 m.
    for (std::size_t i = 0; i < line.nodes.size(); ++i) {
        EXPECT_NEAR(back.nodes[i].inlineNumber, line.nodes[i].inlineNumber, 1e-4);
        EXPECT_NEAR(back.nodes[i].crosslineNumber, line.nodes[i].crosslineNumber, 1e-4);
    }
}

// A file written by hand as an interpreter would: a header comment, commas, CRLF, blank rows.
TEST(ArbitraryLine, AHandWrittenFileReads) {
    const fs::path dir = test::scratchDir();
    std::ofstream(dir / "hand.txt") << "# exported from elsewhere\r\n"
                                       "  101, 201\r\n\r\n105 204.5\r\n";
    const ArbitraryLine line =
        readLineText(dir / "hand.txt", survey().survey, LineColumns::InlineCrossline);
    EXPECT_EQ(line.nodes, (std::vector<LineNode>{{101, 201}, {105, 204.5}}));
}

TEST(ArbitraryLine, BadFilesNameTheFileAndTheRow) {
    const fs::path dir = test::scratchDir();
    const Survey& s = survey().survey;
    auto problem = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        try {
            readLineText(dir / name, s, LineColumns::InlineCrossline);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string word = problem("word.txt", "1 2\nthree 4\n");
    EXPECT_NE(word.find("word.txt"), std::string::npos);
    EXPECT_NE(word.find("row 2"), std::string::npos);
    EXPECT_NE(problem("nan.txt", "1 2\nnan 4\n").find("row 2"), std::string::npos);
    EXPECT_NE(problem("three.txt", "1 2 3\n4 5\n").find("row 1"), std::string::npos);
    EXPECT_NE(problem("single.txt", "1 2\n").find("at least 2 nodes"), std::string::npos);
    const fs::path fifo = dir / "fifo.txt";
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    try {
        readLineText(fifo, s, LineColumns::InlineCrossline);
        ADD_FAILURE() << "a FIFO was read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("FIFO"), std::string::npos) << e.what();
    }
}
