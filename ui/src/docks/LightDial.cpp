#include "docks/LightDial.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace penumbra::ui {
namespace {

constexpr double kRadians = std::numbers::pi / 180.0;

}  // namespace

LightDial::LightDial(QWidget* parent) : QWidget(parent) {
    setObjectName(QStringLiteral("lightDial"));
    setMouseTracking(false);
    setCursor(Qt::CrossCursor);
    setToolTip(
        tr("Drag the sun. Fixed to the survey: north up, the rim the horizon. Following "
           "the view: the centre is the headlight."));
}

void LightDial::setLight(const ProjectLight& light) {
    if (light == light_) return;
    light_ = light;
    update();
}

void LightDial::setMaxTiltDegrees(double degrees) {
    maxTilt_ = degrees;
    update();
}

void LightDial::setAllowed(std::function<bool(const ProjectLight&)> allowed) {
    allowed_ = std::move(allowed);
    update();
}

QPointF LightDial::centre() const {
    return QPointF(width() / 2.0, height() / 2.0);
}

double LightDial::radius() const {
    return std::max(10.0, std::min(width(), height()) / 2.0 - 12.0);
}

QPointF LightDial::toWidget(const ProjectLight& l) const {
    const double a = l.azimuthDegrees * kRadians, e = l.elevationDegrees * kRadians;
    if (l.frame == LightFrame::Survey) {
        const double r = radius() * (90.0 - l.elevationDegrees) / 90.0;
        return centre() + QPointF(r * std::sin(a), -r * std::cos(a));
    }
    // The eye-space light's x and y: (sin a cos e, sin e); up on screen is +y.
    return centre() + radius() * QPointF(std::sin(a) * std::cos(e), -std::sin(e));
}

ProjectLight LightDial::lightAt(QPointF position) const {
    ProjectLight l;
    l.frame = light_.frame;
    const QPointF d = (position - centre()) / radius();
    if (l.frame == LightFrame::Survey) {
        const double r = std::min(1.0, std::hypot(d.x(), d.y()));
        double azimuth = std::atan2(d.x(), -d.y()) / kRadians;
        if (azimuth < 0.0) azimuth += 360.0;
        l.azimuthDegrees = r > 0.0 ? std::fmod(std::round(azimuth * 10.0) / 10.0, 360.0) : 0.0;
        l.elevationDegrees = std::round(900.0 * (1.0 - r)) / 10.0;
        return l;
    }
    double x = d.x(), y = -d.y();
    const double r = std::hypot(x, y);
    if (r > 1.0) x /= r, y /= r;
    const double z = std::sqrt(std::max(0.0, 1.0 - x * x - y * y));
    l.azimuthDegrees = std::round(std::atan2(x, z) / kRadians * 10.0) / 10.0;
    l.elevationDegrees = std::round(std::asin(std::clamp(y, -1.0, 1.0)) / kRadians * 10.0) / 10.0;
    return l;
}

void LightDial::paintEvent(QPaintEvent*) {
    QPainter p(this);
    p.setRenderHint(QPainter::Antialiasing);
    const QPointF c = centre();
    const double r = radius();
    p.setPen(QPen(palette().color(QPalette::Mid), 1.0));
    p.setBrush(palette().color(QPalette::Base));
    p.drawEllipse(c, r, r);
    const QFontMetricsF fm(font());
    if (light_.frame == LightFrame::Survey) {
        // The suns the renderer would move from this view, shaded: cells of 10° of azimuth and
        // of elevation, tested at their centres.
        if (allowed_) {
            p.setPen(Qt::NoPen);
            QColor shade = palette().color(QPalette::Mid);
            shade.setAlpha(110);
            p.setBrush(shade);
            for (int e = 0; e < 90; e += 10)
                for (int a = 0; a < 360; a += 10) {
                    if (allowed({LightFrame::Survey, a + 5.0, e + 5.0})) continue;
                    QPainterPath cell;
                    const double outer = r * (90.0 - e) / 90.0, inner = r * (80.0 - e) / 90.0;
                    const QRectF outerBox(c.x() - outer, c.y() - outer, 2 * outer, 2 * outer);
                    const QRectF innerBox(c.x() - inner, c.y() - inner, 2 * inner, 2 * inner);
                    // Qt's angles run counter-clockwise from 3 o'clock; azimuth clockwise from 12.
                    cell.arcMoveTo(outerBox, 90.0 - a);
                    cell.arcTo(outerBox, 90.0 - a, -10.0);
                    cell.arcTo(innerBox, 80.0 - a, 10.0);
                    cell.closeSubpath();
                    p.drawPath(cell);
                }
        }
        // Elevation rings at 30° and 60°, and the cardinal points.
        p.setPen(QPen(palette().color(QPalette::Mid), 1.0));
        p.setBrush(Qt::NoBrush);
        for (double e : {30.0, 60.0})
            p.drawEllipse(c, r * (90.0 - e) / 90.0, r * (90.0 - e) / 90.0);
        const QString names[4] = {tr("N"), tr("E"), tr("S"), tr("W")};
        for (int i = 0; i < 4; ++i) {
            const double a = i * 90.0 * kRadians;
            const QPointF at = c + (r + 7.0) * QPointF(std::sin(a), -std::cos(a));
            const QRectF box(at.x() - 8.0, at.y() - fm.height() / 2.0, 16.0, fm.height());
            p.setPen(palette().color(QPalette::WindowText));
            p.drawText(box, Qt::AlignCenter, names[i]);
        }
    } else {
        // The view's axis and the ring of the greatest tilt the cone allows.
        p.setPen(QPen(palette().color(QPalette::Mid), 1.0, Qt::DotLine));
        p.drawLine(c - QPointF(r, 0), c + QPointF(r, 0));
        p.drawLine(c - QPointF(0, r), c + QPointF(0, r));
        const double ring = r * std::sin(maxTilt_ * kRadians);
        p.setPen(QPen(palette().color(QPalette::Highlight), 1.0, Qt::DashLine));
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(c, ring, ring);
    }
    const QPointF sun = toWidget(light_);
    p.setPen(QPen(QColor(120, 80, 0), 1.0));
    p.setBrush(QColor(255, 200, 40));
    p.drawEllipse(sun, 5.5, 5.5);
}

void LightDial::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton) return;
    dragging_ = true;
    emit pressed();
    light_ = lightAt(event->position());
    update();
    emit dragged(light_);
}

void LightDial::mouseMoveEvent(QMouseEvent* event) {
    if (!dragging_) return;
    const ProjectLight next = lightAt(event->position());
    if (next == light_) return;
    light_ = next;
    update();
    emit dragged(light_);
}

void LightDial::mouseReleaseEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || !dragging_) return;
    dragging_ = false;
    emit released();
}

}  // namespace penumbra::ui
