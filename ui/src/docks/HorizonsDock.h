#pragma once

// The horizons of the survey: the list (name, colour, shown in the views, coverage), picking, the
// auto-tracker's parameters and its background run, hole filling, ASCII/.vtp import and export,
// and how surfaces are coloured in the 3D view.
#include <QDockWidget>
#include "docks/SessionDock.h"
#include "models/HorizonTracking.h"

#include <functional>

#include "jobs/JobRunner.h"
#include "models/HorizonListModel.h"
#include "penumbra/horizons/HorizonIO.h"
#include "penumbra/ui/SurveySession.h"

class QAction;
class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QListView;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QUndoStack;

namespace penumbra::ui {

class HorizonsDock : public SessionDock {
    Q_OBJECT
  public:
    // Made once; its body is made for each session (setSession; none: empty).
    HorizonsDock(QUndoStack* undo, QAction* pickAction, QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;
    ~HorizonsDock() override;

    HorizonListModel* model() const { return model_; }
    QListView* list() const { return list_; }
    // Starts tracking the active horizon from its seeds (in the background).
    void track();
    bool tracking() const { return tracking_->running(); }
    void cancelTracking();
    void fillHoles();
    void clearTracked();
    void newHorizon();
    void deleteHorizon();
    // Seed picking on or off (the Pick Seeds action); on without an active horizon makes one.
    void setPicking(bool on);
    // Import / export without dialogs (the menu actions ask for the file).
    // Z of a file without a "# z:" header line is read as zOfHeaderless.
    bool importText(const QString& path, HorizonZ zOfHeaderless = HorizonZ::Samples);
    bool exportFile(const QString& path, int index, const HorizonTextOptions& options = {});

  signals:
    void message(const QString& text);
    void trackingFinished(bool ok);

  private:
    void syncFromActive();
    void storeTrackerParams();
    void edit(int index, Horizon after, const QString& text);
    void exportDialog();
    void importDialog();

    SurveySession* session_ = nullptr;
    QUndoStack* undo_;
    QAction* pickAction_;
    HorizonListModel* model_ = nullptr;
    QListView* list_ = nullptr;
    QComboBox* event_;
    QSpinBox* searchWindow_;
    QSpinBox* correlationWindow_;
    QDoubleSpinBox* minCorrelation_;
    QDoubleSpinBox* maxAmplitudeChange_;
    QSpinBox* stages_;
    QCheckBox* diagonal_;
    QPushButton* track_;
    QPushButton* cancel_;
    QProgressBar* progress_;
    QLabel* status_;
    QDoubleSpinBox* fillDistance_;
    QComboBox* colouring_;
    QDoubleSpinBox* lineWidth_;
    QComboBox* lineStyle_;
    HorizonTracking* tracking_;  // the tracker, its rules and its undo entries
    bool syncing_ = false;
};

}  // namespace penumbra::ui
