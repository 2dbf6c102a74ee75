#include "views/SliceView.h"

#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

#include "penumbra/horizons/Tracker.h"
#include "penumbra/tf/TransferFunction.h"

namespace penumbra::ui {

SliceView::SliceView(SurveySession* session, SliceAxis axis, QWidget* parent)
    : QWidget(parent), session_(session), axis_(axis) {
    setObjectName(QStringLiteral("%1SliceView").arg(axisName(axis)));
    setMinimumSize(160, 120);
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    clip_ = session_->clipAtPercentile(clipPercentile_);
    rebuildColormap();
    connect(session_, &SurveySession::positionChanged, this, &SliceView::onPositionChanged);
    connect(session_, &SurveySession::cursorChanged, this, [this](QObject* source) {
        if (source != this) update();
    });
    for (auto signal : {&SurveySession::horizonsChanged, &SurveySession::horizonDisplayChanged})
        connect(session_, signal, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::horizonChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::activeHorizonChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::pickingEnabledChanged, this, [this](bool on) {
        setCursor(on && axis_ != SliceAxis::Time ? Qt::CrossCursor : Qt::ArrowCursor);
    });
    rebuildImage();
}

SliceAxis SliceView::horizontalAxis() const {
    return axis_ == SliceAxis::Crossline ? SliceAxis::Inline : SliceAxis::Crossline;
}

SliceAxis SliceView::verticalAxis() const {
    return axis_ == SliceAxis::Time ? SliceAxis::Inline : SliceAxis::Time;
}

void SliceView::setColormap(Colormap colormap) {
    if (colormap == colormap_) return;
    colormap_ = colormap;
    rebuildColormap();
    rebuildImage();
}

void SliceView::setClipPercentile(double percentile) {
    percentile = std::clamp(percentile, 0.0, 49.0);
    if (percentile == clipPercentile_) return;
    clipPercentile_ = percentile;
    clip_ = session_->clipAtPercentile(percentile);
    rebuildImage();
}

void SliceView::rebuildColormap() {
    const TransferFunction colors = colormap_ == Colormap::Seismic ? TransferFunction::seismic(1.0)
                                                                   : TransferFunction::gray(1.0);
    for (int i = 0; i < 256; ++i) {
        const auto c = colors.color8(-1.0 + 2.0 * i / 255.0);
        lut_[static_cast<std::size_t>(i)] = qRgb(c[0], c[1], c[2]);
    }
}

void SliceView::rebuildImage() {
    QElapsedTimer timer;
    timer.start();
    const Volume& volume = session_->volume();
    const int index = session_->index(axis_);
    const Slice2D slice = axis_ == SliceAxis::Inline      ? volume.inlineSlice(index)
                          : axis_ == SliceAxis::Crossline ? volume.crosslineSlice(index)
                                                          : volume.timeSlice(index);
    if (image_.width() != slice.width || image_.height() != slice.height)
        image_ = QImage(static_cast<int>(slice.width), static_cast<int>(slice.height),
                        QImage::Format_RGB32);
    const float clip = static_cast<float>(std::max(clip_, 1e-12));
    const float toIndex = 127.5f / clip;
    for (int64_t row = 0; row < slice.height; ++row) {
        auto* line = reinterpret_cast<QRgb*>(image_.scanLine(static_cast<int>(row)));
        const float* values = slice.values.data() + row * slice.width;
        for (int64_t col = 0; col < slice.width; ++col) {
            const float v = values[col];
            const int i = std::isfinite(v)
                              ? static_cast<int>(std::clamp(v * toIndex + 127.5f, 0.0f, 255.0f))
                              : 127;
            line[col] = lut_[static_cast<std::size_t>(i)];
        }
    }
    lastUpdateMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    update();
}

void SliceView::onPositionChanged(SliceAxis axis, int) {
    if (axis == axis_)
        rebuildImage();
    else
        update();  // only a crosshair moved
}

QRectF SliceView::imageRect() const {
    // At zoom 1 the slice fills the widget (seismic views stretch); zoom scales about the pan.
    const QSizeF size(width() * zoom_, height() * zoom_);
    return QRectF(pan_, size);
}

QPointF SliceView::positionOf(double column, double row) const {
    const QRectF r = imageRect();
    return {r.left() + (column + 0.5) * r.width() / std::max(1, image_.width()),
            r.top() + (row + 0.5) * r.height() / std::max(1, image_.height())};
}

QPointF SliceView::crosshair() const {
    return positionOf(session_->index(horizontalAxis()), session_->index(verticalAxis()));
}

SurveyPoint SliceView::pointAt(QPointF position) const {
    const QRectF r = imageRect();
    const double column = (position.x() - r.left()) / r.width() * image_.width() - 0.5;
    const double row = (position.y() - r.top()) / r.height() * image_.height() - 0.5;
    SurveyPoint p;
    const double here = session_->index(axis_);
    switch (axis_) {
        case SliceAxis::Inline:
            p = {here, column, row};
            break;
        case SliceAxis::Crossline:
            p = {column, here, row};
            break;
        case SliceAxis::Time:
            p = {row, column, here};
            break;
    }
    return p;
}

void SliceView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().window());
    if (image_.isNull()) return;
    painter.drawImage(imageRect(), image_);
    const QPointF c = crosshair();
    painter.setPen(QPen(QColor(20, 20, 20, 200), 1.0, Qt::DashLine));
    painter.drawLine(QPointF(c.x(), 0), QPointF(c.x(), height()));
    painter.drawLine(QPointF(0, c.y()), QPointF(width(), c.y()));
    // The point under the mouse in another view, projected into this slice.
    if (const auto& cursor = session_->cursor()) {
        double column = 0, row = 0;
        switch (axis_) {
            case SliceAxis::Inline:
                column = cursor->xl, row = cursor->z;
                break;
            case SliceAxis::Crossline:
                column = cursor->il, row = cursor->z;
                break;
            case SliceAxis::Time:
                column = cursor->xl, row = cursor->il;
                break;
        }
        const QPointF q = positionOf(column, row);
        painter.setPen(QPen(QColor(255, 200, 0), 1.5));
        painter.drawEllipse(q, 4.0, 4.0);
    }
    paintHorizons(painter);
}

