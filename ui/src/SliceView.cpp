#include "SliceView.h"

#include <QPainter>

#include <algorithm>
#include <cmath>

#include "penumbra/tf/TransferFunction.h"

namespace penumbra::ui {

SliceView::SliceView(SurveySession* session, SliceAxis axis, QWidget* parent)
    : QWidget(parent), session_(session), axis_(axis) {
    setObjectName(QStringLiteral("%1SliceView").arg(axisName(axis)));
    setMinimumSize(160, 120);
    const TransferFunction colors = TransferFunction::seismic(1.0);
    for (int i = 0; i < 256; ++i) {
        const auto c = colors.color8(-1.0 + 2.0 * i / 255.0);
        colormap_[static_cast<std::size_t>(i)] = qRgb(c[0], c[1], c[2]);
    }
    connect(session_, &SurveySession::positionChanged, this, &SliceView::onPositionChanged);
    rebuildImage();
}

SliceAxis SliceView::horizontalAxis() const {
    return axis_ == SliceAxis::Crossline ? SliceAxis::Inline : SliceAxis::Crossline;
}

SliceAxis SliceView::verticalAxis() const { return axis_ == SliceAxis::Time ? SliceAxis::Inline : SliceAxis::Time; }

void SliceView::rebuildImage() {
    const Volume& volume = session_->volume();
    const int index = session_->index(axis_);
    const Slice2D slice = axis_ == SliceAxis::Inline      ? volume.inlineSlice(index)
                          : axis_ == SliceAxis::Crossline ? volume.crosslineSlice(index)
                                                          : volume.timeSlice(index);
    QImage image(static_cast<int>(slice.width), static_cast<int>(slice.height), QImage::Format_RGB32);
    const float clip = static_cast<float>(session_->displayClip());
    const float toIndex = 127.5f / clip;
    for (int64_t row = 0; row < slice.height; ++row) {
        auto* line = reinterpret_cast<QRgb*>(image.scanLine(static_cast<int>(row)));
        const float* values = slice.values.data() + row * slice.width;
        for (int64_t col = 0; col < slice.width; ++col) {
            const float v = values[col];
            const int i = std::isfinite(v) ? static_cast<int>(std::clamp(v * toIndex + 127.5f, 0.0f, 255.0f)) : 127;
            line[col] = colormap_[static_cast<std::size_t>(i)];
        }
    }
    image_ = std::move(image);
    update();
}

void SliceView::onPositionChanged(SliceAxis axis, int) {
    if (axis == axis_)
        rebuildImage();
    else
        update();  // only a crosshair moved
}

void SliceView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().window());
    if (image_.isNull()) return;
    const QRectF target = rect();
    painter.drawImage(target, image_);
    // Crosshairs at the positions of the two other slices, through sample centres.
    const double sx = target.width() / image_.width(), sy = target.height() / image_.height();
    const double x = (session_->index(horizontalAxis()) + 0.5) * sx;
    const double y = (session_->index(verticalAxis()) + 0.5) * sy;
    painter.setPen(QPen(QColor(20, 20, 20, 200), 1.0, Qt::DashLine));
    painter.drawLine(QPointF(x, 0), QPointF(x, height()));
    painter.drawLine(QPointF(0, y), QPointF(width(), y));
}

}  // namespace penumbra::ui
