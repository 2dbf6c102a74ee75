#include <gtest/gtest.h>

#include "TestSupport.h"
#include "penumbra/core/Error.h"
#include "penumbra/tf/TransferFunction.h"

using namespace penumbra;

TEST(TransferFunction, PiecewiseLinearColourAndOpacity) {
    TransferFunction tf;
    tf.valueMin = -2.0;
    tf.valueMax = 2.0;
    tf.colors = {{0.0, 0, 0, 1}, {1.0, 1, 0, 0}};
    tf.opacity = {{0.0, 0.0f}, {0.5, 1.0f}, {1.0, 0.2f}};
    const Rgba mid = tf.evaluate(0.0);
    EXPECT_FLOAT_EQ(mid[0], 0.5f);
    EXPECT_FLOAT_EQ(mid[2], 0.5f);
    EXPECT_FLOAT_EQ(mid[3], 1.0f);
    EXPECT_FLOAT_EQ(tf.evaluate(1.0)[3], 0.6f);   // halfway from 1.0 to 0.2
    EXPECT_FLOAT_EQ(tf.evaluate(-5.0)[3], 0.0f);  // clamped below
    EXPECT_FLOAT_EQ(tf.evaluate(9.0)[0], 1.0f);   // clamped above
}

TEST(TransferFunction, TablesSampleTheRangeAndTheCodes) {
    TransferFunction tf = TransferFunction::gray(1.0);
    const auto table = tf.table(5);
    ASSERT_EQ(table.size(), 5u);
    EXPECT_FLOAT_EQ(table[2][0], 0.5f);
    // Codes of a volume whose code c means −1 + c · 2/255: code 255 is +1 → white.
    const auto codes = tf.tableForCodes(-1.0, 2.0 / 255.0);
    ASSERT_EQ(codes.size(), 256u);
    EXPECT_FLOAT_EQ(codes[255][0], 1.0f);
    EXPECT_FLOAT_EQ(codes[0][0], 0.0f);
}

TEST(TransferFunction, HideZeroPresetIsTransparentNearZero) {
    const TransferFunction tf = TransferFunction::seismicHideZero(100.0);
    EXPECT_FLOAT_EQ(tf.evaluate(0.0)[3], 0.0f);
    EXPECT_FLOAT_EQ(tf.evaluate(15.0)[3], 0.0f);
    EXPECT_GT(tf.evaluate(30.0)[3], 0.0f);
    EXPECT_GT(tf.evaluate(100.0)[3], 0.8f);
    EXPECT_GT(tf.evaluate(-100.0)[3], 0.8f);
    // Red for positive, blue for negative.
    EXPECT_GT(tf.evaluate(80.0)[0], tf.evaluate(80.0)[2]);
    EXPECT_GT(tf.evaluate(-80.0)[2], tf.evaluate(-80.0)[0]);
    EXPECT_THROW(TransferFunction::preset("rainbow", 1.0), Error);
}

TEST(TransferFunction, JsonRoundTripIsExact) {
    TransferFunction tf = TransferFunction::seismicHideZero(1234.5);
    tf.opacity[2].opacity = 0.123f;
    const auto path = test::scratchDir() / "tf.json";
    saveTransferFunction(path, tf);
    EXPECT_EQ(loadTransferFunction(path), tf);
}

TEST(TransferFunction, MalformedJsonIsRejected) {
    auto j = toJson(TransferFunction::gray(1.0));
    j["opacity"] = nlohmann::json::array();
    EXPECT_THROW(transferFunctionFromJson(j, "x.json"), Error);
    j = toJson(TransferFunction::gray(1.0));
    j["version"] = 7;
    EXPECT_THROW(transferFunctionFromJson(j, "x.json"), Error);
    j = toJson(TransferFunction::gray(1.0));
    j["colors"][0][1] = 3.0;
    EXPECT_THROW(transferFunctionFromJson(j, "x.json"), Error);
}
