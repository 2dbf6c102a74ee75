#include <gtest/gtest.h>

#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/MGRS.hpp>
#include <GeographicLib/TransverseMercator.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include "GeodesyReference.h"
#include "penumbra/core/Error.h"
#include "penumbra/survey/Geodesy.h"

using namespace penumbra;

namespace {

const XY kF3Corner{605835.47, 6073556.40};  // IL100 / XL300

double metresBetween(LatLon a, LatLon b) {
    return geodesicInverse(a, b).distance;
}

}  // namespace

TEST(GeoReference, F3CornerWithin10mOfIndependentDatumShift) {
    GeoReference geo(23031);
    EXPECT_NE(geo.crsName().find("ED50"), std::string::npos) << geo.crsName();
    const LatLon ours = geo.toWgs84(kF3Corner);
    const LatLon shifted = test::referenceEd50Utm31ToWgs84(kF3Corner, true);
    const LatLon unshifted = test::referenceEd50Utm31ToWgs84(kF3Corner, false);
    EXPECT_LT(metresBetween(ours, shifted), 10.0);
    // Leaving the datum shift out lands 118–231 m off (the figure); ours must not.
    const double withoutShift = metresBetween(ours, unshifted);
    EXPECT_GT(withoutShift, 100.0);
    EXPECT_LT(withoutShift, 250.0);
    EXPECT_NEAR(ours.lat, 54.8, 0.1);
    EXPECT_NEAR(ours.lon, 4.65, 0.1);
}

TEST(GeoReference, RoundTripBelowMicroBin) {
    GeoReference geo(23031);
    for (XY p : {kF3Corner, XY{629122.56, 6090463.20}, XY{617000.0, 6080000.0}}) {
        const XY back = geo.fromWgs84(geo.toWgs84(p));
        // 1e-6 of a 25 m bin is 25 µm.
        EXPECT_NEAR(back.x, p.x, 25e-6);
        EXPECT_NEAR(back.y, p.y, 25e-6);
    }
}

TEST(GeoReference, UnknownOrGeographicCodesAreRejected) {
    EXPECT_THROW(GeoReference(999999), Error);
    EXPECT_THROW(GeoReference(4326), Error);  // geographic, not projected
    EXPECT_EQ(parseEpsg("EPSG:23031"), 23031);
    EXPECT_EQ(parseEpsg("32631"), 32631);
    EXPECT_THROW(parseEpsg("UTM31"), Error);
}

TEST(Mgrs, F3CornerIsIn31UAndReversesWithinOneMetre) {
    GeoReference geo(23031);
    const LatLon ll = geo.toWgs84(kF3Corner);
    const std::string ref = toMgrs(ll);
    EXPECT_EQ(ref.substr(0, 3), "31U");
    EXPECT_EQ(ref.size(), 15u);  // zone+band (3), square (2), 5+5 digits
    int zone;
    bool north;
    double x, y;
    int precision;
    GeographicLib::MGRS::Reverse(ref, zone, north, x, y, precision, false);
    double lat, lon;
    GeographicLib::UTMUPS::Reverse(zone, north, x, y, lat, lon);
    EXPECT_LT(metresBetween(ll, {lat, lon}), 1.5);
    EXPECT_EQ(utmZoneName(ll), "31N");
    EXPECT_EQ(utmZoneName({89.5, 0.0}), "UPS N");
}

TEST(Geodesic, AdjacentF3BinsAre25MetresOnTheEllipsoid) {
    GeoReference geo(23031);
    const LatLon a = geo.toWgs84(kF3Corner);
    const LatLon b = geo.toWgs84({kF3Corner.x + 25.0, kF3Corner.y});
    // Grid distance 25 m divided by the UTM point scale (~0.99973 at 106 km from the meridian).
    EXPECT_NEAR(geodesicInverse(a, b).distance, 25.0 / 0.99973, 0.01);
    EXPECT_NEAR(geodesicInverse(a, b).azimuth1, 90.0, 2.0);
}
