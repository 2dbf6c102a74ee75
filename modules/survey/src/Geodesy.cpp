#include "penumbra/survey/Geodesy.h"

#include <proj.h>
#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/MGRS.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <cctype>
#include <cmath>
#include <mutex>

#include "penumbra/core/Error.h"

namespace penumbra {

struct GeoReference::Impl {
    PJ_CONTEXT* context = nullptr;
    PJ* toGeographic = nullptr;  // normalised: x = lon, y = lat
    mutable std::mutex mutex;    // a PJ object must not be used from two threads at once

    ~Impl() {
        if (toGeographic) proj_destroy(toGeographic);
        if (context) proj_context_destroy(context);
    }
};

GeoReference::GeoReference(int epsg) : impl_(std::make_unique<Impl>()), epsg_(epsg) {
    const std::string code = "EPSG:" + std::to_string(epsg);
    impl_->context = proj_context_create();
    if (!impl_->context) throw Error("PROJ could not be initialised");
    proj_log_level(impl_->context, PJ_LOG_NONE);
    PJ* crs = proj_create(impl_->context, code.c_str());
    if (!crs) throw Error(code + " is not a CRS known to PROJ");
    const PJ_TYPE type = proj_get_type(crs);
    name_ = proj_get_name(crs) ? proj_get_name(crs) : code;
    proj_destroy(crs);
    if (type != PJ_TYPE_PROJECTED_CRS)
        throw Error(code + " (" + name_ + ") is not a projected CRS; survey X/Y need one");
    PJ* operation = proj_create_crs_to_crs(impl_->context, code.c_str(), "EPSG:4326", nullptr);
    if (!operation) throw Error("PROJ found no transformation from " + code + " to WGS 84");
    impl_->toGeographic = proj_normalize_for_visualization(impl_->context, operation);
    proj_destroy(operation);
    if (!impl_->toGeographic) throw Error("PROJ could not normalise the transformation of " + code);
    const PJ_PROJ_INFO info = proj_pj_info(impl_->toGeographic);
    const char* opName = proj_get_name(impl_->toGeographic);
    operation_ = opName && *opName ? opName : (info.description ? info.description : "");
}

GeoReference::~GeoReference() = default;

LatLon GeoReference::toWgs84(XY xy) const {
    std::lock_guard lock(impl_->mutex);
    const PJ_COORD out = proj_trans(impl_->toGeographic, PJ_FWD, proj_coord(xy.x, xy.y, 0, 0));
    if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL)
        throw Error("X/Y (" + std::to_string(xy.x) + ", " + std::to_string(xy.y) +
                    ") cannot be converted to latitude/longitude");
    return {out.xy.y, out.xy.x};
}

XY GeoReference::fromWgs84(LatLon ll) const {
    PJ_COORD out;
    {
        std::lock_guard lock(impl_->mutex);
        out = proj_trans(impl_->toGeographic, PJ_INV, proj_coord(ll.lon, ll.lat, 0, 0));
    }
    if (!std::isfinite(out.xy.x) || !std::isfinite(out.xy.y) || out.xy.x == HUGE_VAL)
        throw Error("latitude/longitude cannot be converted to the survey CRS");
    // A 2D datum shift is not exactly invertible: the forward leg puts the point at height 0 on
    // the source ellipsoid, the inverse at height 0 on WGS 84, which differ by tens of metres and
    // move the result by about half a millimetre. Newton steps on the forward transform make
    // fromWgs84 the exact inverse of toWgs84 (to ~1e-9 m).
    XY xy{out.xy.x, out.xy.y};
    for (int iteration = 0; iteration < 4; ++iteration) {
        const LatLon f = toWgs84(xy);
        const LatLon fx = toWgs84({xy.x + 1.0, xy.y});
        const LatLon fy = toWgs84({xy.x, xy.y + 1.0});
        const double a = fx.lat - f.lat, b = fy.lat - f.lat;  // d lat / d x, d lat / d y
        const double c = fx.lon - f.lon, d = fy.lon - f.lon;
        const double det = a * d - b * c;
        if (det == 0.0) break;
        const double dLat = ll.lat - f.lat, dLon = ll.lon - f.lon;
        const double stepX = (d * dLat - b * dLon) / det;
        const double stepY = (a * dLon - c * dLat) / det;
        xy.x += stepX;
        xy.y += stepY;
        if (std::abs(stepX) + std::abs(stepY) < 1e-9) break;
    }
    return xy;
}

int parseEpsg(const std::string& text) {
    std::string digits = text;
    if (digits.size() > 5 && (digits.rfind("EPSG:", 0) == 0 || digits.rfind("epsg:", 0) == 0))
        digits = digits.substr(5);
    if (digits.empty() || digits.size() > 6 ||
        !std::all_of(digits.begin(), digits.end(), [](unsigned char c) { return std::isdigit(c); }))
        throw Error("'" + text + "' is not an EPSG code (expected e.g. EPSG:23031)");
    return std::stoi(digits);
}

std::string toMgrs(LatLon ll, int precision) {
    try {
        int zone = 0;
        bool north = true;
        double x = 0, y = 0;
        GeographicLib::UTMUPS::Forward(ll.lat, ll.lon, zone, north, x, y);
        std::string reference;
        GeographicLib::MGRS::Forward(zone, north, x, y, ll.lat, precision, reference);
        return reference;
    } catch (const GeographicLib::GeographicErr& e) {
        throw Error(std::string("MGRS: ") + e.what());
    }
}

std::string utmZoneName(LatLon ll) {
    try {
        int zone = 0;
        bool north = true;
        double x = 0, y = 0;
        GeographicLib::UTMUPS::Forward(ll.lat, ll.lon, zone, north, x, y);
        if (zone == GeographicLib::UTMUPS::UPS) return north ? "UPS N" : "UPS S";
        return std::to_string(zone) + (north ? "N" : "S");
    } catch (const GeographicLib::GeographicErr& e) {
        throw Error(std::string("UTM: ") + e.what());
    }
}

Geodesic geodesicInverse(LatLon a, LatLon b) {
    Geodesic g;
    GeographicLib::Geodesic::WGS84().Inverse(a.lat, a.lon, b.lat, b.lon, g.distance, g.azimuth1,
                                             g.azimuth2);
    return g;
}

}  // namespace penumbra
