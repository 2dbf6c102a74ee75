#pragma once

// An independent route from ED50 / UTM 31N (EPSG:23031) to WGS 84, for the tests that check
// PROJ's answer: GeographicLib's transverse Mercator on the International 1924 ellipsoid (ED50's)
// gives ED50 lat/lon; the EPSG:1133 three-parameter shift ED50 → WGS 84 (dX −87, dY −98,
// dZ −121 m) is then applied through geocentric coordinates. PROJ uses a more accurate
// transformation where it has one, so the two agree to a few metres, not exactly.
#include <GeographicLib/Geocentric.hpp>
#include <GeographicLib/TransverseMercator.hpp>

#include "penumbra/survey/Geodesy.h"

namespace penumbra::test {

inline LatLon referenceEd50Utm31ToWgs84(XY xy, bool applyDatumShift = true) {
    const GeographicLib::TransverseMercator tm(6378388.0, 1.0 / 297.0, 0.9996);
    double lat = 0, lon = 0;
    tm.Reverse(3.0, xy.x - 500000.0, xy.y, lat, lon);
    if (!applyDatumShift) return {lat, lon};
    const GeographicLib::Geocentric ed50(6378388.0, 1.0 / 297.0);
    double X, Y, Z;
    ed50.Forward(lat, lon, 0.0, X, Y, Z);
    double h;
    GeographicLib::Geocentric::WGS84().Reverse(X - 87.0, Y - 98.0, Z - 121.0, lat, lon, h);
    return {lat, lon};
}

}  // namespace penumbra::test