void SliceView::paintHorizons(QPainter& painter) const {
    painter.setRenderHint(QPainter::Antialiasing);
    const int here = session_->index(axis_);
    for (int h = 0; h < session_->horizonCount(); ++h) {
        const auto& entry = session_->horizonEntry(h);
        if (!entry.visible) continue;
        const Horizon& horizon = entry.horizon;
        const bool active = h == session_->activeHorizon();
        const QColor colour(horizon.colour.r, horizon.colour.g, horizon.colour.b);
        if (axis_ == SliceAxis::Time) {
            // Where the horizon crosses this time slice: the cells within half a sample of it.
            painter.setPen(Qt::NoPen);
            painter.setBrush(colour);
            const QRectF r = imageRect();
            const double cw = r.width() / std::max(1, image_.width()),
                         ch = r.height() / std::max(1, image_.height());
            for (int64_t il = 0; il < horizon.grid.inlines; ++il)
                for (int64_t xl = 0; xl < horizon.grid.crosslines; ++xl) {
                    const double z = session_->horizonSample(h, il, xl);
                    if (std::isfinite(z) && std::abs(z - here) <= 0.5)
                        painter.drawRect(
                            QRectF(positionOf(double(xl), double(il)) - QPointF(cw / 2, ch / 2),
                                   QSizeF(cw, ch)));
                }
            continue;
        }
        // A polyline along the slice, broken where the horizon is undefined; interpolated cells
        // dashed.
        const int64_t columns =
            axis_ == SliceAxis::Inline ? horizon.grid.crosslines : horizon.grid.inlines;
        auto sampleAt = [&](int64_t c) {
            return axis_ == SliceAxis::Inline ? session_->horizonSample(h, here, c)
                                              : session_->horizonSample(h, c, here);
        };
        auto cellAt = [&](int64_t c) {
            return axis_ == SliceAxis::Inline ? horizon.grid.cells[horizon.grid.index(here, c)]
                                              : horizon.grid.cells[horizon.grid.index(c, here)];
        };
        const double width = active ? 2.5 : 1.5;
        for (int64_t c = 0; c + 1 < columns; ++c) {
            const double a = sampleAt(c), b = sampleAt(c + 1);
            if (!std::isfinite(a) || !std::isfinite(b)) continue;
            const bool interpolated = cellAt(c) == HorizonCell::Interpolated ||
                                      cellAt(c + 1) == HorizonCell::Interpolated;
            painter.setPen(
                QPen(colour, width, interpolated ? Qt::DashLine : Qt::SolidLine, Qt::RoundCap));
            painter.drawLine(positionOf(double(c), a), positionOf(double(c + 1), b));
        }
        if (columns == 1 && std::isfinite(sampleAt(0))) {
            painter.setPen(QPen(colour, width));
            painter.drawPoint(positionOf(0, sampleAt(0)));
        }
        if (!active) continue;
        // The active horizon's seeds on this slice.
        painter.setPen(QPen(Qt::black, 1.0));
        painter.setBrush(colour);
        const Survey& s = session_->survey();
        for (const HorizonPick& p : horizon.seeds) {
            const double il = s.inlines.indexOf(p.il), xl = s.crosslines.indexOf(p.xl),
                         z = s.z.indexOf(p.z);
            const double slicePosition = axis_ == SliceAxis::Inline ? il : xl;
            if (std::abs(slicePosition - here) > 0.5) continue;
            painter.drawEllipse(positionOf(axis_ == SliceAxis::Inline ? xl : il, z), 3.5, 3.5);
        }
    }
    painter.setBrush(Qt::NoBrush);
}

