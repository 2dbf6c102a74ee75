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
    AffineFitter fitter;
    for (const auto& p : points) fitter.add(p);
    fitter.solve();
    for (const auto& p : points) fitter.measure(p);
    return fitter.fit();
}

void AffineFitter::add(const ControlPoint& p) {
    if (n_ == 0) origin_ = p;
    const double i = p.il - origin_.il, j = p.xl - origin_.xl, x = p.x - origin_.x,
                 y = p.y - origin_.y;
    n_ += 1;
    si_ += i, sj_ += j, sx_ += x, sy_ += y;
    sii_ += i * i, sij_ += i * j, sjj_ += j * j;
    six_ += i * x, sjx_ += j * x, siy_ += i * y, sjy_ += j * y;
}

void AffineFitter::solve() {
    if (n_ < 3) throw Error("at least three traces are needed to fit the survey transform");
    // Centred sums: coordinates are ~1e6 and line numbers ~1e3; taken from the first point, the
    // means are within the survey's extent and the subtraction loses few digits.
    const double mi = si_ / n_, mj = sj_ / n_, mx = sx_ / n_, my = sy_ / n_;
    const double sii = sii_ - n_ * mi * mi, sij = sij_ - n_ * mi * mj, sjj = sjj_ - n_ * mj * mj;
    const double six = six_ - n_ * mi * mx, sjx = sjx_ - n_ * mj * mx;
    const double siy = siy_ - n_ * mi * my, sjy = sjy_ - n_ * mj * my;
    const double det = sii * sjj - sij * sij;
    if (!(det > 1e-9 * std::max(sii * sjj, 1.0)))
        throw Error(
            "all traces lie on one line: the survey transform cannot be fitted (is this a 2D "
            "line?)");
    AffineTransform& t = fit_.transform;
    t.xPerInline = (six * sjj - sjx * sij) / det;
    t.xPerCrossline = (sjx * sii - six * sij) / det;
    t.yPerInline = (siy * sjj - sjy * sij) / det;
    t.yPerCrossline = (sjy * sii - siy * sij) / det;
    const double mil = origin_.il + mi, mxl = origin_.xl + mj;
    t.x0 = origin_.x + mx - t.xPerInline * mil - t.xPerCrossline * mxl;
    t.y0 = origin_.y + my - t.yPerInline * mil - t.yPerCrossline * mxl;
    fit_.points = static_cast<std::size_t>(n_);
}

void AffineFitter::measure(const ControlPoint& p) {
    const XY q = fit_.transform.toXY(p.il, p.xl);
    const double d2 = (q.x - p.x) * (q.x - p.x) + (q.y - p.y) * (q.y - p.y);
    squaredResiduals_ += d2;
    measured_ += 1;
    fit_.maxResidual = std::max(fit_.maxResidual, std::sqrt(d2));
    fit_.rmsResidual = std::sqrt(squaredResiduals_ / measured_);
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
