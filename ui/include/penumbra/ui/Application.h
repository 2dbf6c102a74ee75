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

// The built-in demo survey: generated once (deterministic, seed 1) into the user's data folder
// and reused on later starts. Returns its dataset folder. `edge` is the cube size (256 by
// default; PENUMBRA_DEMO_SIZE overrides it, e.g. for quick tests).
std::filesystem::path ensureDemoSurvey(QWidget* progressParent, int edge = 0);

}  // namespace penumbra::ui
