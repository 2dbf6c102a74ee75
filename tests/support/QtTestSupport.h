#pragma once

// Helpers for the Qt Test GUI tests: scratch folders and a small synthetic dataset.
#include <QCoreApplication>
#include <QElapsedTimer>
#include <QStandardPaths>
#include <QTest>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "penumbra/synthetic/Synthetic.h"

namespace penumbra::test {

inline std::filesystem::path qtScratchDir(const std::string& name) {
    const char* base = std::getenv("PENUMBRA_TEST_SCRATCH");
    std::filesystem::path dir = std::filesystem::path(base && *base ? base : "test-scratch") / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

inline std::filesystem::path qtDataDir() {
    const char* base = std::getenv("PENUMBRA_TEST_DATA");
    return base && *base ? std::filesystem::path(base) : std::filesystem::path("../shared/data");
}

// A shared SEG-Y crop, or a loud skip (a failure where PENUMBRA_REQUIRE_TEST_DATA=1, as in CI).
#define PENUMBRA_QT_REQUIRE_DATA(path)                                                       \
    do {                                                                                     \
        if (!std::filesystem::exists(path)) {                                                \
            const char* required_ = std::getenv("PENUMBRA_REQUIRE_TEST_DATA");               \
            if (required_ && std::string(required_) == "1")                                  \
                QFAIL(qPrintable(QStringLiteral("shared test data missing: %1")              \
                                     .arg(QString::fromStdString((path).string()))));        \
            std::fprintf(stderr, "SKIPPED: shared test data missing: %s\n", (path).c_str()); \
            QSKIP("shared test data missing");                                               \
        }                                                                                    \
    } while (0)

// A small synthetic dataset folder (deterministic), generated once per call.
inline std::filesystem::path makeSyntheticDataset(const std::filesystem::path& folder,
                                                  int inlines = 48, int crosslines = 40,
                                                  int samples = 64, uint64_t seed = 7) {
    SyntheticSpec spec;
    spec.shape = {inlines, crosslines, samples};
    spec.seed = seed;
    SyntheticModel model(spec);
    writeSyntheticDataset(model, folder);
    return folder;
}

// Waits until a 3D view (View3D) shows a final-quality frame newer than frame number `after`.
template <typename View>
bool waitForFinalFrame(View* view, uint64_t after, int timeoutMs = 60000) {
    QElapsedTimer timer;
    timer.start();
    while (timer.elapsed() < timeoutMs) {
        QCoreApplication::processEvents(QEventLoop::AllEvents, 20);
        if (view->framesShown() > after &&
            view->frameQuality() == decltype(view->frameQuality())::Final)
            return true;
        QTest::qWait(10);
    }
    return false;
}

}  // namespace penumbra::test
