#pragma once

#include "penumbra/data/Export.h"

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

namespace penumbra {

// A range of line numbers first, first + step, ..., last with step > 0. Volumes are always stored
// with increasing line numbers; importers reorder files whose lines decrease.
struct PENUMBRA_DATA_EXPORT LineRange {
    int first = 1;
    int last = 1;
    int step = 1;

    // 64-bit arithmetic: line numbers come from file headers and may be anything.
    int count() const { return static_cast<int>((int64_t(last) - first) / step + 1); }
    bool contains(int line) const {
        return line >= first && line <= last && (int64_t(line) - first) % step == 0;
    }
    // 0-based index of a line number (fractional for positions between lines).
    double indexOf(double line) const { return (line - first) / step; }
    double lineAt(double index) const { return first + index * step; }
    bool operator==(const LineRange&) const = default;
};

enum class ZDomain { Time, Depth };
enum class ZUnit { Milliseconds, Metres, Feet };

PENUMBRA_DATA_EXPORT const char* toString(ZDomain domain);
PENUMBRA_DATA_EXPORT const char* toString(ZUnit unit);

// The vertical axis: sample k sits at start + k · step, in `unit`.
struct PENUMBRA_DATA_EXPORT ZAxis {
    ZDomain domain = ZDomain::Time;
    ZUnit unit = ZUnit::Milliseconds;
    double start = 0.0;
    double step = 4.0;
    int count = 1;

    double valueAt(double sampleIndex) const { return start + sampleIndex * step; }
    double indexOf(double z) const { return (z - start) / step; }
    double last() const { return valueAt(count - 1); }
    bool operator==(const ZAxis&) const = default;
};

struct PENUMBRA_DATA_EXPORT XY {
    double x = 0.0;
    double y = 0.0;
};

// Fractional inline / crossline numbers.
struct PENUMBRA_DATA_EXPORT InlineCrossline {
    double il = 0.0;
    double xl = 0.0;
};

// One bin whose map position is known: inline, crossline (line numbers) and projected X/Y.
struct PENUMBRA_DATA_EXPORT ControlPoint {
    double il = 0.0;
    double xl = 0.0;
    double x = 0.0;
    double y = 0.0;
};

// x = x0 + xPerInline · il + xPerCrossline · xl, and likewise y, with il/xl as line numbers.
struct PENUMBRA_DATA_EXPORT AffineTransform {
    double x0 = 0.0, xPerInline = 0.0, xPerCrossline = 1.0;
    double y0 = 0.0, yPerInline = 1.0, yPerCrossline = 0.0;

    // Exact fit through three bins, as in OpendTect's survey setup: two points on one inline and a
    // third off it. Throws penumbra::Error if the points are collinear in IL/XL.
    static AffineTransform fromThreePoints(const ControlPoint& a, const ControlPoint& b,
                                           const ControlPoint& c);

    XY toXY(double il, double xl) const;
    XY toXY(InlineCrossline p) const { return toXY(p.il, p.xl); }
    // The inverse: map X/Y to fractional inline/crossline numbers.
    InlineCrossline toInlineCrossline(double x, double y) const;
    double determinant() const { return xPerInline * yPerCrossline - xPerCrossline * yPerInline; }
    bool operator==(const AffineTransform&) const = default;
};

struct PENUMBRA_DATA_EXPORT AffineFit {
    AffineTransform transform;
    double rmsResidual = 0.0;  // in CRS units (metres for UTM), over all points
    double maxResidual = 0.0;
    std::size_t points = 0;
};

// Least-squares fit of the affine transform to many bins (e.g. every trace header). Needs at
// least three points not all on one line.
PENUMBRA_DATA_EXPORT AffineFit fitAffine(std::span<const ControlPoint> points);

// The same fit in two passes over points that are not kept (a survey of 10⁸ traces): add() each
// point, solve(), then measure() each point again for the residuals. Sums are taken from the
// first point, so the normal equations keep their digits for coordinates of ~1e6.
class PENUMBRA_DATA_EXPORT AffineFitter {
  public:
    void add(const ControlPoint& p);
    // Throws penumbra::Error for fewer than three points, or all on one line.
    void solve();
    void measure(const ControlPoint& p);
    const AffineFit& fit() const { return fit_; }  // rmsResidual over the points measured

  private:
    ControlPoint origin_;
    double n_ = 0, si_ = 0, sj_ = 0, sx_ = 0, sy_ = 0;
    double sii_ = 0, sij_ = 0, sjj_ = 0, six_ = 0, sjx_ = 0, siy_ = 0, sjy_ = 0;
    double squaredResiduals_ = 0, measured_ = 0;
    AffineFit fit_;
};

// Root-mean-square distance between the transform's prediction and the points' X/Y.
PENUMBRA_DATA_EXPORT double rmsResidual(const AffineTransform& transform,
                                        std::span<const ControlPoint> points);

// Trace-header byte positions (1-based, as in the SEG-Y standard).
struct PENUMBRA_DATA_EXPORT HeaderBytes {
    int inlineNumber = 189;
    int crosslineNumber = 193;
    int cdpX = 181;
    int cdpY = 185;
    int coordinateScalar = 71;
    bool operator==(const HeaderBytes&) const = default;
};

struct PENUMBRA_DATA_EXPORT SurveyCorner {
    int il = 0;
    int xl = 0;
    XY xy;
};

// The geometry of a 3D post-stack survey.
struct PENUMBRA_DATA_EXPORT Survey {
    std::string name;
    LineRange inlines;
    LineRange crosslines;
    ZAxis z;
    AffineTransform transform;
    double fitRms = 0.0;      // residual of the transform fit, in CRS units
    std::optional<int> epsg;  // projected CRS of X/Y; none: X/Y only
    HeaderBytes headerBytes;

    // Azimuth, clockwise from grid north in [0, 360), of the direction along an inline
    // (increasing crossline number); the same convention as segyio's segy_rotation_cw.
    double rotationDegrees() const;
    // Distance between adjacent inlines and between adjacent crosslines, in CRS units.
    std::array<double, 2> binSize() const;
    // (first IL, first XL), (first IL, last XL), (last IL, last XL), (last IL, first XL).
    std::array<SurveyCorner, 4> corners() const;

    // 0-based volume indices <-> line numbers.
    InlineCrossline linesAt(double ilIndex, double xlIndex) const {
        return {inlines.lineAt(ilIndex), crosslines.lineAt(xlIndex)};
    }
    bool operator==(const Survey&) const = default;
};

}  // namespace penumbra
