#include "penumbra/survey/Survey.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "penumbra/core/Error.h"

namespace penumbra {

const char* toString(ZDomain domain) {
    return domain == ZDomain::Time ? "time" : "depth";
}

const char* toString(ZUnit unit) {
    switch (unit) {
        case ZUnit::Milliseconds:
            return "ms";
        case ZUnit::Metres:
            return "m";
        case ZUnit::Feet:
            return "ft";
    }
    return "?";
}

AffineTransform AffineTransform::fromThreePoints(const ControlPoint& a, const ControlPoint& b,
                                                 const ControlPoint& c) {
    // Solve [x y] = [1 il xl] · M using differences from point a.
    const double dil1 = b.il - a.il, dxl1 = b.xl - a.xl;
    const double dil2 = c.il - a.il, dxl2 = c.xl - a.xl;
    const double det = dil1 * dxl2 - dxl1 * dil2;
    const double scale =
        std::max({std::abs(dil1), std::abs(dxl1), std::abs(dil2), std::abs(dxl2), 1.0});
    if (std::abs(det) < 1e-9 * scale * scale)
        throw Error(
            "the three survey points lie on one line in inline/crossline; pick a third point off "
            "the line");
    auto solve = [&](double d1, double d2, double& perIl, double& perXl) {
        perIl = (d1 * dxl2 - dxl1 * d2) / det;
        perXl = (dil1 * d2 - d1 * dil2) / det;
    };
    AffineTransform t;
    solve(b.x - a.x, c.x - a.x, t.xPerInline, t.xPerCrossline);
    solve(b.y - a.y, c.y - a.y, t.yPerInline, t.yPerCrossline);
    t.x0 = a.x - t.xPerInline * a.il - t.xPerCrossline * a.xl;
    t.y0 = a.y - t.yPerInline * a.il - t.yPerCrossline * a.xl;
    return t;
}

XY AffineTransform::toXY(double il, double xl) const {
    return {x0 + xPerInline * il + xPerCrossline * xl, y0 + yPerInline * il + yPerCrossline * xl};
}

InlineCrossline AffineTransform::toInlineCrossline(double x, double y) const {
    const double det = determinant();
    if (det == 0.0) throw Error("survey transform is degenerate and cannot be inverted");
    const double dx = x - x0, dy = y - y0;
    return {(yPerCrossline * dx - xPerCrossline * dy) / det,
            (xPerInline * dy - yPerInline * dx) / det};
}

double rmsResidual(const AffineTransform& transform, std::span<const ControlPoint> points) {
    if (points.empty()) return 0.0;
    double sum = 0.0;
    for (const auto& p : points) {
        const XY q = transform.toXY(p.il, p.xl);
        sum += (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
    }
    return std::sqrt(sum / static_cast<double>(points.size()));
}

AffineFit fitAffine(std::span<const ControlPoint> points) {
    if (points.size() < 3)
        throw Error("at least three traces are needed to fit the survey transform");
    // Centre everything first: survey coordinates are ~1e6 and line numbers ~1e3, and the normal
    // equations would otherwise lose most of their digits.
    double mil = 0, mxl = 0, mx = 0, my = 0;
    for (const auto& p : points) {
        mil += p.il;
        mxl += p.xl;
        mx += p.x;
        my += p.y;
    }
    const auto n = static_cast<double>(points.size());
    mil /= n, mxl /= n, mx /= n, my /= n;
    double sii = 0, sij = 0, sjj = 0, six = 0, sjx = 0, siy = 0, sjy = 0;
    for (const auto& p : points) {
        const double i = p.il - mil, j = p.xl - mxl, x = p.x - mx, y = p.y - my;
        sii += i * i, sij += i * j, sjj += j * j;
        six += i * x, sjx += j * x, siy += i * y, sjy += j * y;
    }
    const double det = sii * sjj - sij * sij;
    if (!(det > 1e-9 * std::max(sii * sjj, 1.0)))
        throw Error(
            "all traces lie on one line: the survey transform cannot be fitted (is this a 2D "
            "line?)");
    AffineFit fit;
    AffineTransform& t = fit.transform;
    t.xPerInline = (six * sjj - sjx * sij) / det;
    t.xPerCrossline = (sjx * sii - six * sij) / det;
    t.yPerInline = (siy * sjj - sjy * sij) / det;
    t.yPerCrossline = (sjy * sii - siy * sij) / det;
    t.x0 = mx - t.xPerInline * mil - t.xPerCrossline * mxl;
    t.y0 = my - t.yPerInline * mil - t.yPerCrossline * mxl;
    fit.points = points.size();
    double sum = 0.0;
    for (const auto& p : points) {
        const XY q = t.toXY(p.il, p.xl);
        const double d2 = (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
        sum += d2;
        fit.maxResidual = std::max(fit.maxResidual, std::sqrt(d2));
    }
    fit.rmsResidual = std::sqrt(sum / n);
    return fit;
}

double Survey::rotationDegrees() const {
    // Direction along an inline = increasing crossline number.
    const double east = transform.xPerCrossline, north = transform.yPerCrossline;
    double degrees = std::atan2(east, north) * 180.0 / std::numbers::pi;
    if (degrees < 0.0) degrees += 360.0;
    return degrees;
}

std::array<double, 2> Survey::binSize() const {
    const double il = std::hypot(transform.xPerInline, transform.yPerInline) * inlines.step;
    const double xl =
        std::hypot(transform.xPerCrossline, transform.yPerCrossline) * crosslines.step;
    return {il, xl};
}

std::array<SurveyCorner, 4> Survey::corners() const {
    auto corner = [&](int il, int xl) { return SurveyCorner{il, xl, transform.toXY(il, xl)}; };
    return {corner(inlines.first, crosslines.first), corner(inlines.first, crosslines.last),
            corner(inlines.last, crosslines.last), corner(inlines.last, crosslines.first)};
}

}  // namespace penumbra
