// Contours of a value per trace (marching squares): a plane's contours are its straight level
// lines, of the right length; a saddle gives two separate pieces decided by the cell's mean; no
// contour enters a cell next to an undefined trace.
#include <gtest/gtest.h>

#include <cmath>

#include "penumbra/core/Error.h"
#include "penumbra/horizons/Contours.h"

using namespace penumbra;

TEST(Contours, APlanesContoursAreItsLevelLines) {
    HorizonGrid g(10, 12);  // z = 2·il + 0.5 (not a multiple of the interval anywhere)
    for (int64_t il = 0; il < 10; ++il)
        for (int64_t xl = 0; xl < 12; ++xl) g.set(il, xl, 2.0f * il + 0.5f, HorizonCell::Tracked);
    const auto levels = contourLevels(g, 4.0);
    ASSERT_EQ(levels.size(), 4u);  // 4, 8, 12, 16 within [0.5, 18.5]
    for (const ContourLevel& level : levels) {
        double length = 0.0;
        for (const ContourSegment& s : level.segments) {
            EXPECT_NEAR(s.il0, (level.value - 0.5) / 2.0, 1e-12);
            EXPECT_NEAR(s.il1, (level.value - 0.5) / 2.0, 1e-12);
            length += std::hypot(s.il1 - s.il0, s.xl1 - s.xl0);
        }
        EXPECT_NEAR(length, 11.0, 1e-9) << level.value;  // across all 11 cells of a row
    }
    EXPECT_THROW(contourLevels(g, 0.0), Error);
    EXPECT_THROW(contourLevels(g, std::nan("")), Error);
    EXPECT_THROW(contourLevels(g, 1e-6), Error);  // millions of levels
}

TEST(Contours, ASaddleGivesTwoPiecesDecidedByTheMean) {
    HorizonGrid g(2, 2);
    g.set(0, 0, 0.0f, HorizonCell::Tracked);  // corner 0
    g.set(0, 1, 1.0f, HorizonCell::Tracked);  // corner 1
    g.set(1, 1, 0.2f, HorizonCell::Tracked);  // corner 2
    g.set(1, 0, 1.0f, HorizonCell::Tracked);  // corner 3
    // Mean 0.55 ≥ 0.5: the high corners 1 and 3 stay joined, the contour cuts off 0 and 2.
    const auto levels = contourLevels(g, 0.5);
    ASSERT_EQ(levels.size(), 3u);  // 0, 0.5 and 1, the range's ends crossing nothing
    EXPECT_TRUE(levels[0].segments.empty());
    ASSERT_EQ(levels[1].segments.size(), 2u);
    for (const ContourSegment& s : levels[1].segments) {
        const double il = (s.il0 + s.il1) / 2, xl = (s.xl0 + s.xl1) / 2;
        // Each piece lies near corner (0, 0) or corner (1, 1), not across the middle.
        EXPECT_TRUE((il < 0.5 && xl < 0.5) || (il > 0.5 && xl > 0.5)) << il << "," << xl;
    }
}

TEST(Contours, NoContourNextToAnUndefinedTrace) {
    HorizonGrid g(6, 6);
    for (int64_t il = 0; il < 6; ++il)
        for (int64_t xl = 0; xl < 6; ++xl) g.set(il, xl, float(il + xl), HorizonCell::Tracked);
    g.clear(3, 3);
    for (const ContourLevel& level : contourLevels(g, 1.0))
        for (const ContourSegment& s : level.segments) {
            // Cells (2..3, 2..3) touch the undefined trace: nothing inside them.
            const double il = (s.il0 + s.il1) / 2, xl = (s.xl0 + s.xl1) / 2;
            EXPECT_FALSE(il > 2.0 && il < 4.0 && xl > 2.0 && xl < 4.0) << il << "," << xl;
        }
    EXPECT_DOUBLE_EQ(roundContourInterval(1000, 1500, 10), 50.0);
    EXPECT_DOUBLE_EQ(roundContourInterval(0, 23, 10), 2.5);
}
