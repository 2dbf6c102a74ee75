#pragma once

#include <QDockWidget>

#include "SliceView.h"

class QLabel;
class QSlider;

namespace penumbra::ui {

// A dock holding one slice view and the slider that moves its slice.
class SliceDock : public QDockWidget {
    Q_OBJECT
public:
    SliceDock(SurveySession* session, SliceAxis axis, QWidget* parent = nullptr);

    SliceView* view() const { return view_; }
    QSlider* slider() const { return slider_; }

private:
    void updateLabel();

    SurveySession* session_;
    SliceAxis axis_;
    SliceView* view_;
    QSlider* slider_;
    QLabel* label_;
};

}  // namespace penumbra::ui
