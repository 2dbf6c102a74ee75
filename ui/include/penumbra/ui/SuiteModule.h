#pragma once

// Penumbra as a module of an interpretation suite (as OpendTect's plugins add their menus, tool
// bars and docks to the host's uiODMain through one init function): install() adds Penumbra's
// 3D view, docks, menus with their shortcuts, toolbar and status-bar readouts to the host's
// QMainWindow; uninstall() removes every one of them again. It ships as a Qt plugin
// (libpenumbra-suite.so, found with QPluginLoader by its interface id) and as the library the
// `penumbra` app links, whose window is its first host.
#include <QMainWindow>
#include <QString>
#include <QtPlugin>

#include <functional>

#include "penumbra/render/Backends.h"

namespace penumbra::ui {

class SurveySession;

// What the host offers the module.
struct HostServices {
    render::Backend backend = render::Backend::Auto;  // the renderer to choose (self-checked)
    // Where the module's title for the host window goes ([*]: modified); none: the host keeps
    // its own title.
    std::function<void(const QString& title, bool modified)> setTitle;
};

class SuiteModule {
  public:
    virtual ~SuiteModule() = default;
    virtual QString name() const = 0;
    // Adds the module to `host`, which must stay until uninstall(). Installing twice, or into a
    // second host, throws penumbra::Error.
    virtual void install(QMainWindow& host, HostServices& services) = 0;
    // Removes every dock, menu, action, toolbar and readout install() added, and closes what it
    // opened (unsaved work is not asked about: the host asks first, with maybeClose). Throws
    // nothing; does nothing when not installed.
    virtual void uninstall() = 0;
    virtual bool installed() const = 0;
    // Whether the module may go: asks about unsaved work; false when the user cancels.
    virtual bool maybeClose() = 0;
    // Opens a dataset folder, a .pvol volume or a .penumbra project; false (with the reason on
    // the host's status bar or in a message box) when it cannot.
    virtual bool openPath(const QString& path) = 0;
    // The survey open now (null: none), shared by every view the module installed.
    virtual SurveySession* session() const = 0;
};

}  // namespace penumbra::ui

#define PenumbraSuiteModule_iid "org.penumbra.SuiteModule/0.2"
Q_DECLARE_INTERFACE(penumbra::ui::SuiteModule, PenumbraSuiteModule_iid)