bool SliceView::canPick() const {
    return session_->pickingEnabled() && axis_ != SliceAxis::Time && session_->activeHorizon() >= 0;
}

bool SliceView::pickAt(QPointF position, Horizon& horizon, bool quiet) {
    const SurveyPoint p = pointAt(position);
    const auto il = static_cast<int64_t>(std::lround(p.il)),
               xl = static_cast<int64_t>(std::lround(p.xl));
    if (!horizon.grid.contains(il, xl) || p.z < 0 || p.z > session_->count(SliceAxis::Time) - 1)
        return false;
    const int window = session_->horizonEntry(session_->activeHorizon()).tracker.searchWindow;
    const auto event = snapToEvent(session_->volume(), il, xl, p.z, horizon.event, window);
    if (!event) {
        if (!quiet)
            emit message(tr("No %1 within ±%2 samples here: no pick")
                             .arg(QString::fromLatin1(toString(horizon.event)))
                             .arg(window));
        return false;
    }
    const Survey& s = session_->survey();
    const double z = s.z.valueAt(event->z);
    const InlineCrossline lines = s.linesAt(double(il), double(xl));
    // One seed per trace: a new pick on a trace replaces the old one.
    std::erase_if(horizon.seeds, [&](const HorizonPick& q) {
        return std::lround(s.inlines.indexOf(q.il)) == il &&
               std::lround(s.crosslines.indexOf(q.xl)) == xl;
    });
    horizon.seeds.push_back({lines.il, lines.xl, z});
    horizon.grid.set(il, xl, static_cast<float>(z), HorizonCell::Seed);
    return true;
}

bool SliceView::removePickNear(QPointF position, Horizon& horizon) const {
    const Survey& s = session_->survey();
    const int here = session_->index(axis_);
    int best = -1;
    double bestDistance = 8.0;  // pixels
    for (std::size_t i = 0; i < horizon.seeds.size(); ++i) {
        const HorizonPick& p = horizon.seeds[i];
        const double il = s.inlines.indexOf(p.il), xl = s.crosslines.indexOf(p.xl),
                     z = s.z.indexOf(p.z);
        if (std::abs((axis_ == SliceAxis::Inline ? il : xl) - here) > 0.5) continue;
        const QPointF q = positionOf(axis_ == SliceAxis::Inline ? xl : il, z);
        const double d = std::hypot(q.x() - position.x(), q.y() - position.y());
        if (d < bestDistance) {
            bestDistance = d;
            best = static_cast<int>(i);
        }
    }
    if (best < 0) return false;
    const HorizonPick p = horizon.seeds[static_cast<std::size_t>(best)];
    horizon.seeds.erase(horizon.seeds.begin() + best);
    const auto il = std::lround(s.inlines.indexOf(p.il)),
               xl = std::lround(s.crosslines.indexOf(p.xl));
    if (horizon.grid.contains(il, xl) &&
        horizon.grid.cells[horizon.grid.index(il, xl)] == HorizonCell::Seed)
        horizon.grid.clear(il, xl);
    return true;
}

void SliceView::wheelEvent(QWheelEvent* event) {
    const double factor = std::pow(1.0015, event->angleDelta().y());
    const double newZoom = std::clamp(zoom_ * factor, 1.0, 64.0);
    const QPointF at = event->position();
    // Keep the point under the mouse fixed.
    pan_ = at - (at - pan_) * (newZoom / zoom_);
    zoom_ = newZoom;
    if (zoom_ == 1.0) pan_ = {0, 0};
    update();
    event->accept();
}

