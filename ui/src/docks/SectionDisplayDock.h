#pragma once

#include <QDockWidget>
#include "docks/SessionDock.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;

namespace penumbra::ui {

class SurveySession;

// How the inline, crossline and time-slice views, and the 3D view's slice planes, show the
// amplitudes: colour map, clip (a percentile or a ±amplitude), polarity, the sections' display
// mode (variable density, wiggle, or both), the time slice's orientation, the grid and the
// sections' scale (fit to the view, or traces and Z units per cm). One
// setting for the volume (the session's SectionDisplay), saved with the project's view; not an
// undoable edit, like the slice positions.
class SectionDisplayDock : public SessionDock {
    Q_OBJECT
  public:
    explicit SectionDisplayDock(QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;

    QComboBox* colormapBox() const { return colormap_; }
    QComboBox* clipModeBox() const { return clipMode_; }
    QDoubleSpinBox* clipBox() const { return clip_; }  // % or amplitude, by the mode
    QCheckBox* polarityBox() const { return polarity_; }
    QComboBox* modeBox() const { return mode_; }
    QComboBox* orientationBox() const { return orientation_; }
    QCheckBox* gridBox() const { return grid_; }
    QComboBox* scaleBox() const { return scale_; }  // fit to the view, or fixed
    QDoubleSpinBox* tracesPerCmBox() const { return tracesPerCm_; }
    QDoubleSpinBox* zPerCmBox() const { return zPerCm_; }

  private:
    void showSetting();   // the session's setting in the controls
    void storeSetting();  // the controls' setting into the session

    SurveySession* session_ = nullptr;
    QComboBox* colormap_ = nullptr;
    QComboBox* clipMode_ = nullptr;
    QDoubleSpinBox* clip_ = nullptr;
    QCheckBox* polarity_ = nullptr;
    QComboBox* mode_ = nullptr;
    QComboBox* orientation_ = nullptr;
    QCheckBox* grid_ = nullptr;
    QComboBox* scale_ = nullptr;
    QDoubleSpinBox* tracesPerCm_ = nullptr;
    QDoubleSpinBox* zPerCm_ = nullptr;
    bool syncing_ = false;
};

}  // namespace penumbra::ui
