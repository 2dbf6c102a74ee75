#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/survey/SurveyJson.h"

using namespace penumbra;

namespace {

// The three corners of the real F3 Netherlands survey (ED50 / UTM 31N).
const ControlPoint kF3a{100, 300, 605835.47, 6073556.40};
const ControlPoint kF3b{100, 1250, 629576.52, 6074219.91};
const ControlPoint kF3c{750, 1250, 629122.56, 6090463.20};

Survey f3Survey() {
    Survey s;
    s.name = "F3";
    s.inlines = {100, 750, 1};
    s.crosslines = {300, 1250, 1};
    s.z = {ZDomain::Time, ZUnit::Milliseconds, 0.0, 4.0, 463};
    s.transform = AffineTransform::fromThreePoints(kF3a, kF3b, kF3c);
    s.epsg = 23031;
    return s;
}

}  // namespace

TEST(LineRange, CountsAndIndices) {
    LineRange r{111, 133, 2};
    EXPECT_EQ(r.count(), 12);
    EXPECT_TRUE(r.contains(113));
    EXPECT_FALSE(r.contains(112));
    EXPECT_DOUBLE_EQ(r.indexOf(117), 3.0);
    EXPECT_DOUBLE_EQ(r.lineAt(2.5), 116.0);
}

TEST(Affine, ThreePointFitReproducesThePoints) {
    const AffineTransform t = AffineTransform::fromThreePoints(kF3a, kF3b, kF3c);
    for (const auto& p : {kF3a, kF3b, kF3c}) {
        const XY q = t.toXY(p.il, p.xl);
        EXPECT_NEAR(q.x, p.x, 1e-6);
        EXPECT_NEAR(q.y, p.y, 1e-6);
    }
}

TEST(Affine, InverseRoundTripsBelowMicroBin) {
    const AffineTransform t = AffineTransform::fromThreePoints(kF3a, kF3b, kF3c);
    for (double il : {100.0, 123.25, 750.0})
        for (double xl : {300.0, 777.5, 1250.0}) {
            const InlineCrossline back = t.toInlineCrossline(t.toXY(il, xl).x, t.toXY(il, xl).y);
            EXPECT_NEAR(back.il, il, 1e-6);
            EXPECT_NEAR(back.xl, xl, 1e-6);
        }
}

TEST(Affine, CollinearPointsAreRejected) {
    EXPECT_THROW(AffineTransform::fromThreePoints({1, 1, 0, 0}, {1, 5, 4, 0}, {1, 9, 8, 0}), Error);
}

TEST(Affine, LeastSquaresRecoversTransformAndReportsResidual) {
    const AffineTransform truth = AffineTransform::fromThreePoints(kF3a, kF3b, kF3c);
    std::mt19937 rng(11);
    std::normal_distribution<double> noise(0.0, 0.5);  // 0.5 m per axis
    std::vector<ControlPoint> exact, noisy;
    for (int il = 100; il <= 750; il += 25)
        for (int xl = 300; xl <= 1250; xl += 25) {
            const XY q = truth.toXY(il, xl);
            exact.push_back({double(il), double(xl), q.x, q.y});
            noisy.push_back({double(il), double(xl), q.x + noise(rng), q.y + noise(rng)});
        }
    const AffineFit e = fitAffine(exact);
    EXPECT_LT(e.rmsResidual, 1e-6);
    EXPECT_NEAR(e.transform.xPerCrossline, truth.xPerCrossline, 1e-9);
    const AffineFit f = fitAffine(noisy);
    // The RMS of a 2D residual with σ = 0.5 m per axis is σ·√2 ≈ 0.707 m (minus 3 fitted dof).
    EXPECT_NEAR(f.rmsResidual, 0.5 * std::sqrt(2.0), 0.05);
    EXPECT_NEAR(f.transform.yPerInline, truth.yPerInline, 1e-3);
    EXPECT_EQ(f.points, exact.size());
}

TEST(Affine, TracesOnOneLineCannotBeFitted) {
    std::vector<ControlPoint> line;
    for (int xl = 0; xl < 10; ++xl) line.push_back({5.0, double(xl), 25.0 * xl, 0.0});
    EXPECT_THROW(fitAffine(line), Error);
}

TEST(Survey, F3BinSizeRotationAndCorners) {
    const Survey s = f3Survey();
    const auto bins = s.binSize();
    EXPECT_NEAR(bins[0], 25.0, 0.01);
    EXPECT_NEAR(bins[1], 25.0, 0.01);
    // Inlines run almost due east: atan2(dx, dy) of (23741.05, 663.51) = 88.399°.
    EXPECT_NEAR(s.rotationDegrees(), 88.399, 0.001);
    const auto corners = s.corners();
    EXPECT_EQ(corners[0].il, 100);
    EXPECT_EQ(corners[2].xl, 1250);
    EXPECT_NEAR(corners[2].xy.x, kF3c.x, 1e-6);
    EXPECT_NEAR(corners[1].xy.y, kF3b.y, 1e-6);
}

TEST(SurveyJson, RoundTripIsExact) {
    const Survey s = f3Survey();
    const auto path = test::scratchDir() / "survey.json";
    saveSurvey(path, s);
    EXPECT_EQ(loadSurvey(path), s);
    Survey noCrs = s;
    noCrs.epsg.reset();
    EXPECT_EQ(surveyFromJson(toJson(noCrs)), noCrs);
}

TEST(SurveyJson, BadDefinitionsNameTheFileAndProblem) {
    nlohmann::json j = toJson(f3Survey());
    j.erase("inlines");
    try {
        surveyFromJson(j, "my/survey.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "my/survey.json: missing field 'inlines'");
    }
    j = toJson(f3Survey());
    j["z"]["step"] = "four";
    EXPECT_THROW(surveyFromJson(j, "s.json"), Error);
    const auto path = test::scratchDir() / "broken.json";
    writeFileAtomically(path, "{\"name\": ");
    EXPECT_THROW(loadSurvey(path), Error);
}

TEST(SurveyJson, OutOfRangeIntegersAreErrorsNotUndefinedBehaviour) {
    // Found by fuzzing the project loader: 1e53 as a line number was converted to int unchecked.
    for (const nlohmann::json& bad :
         {nlohmann::json(1e53), nlohmann::json(2.5), nlohmann::json(-3e9)}) {
        nlohmann::json j = toJson(f3Survey());
        j["inlines"]["last"] = bad;
        try {
            surveyFromJson(j, "s.json");
            FAIL() << bad.dump();
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("must be an integer in range"), std::string::npos)
                << e.what();
        }
    }
    // The widest range of ints: its span is computed in 64 bits, and 2^32 lines are refused.
    nlohmann::json j = toJson(f3Survey());
    j["inlines"] = {{"first", -2147483647 - 1}, {"last", 2147483647}, {"step", 1}};
    try {
        surveyFromJson(j, "s.json");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("more than 10 million lines"), std::string::npos)
            << e.what();
    }
}