void SliceView::mousePressEvent(QMouseEvent* event) {
    setFocus();
    if (event->button() == Qt::LeftButton && canPick()) {
        const int index = session_->activeHorizon();
        Horizon horizon = session_->horizon(index);
        const Horizon before = horizon;
        if (event->modifiers() & Qt::ControlModifier) {
            if (removePickNear(event->position(), horizon)) {
                session_->setHorizon(index, horizon);
                emit horizonEdited(index, before, tr("Remove pick"));
            } else {
                emit message(tr("No pick of this horizon near the mouse"));
            }
            return;
        }
        paintBefore_ = before;
        painting_ = true;
        lastPaint_ = event->position();
        paintPicks_ = pickAt(event->position(), horizon, false) ? 1 : 0;
        if (paintPicks_) session_->setHorizon(index, horizon);
        return;
    }
    if (event->button() == Qt::LeftButton || event->button() == Qt::MiddleButton) {
        panning_ = true;
        lastMouse_ = event->pos();
    }
}

void SliceView::mouseMoveEvent(QMouseEvent* event) {
    if (painting_ && canPick()) {
        // One pick per trace crossed since the last position, along the drawn line.
        const QPointF from = lastPaint_, to = event->position();
        const double c0 = axis_ == SliceAxis::Inline ? pointAt(from).xl : pointAt(from).il;
        const double c1 = axis_ == SliceAxis::Inline ? pointAt(to).xl : pointAt(to).il;
        const auto first = std::lround(c0), last = std::lround(c1);
        const int index = session_->activeHorizon();
        Horizon horizon = session_->horizon(index);
        int added = 0;
        const long step = last >= first ? 1 : -1;
        for (long c = first + step; step > 0 ? c <= last : c >= last; c += step) {
            const double f = c1 == c0 ? 1.0 : (static_cast<double>(c) - c0) / (c1 - c0);
            added += pickAt(from + (to - from) * std::clamp(f, 0.0, 1.0), horizon, true) ? 1 : 0;
        }
        if (added) {
            paintPicks_ += added;
            session_->setHorizon(index, horizon);
        }
        lastPaint_ = to;
    }
    if (panning_ && zoom_ > 1.0) {
        pan_ += event->pos() - lastMouse_;
        lastMouse_ = event->pos();
        update();
    }
    const SurveyPoint p = pointAt(event->position());
    const bool inside = p.il >= -0.5 && p.xl >= -0.5 && p.z >= -0.5 &&
                        p.il <= session_->count(SliceAxis::Inline) - 0.5 &&
                        p.xl <= session_->count(SliceAxis::Crossline) - 0.5 &&
                        p.z <= session_->count(SliceAxis::Time) - 0.5;
    session_->setCursor(inside ? std::optional<SurveyPoint>(p) : std::nullopt, this);
}

void SliceView::mouseReleaseEvent(QMouseEvent*) {
    panning_ = false;
    if (!painting_) return;
    painting_ = false;
    const int index = session_->activeHorizon();
    if (paintPicks_ > 0 && index >= 0)
        emit horizonEdited(index, paintBefore_,
                           paintPicks_ == 1 ? tr("Pick") : tr("Paint %1 picks").arg(paintPicks_));
    paintPicks_ = 0;
}

void SliceView::mouseDoubleClickEvent(QMouseEvent*) {
    zoom_ = 1.0;
    pan_ = {0, 0};
    update();
}

void SliceView::keyPressEvent(QKeyEvent* event) {
    int delta = 0;
    switch (event->key()) {
        case Qt::Key_Right:
        case Qt::Key_Up:
        case Qt::Key_Plus:
            delta = 1;
            break;
        case Qt::Key_Left:
        case Qt::Key_Down:
        case Qt::Key_Minus:
            delta = -1;
            break;
        case Qt::Key_PageUp:
            delta = 10;
            break;
        case Qt::Key_PageDown:
            delta = -10;
            break;
        case Qt::Key_Home:
            delta = -session_->count(axis_);
            break;
        case Qt::Key_End:
            delta = session_->count(axis_);
            break;
        default:
            QWidget::keyPressEvent(event);
            return;
    }
    emit stepRequested(delta);
    event->accept();
}

void SliceView::leaveEvent(QEvent*) {
    session_->setCursor(std::nullopt, this);
}

}  // namespace penumbra::ui
