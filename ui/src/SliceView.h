#pragma once

#include <QImage>
#include <QWidget>

#include <array>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

// One slice of the volume (inline, crossline or time), painted with the seismic red-white-blue
// colormap at 0.5 % percentile clipping, with crosshairs at the other two slices' positions.
class SliceView : public QWidget {
    Q_OBJECT
public:
    SliceView(SurveySession* session, SliceAxis axis, QWidget* parent = nullptr);

    SliceAxis axis() const { return axis_; }
    // The slice as currently coloured, one pixel per sample (for tests and screenshots).
    const QImage& image() const { return image_; }
    QSize sizeHint() const override { return {420, 320}; }

protected:
    void paintEvent(QPaintEvent* event) override;

private:
    void rebuildImage();
    void onPositionChanged(SliceAxis axis, int index);
    // Which session axes run along this view's horizontal and vertical directions.
    SliceAxis horizontalAxis() const;
    SliceAxis verticalAxis() const;

    SurveySession* session_;
    SliceAxis axis_;
    QImage image_;
    std::array<QRgb, 256> colormap_{};
};

}  // namespace penumbra::ui
