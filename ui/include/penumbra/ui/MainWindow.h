#pragma once

#include <QMainWindow>
#include <memory>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

class SliceDock;

// The interpretation workspace: slice docks around the (later) 3D view.
class MainWindow : public QMainWindow {
    Q_OBJECT
public:
    explicit MainWindow(QWidget* parent = nullptr);
    ~MainWindow() override;

    // Takes ownership of the session and builds the views for it.
    void openSession(std::unique_ptr<SurveySession> session);
    SurveySession* session() const { return session_.get(); }
    SliceDock* sliceDock(SliceAxis axis) const;

protected:
    void closeEvent(QCloseEvent* event) override;

private:
    void createActions();
    void openDatasetDialog();

    std::unique_ptr<SurveySession> session_;
    SliceDock* docks_[3] = {nullptr, nullptr, nullptr};
    QMenu* viewMenu_ = nullptr;
};

}  // namespace penumbra::ui
