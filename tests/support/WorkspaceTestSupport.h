#pragma once

// The workspace as the GUI tests open it (test_daily_use, test_section_views, test_view_controls,
// test_workspace): test-mode settings under the tests' own organisation, the CPU renderer, every
// prompt answered Discard (the tests throw their changes away).
#include <QCoreApplication>
#include <QMessageBox>
#include <QSettings>
#include <QStandardPaths>
#include <QTest>

#include <filesystem>
#include <memory>

#include "workspace/MainWindow.h"

namespace penumbra::test {

// For initTestCase: settings in test mode, under PenumbraTests/<application>, cleared.
inline void startWorkspaceTests(const QString& application) {
    QStandardPaths::setTestModeEnabled(true);
    QCoreApplication::setOrganizationName(QStringLiteral("PenumbraTests"));
    QCoreApplication::setApplicationName(application);
    QSettings().clear();
}

// For init: a window of `size` on `dataset`, shown and exposed (the calling test fails if not).
inline void openWorkspace(std::unique_ptr<ui::MainWindow>& window,
                          const std::filesystem::path& dataset, QSize size) {
    window = std::make_unique<ui::MainWindow>(render::Backend::Cpu);
    window->setPromptHandler(
        [](ui::MainWindow::Prompt, const QString&) { return QMessageBox::Discard; });
    window->resize(size);
    QVERIFY(window->openPath(QString::fromStdString(dataset.string())));
    window->show();
    QVERIFY(QTest::qWaitForWindowExposed(window.get()));
}

// For cleanup: the window closed and gone, the settings cleared.
inline void closeWorkspace(std::unique_ptr<ui::MainWindow>& window) {
    if (window) window->close();
    window.reset();
    QSettings().clear();
}

}  // namespace penumbra::test
