#pragma once

#include <QString>
#include <filesystem>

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

// The demo survey (see DemoSurvey.h), with a progress dialog while it is first generated.
std::filesystem::path ensureDemoSurveyWithDialog(QWidget* progressParent, int edge = 0);

}  // namespace penumbra::ui
