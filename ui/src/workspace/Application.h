#pragma once

#include <QString>
#include <filesystem>
#include <functional>

class QApplication;
class QCommandLineParser;
class QWidget;

namespace penumbra::ui {

// Options of the desktop application (added to penumbra's own parser).
void addApplicationOptions(QCommandLineParser& parser);

// True when a Qt platform can open windows (X11, Wayland, or an explicit QT_QPA_PLATFORM).
bool displayAvailable();

// Shows the workspace on the dataset named on the command line, or on the demo survey.
int runApplication(QApplication& app, const QCommandLineParser& parser);

class MainWindow;

// What the window opens at start: `given` (a project, dataset folder or volume), else the
// untitled work of a session that did not end cleanly (when `offerRecovery`), else the demo.
// A given file that does not open (corrupt, missing, its volume not located) leaves its error
// shown (by the window, as for any open) and the demo survey open, with a status-bar line that
// says so; an interpreter is never left without a window. False only when the demo itself cannot
// be opened; `demo` may throw penumbra::Error.
bool openAtStart(MainWindow& window, const QString& given, bool offerRecovery,
                 const std::function<std::filesystem::path()>& demo);

// The demo survey (see DemoSurvey.h), with a progress dialog while it is first generated.
std::filesystem::path ensureDemoSurveyWithDialog(QWidget* progressParent, int edge = 0);

}  // namespace penumbra::ui
