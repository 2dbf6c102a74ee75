#pragma once

#include "penumbra/data/Export.h"

#include <memory>
#include <string>

#include "penumbra/survey/Survey.h"

namespace penumbra {

struct PENUMBRA_DATA_EXPORT LatLon {
    double lat = 0.0;  // degrees, WGS84
    double lon = 0.0;
};

// Converts projected X/Y of an EPSG CRS to WGS84 latitude/longitude and back. PROJ does the work,
// including the datum shift (GeographicLib does no datum shifts): e.g. ED50 / UTM 31N
// (EPSG:23031) lands 118–231 m off in the North Sea when the shift is left out.
class PENUMBRA_DATA_EXPORT GeoReference {
  public:
    // Throws penumbra::Error when the code is unknown to PROJ or not a projected CRS.
    explicit GeoReference(int epsg);
    ~GeoReference();
    GeoReference(const GeoReference&) = delete;
    GeoReference& operator=(const GeoReference&) = delete;

    int epsg() const { return epsg_; }
    const std::string& crsName() const { return name_; }
    // PROJ's description of the operation used (names the datum transformation).
    const std::string& operationName() const { return operation_; }

    LatLon toWgs84(XY xy) const;
    XY fromWgs84(LatLon ll) const;

  private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    int epsg_;
    std::string name_;
    std::string operation_;
};

// Parses "EPSG:23031" or "23031". Throws penumbra::Error on anything else.
PENUMBRA_DATA_EXPORT int parseEpsg(const std::string& text);

// GeographicLib: MGRS reference of a WGS84 position, at 1 m precision by default.
PENUMBRA_DATA_EXPORT std::string toMgrs(LatLon ll, int precision = 5);

// GeographicLib: the UTM zone (or UPS) a WGS84 position falls in, e.g. "31N" or "UPS N".
PENUMBRA_DATA_EXPORT std::string utmZoneName(LatLon ll);

// GeographicLib: WGS84 geodesic between two points.
struct PENUMBRA_DATA_EXPORT Geodesic {
    double distance = 0.0;  // metres
    double azimuth1 = 0.0;  // degrees clockwise from north at the first point
    double azimuth2 = 0.0;
};
PENUMBRA_DATA_EXPORT Geodesic geodesicInverse(LatLon a, LatLon b);

}  // namespace penumbra
