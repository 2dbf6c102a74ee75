#include "SliceView.h"

#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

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
    rebuildImage();
}

SliceAxis SliceView::horizontalAxis() const {
    return axis_ == SliceAxis::Crossline ? SliceAxis::Inline : SliceAxis::Crossline;
}

SliceAxis SliceView::verticalAxis() const { return axis_ == SliceAxis::Time ? SliceAxis::Inline : SliceAxis::Time; }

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
    const TransferFunction colors = colormap_ == Colormap::Seismic ? TransferFunction::seismic(1.0) : TransferFunction::gray(1.0);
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
        image_ = QImage(static_cast<int>(slice.width), static_cast<int>(slice.height), QImage::Format_RGB32);
    const float clip = static_cast<float>(std::max(clip_, 1e-12));
    const float toIndex = 127.5f / clip;
    for (int64_t row = 0; row < slice.height; ++row) {
        auto* line = reinterpret_cast<QRgb*>(image_.scanLine(static_cast<int>(row)));
        const float* values = slice.values.data() + row * slice.width;
        for (int64_t col = 0; col < slice.width; ++col) {
            const float v = values[col];
            const int i = std::isfinite(v) ? static_cast<int>(std::clamp(v * toIndex + 127.5f, 0.0f, 255.0f)) : 127;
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
        case SliceAxis::Inline: p = {here, column, row}; break;
        case SliceAxis::Crossline: p = {column, here, row}; break;
        case SliceAxis::Time: p = {row, column, here}; break;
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
            case SliceAxis::Inline: column = cursor->xl, row = cursor->z; break;
            case SliceAxis::Crossline: column = cursor->il, row = cursor->z; break;
            case SliceAxis::Time: column = cursor->xl, row = cursor->il; break;
        }
        const QPointF q = positionOf(column, row);
        painter.setPen(QPen(QColor(255, 200, 0), 1.5));
        painter.drawEllipse(q, 4.0, 4.0);
    }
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
    if (event->button() == Qt::LeftButton || event->button() == Qt::MiddleButton) {
        panning_ = true;
        lastMouse_ = event->pos();
    }
}

void SliceView::mouseMoveEvent(QMouseEvent* event) {
    if (panning_ && zoom_ > 1.0) {
        pan_ += event->pos() - lastMouse_;
        lastMouse_ = event->pos();
        update();
    }
    const SurveyPoint p = pointAt(event->position());
    const bool inside = p.il >= -0.5 && p.xl >= -0.5 && p.z >= -0.5 && p.il <= session_->count(SliceAxis::Inline) - 0.5 &&
                        p.xl <= session_->count(SliceAxis::Crossline) - 0.5 && p.z <= session_->count(SliceAxis::Time) - 0.5;
    session_->setCursor(inside ? std::optional<SurveyPoint>(p) : std::nullopt, this);
}

void SliceView::mouseReleaseEvent(QMouseEvent*) { panning_ = false; }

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
        case Qt::Key_Plus: delta = 1; break;
        case Qt::Key_Left:
        case Qt::Key_Down:
        case Qt::Key_Minus: delta = -1; break;
        case Qt::Key_PageUp: delta = 10; break;
        case Qt::Key_PageDown: delta = -10; break;
        case Qt::Key_Home: delta = -session_->count(axis_); break;
        case Qt::Key_End: delta = session_->count(axis_); break;
        default: QWidget::keyPressEvent(event); return;
    }
    emit stepRequested(delta);
    event->accept();
}

void SliceView::leaveEvent(QEvent*) { session_->setCursor(std::nullopt, this); }

}  // namespace penumbra::ui
