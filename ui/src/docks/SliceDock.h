#pragma once

#include <QDockWidget>

#include "views/SliceView.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QSlider;
class QUndoStack;

namespace penumbra::ui {

// A dock holding one slice view, the slider that moves its slice, and its colormap and clip.
// Every slice move (slider or keys) is an undoable command; a slider drag is one undo step.
class SliceDock : public QDockWidget {
    Q_OBJECT
  public:
    // Made once; its body is made for each session (setSession; none: empty).
    SliceDock(SliceAxis axis, QUndoStack* undo, QWidget* parent = nullptr);
    void setSession(SurveySession* session);

    SliceView* view() const { return view_; }
    QSlider* slider() const { return slider_; }
    QComboBox* colormapBox() const { return colormap_; }
    QDoubleSpinBox* clipBox() const { return clip_; }

  private:
    void moveTo(int index, bool merge);
    void updateLabel();

    SurveySession* session_ = nullptr;
    SliceAxis axis_;
    QUndoStack* undo_;
    SliceView* view_ = nullptr;
    QSlider* slider_ = nullptr;
    QLabel* label_ = nullptr;
    QComboBox* colormap_ = nullptr;
    QDoubleSpinBox* clip_ = nullptr;
};

}  // namespace penumbra::ui
