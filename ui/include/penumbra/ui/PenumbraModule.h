#pragma once

// The suite module's implementation (SuiteModule.h): the workspace installed into a host window.
// A host that links Penumbra makes one of these; the Qt plugin (ui/plugin) is one too. What each
// method throws is said in SuiteModule.h (install alone throws); workspace() throws nothing.
#include <QObject>

#include <memory>

#include "penumbra/ui/Export.h"
#include "penumbra/ui/SuiteModule.h"

namespace penumbra::ui {

class Workspace;

class PENUMBRA_WIDGETS_EXPORT PenumbraModule : public QObject, public SuiteModule {
    Q_OBJECT
    Q_INTERFACES(penumbra::ui::SuiteModule)
  public:
    explicit PenumbraModule(QObject* parent = nullptr);
    ~PenumbraModule() override;

    QString name() const override { return QStringLiteral("Penumbra"); }
    void install(QMainWindow& host, HostServices& services) override;
    void uninstall() override;
    bool installed() const override { return workspace_ != nullptr; }
    bool maybeClose() override;
    bool openPath(const QString& path) override;
    SurveySession* session() const override;
    // The installed workspace (null when not installed), for hosts that need more than the
    // interface.
    Workspace* workspace() const { return workspace_; }

  private:
    Workspace* workspace_ = nullptr;  // a child of the host window while installed
};

}  // namespace penumbra::ui
