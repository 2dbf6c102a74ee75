// Crash safety: a child process saves two different states in turn and is killed (SIGKILL) at a
// random moment, 200 times. After every kill the project must load, without a warning, to exactly
// one of the two states: never a mix, never an error.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <map>
#include <random>

#include "ProjectTestSupport.h"
#include "TestSupport.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {
namespace fs = std::filesystem;

struct SharedProgress {
    std::atomic<int> phase;  // SavePhase of the save in progress, or -1 before the first
    std::atomic<long> saves;
};

const char* phaseName(int phase) {
    switch (phase) {
        case static_cast<int>(SavePhase::HorizonData):
            return "writing horizon grids";
        case static_cast<int>(SavePhase::Manifest):
            return "replacing the manifest";
        case static_cast<int>(SavePhase::Cleanup):
            return "removing superseded files";
        case static_cast<int>(SavePhase::Done):
            return "between saves";
        default:
            return "before the first save";
    }
}

TEST(ProjectCrashSafety, KilledMidSave200TimesAlwaysLoadsOldOrNew) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "crash.penumbra";
    const ProjectState a =
        test::richProjectState(manifest, 1, 300);  // 300 × 307 grids, 460 kB each
    const ProjectState b = test::richProjectState(manifest, 2, 300);
    ASSERT_NE(a, b);
    saveProject(manifest, a);

    // How long one save takes here, so that kill times spread over whole saves.
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < 4; ++i) saveProject(manifest, i % 2 ? a : b);
    const double saveMicros =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count() /
        4;

    auto* shared =
        static_cast<SharedProgress*>(::mmap(nullptr, sizeof(SharedProgress), PROT_READ | PROT_WRITE,
                                            MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    ASSERT_NE(shared, MAP_FAILED);
    std::mt19937 random(20261214);
    std::uniform_real_distribution<double> delay(0.0, 3.0 * saveMicros);
    const int kills = 200;
    int corrupt = 0, loadedOld = 0, loadedNew = 0;
    std::map<int, int> killedDuring;
    for (int k = 0; k < kills; ++k) {
        shared->phase = -1;
        shared->saves = 0;
        const pid_t child = ::fork();
        ASSERT_GE(child, 0);
        if (child == 0) {
            const SaveObserver observer = [&](SavePhase p) { shared->phase = static_cast<int>(p); };
            for (long n = 0;; ++n) {
                saveProject(manifest, n % 2 ? a : b, observer);
                ++shared->saves;
            }
        }
        ::usleep(static_cast<useconds_t>(delay(random)));
        ::kill(child, SIGKILL);
        int status = 0;
        ::waitpid(child, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status));
        ++killedDuring[shared->phase.load()];
        try {
            const LoadedProject loaded = loadProject(manifest);
            const bool isA = loaded.state == a, isB = loaded.state == b;
            if ((!isA && !isB) || !loaded.warnings.empty()) {
                ++corrupt;
                ADD_FAILURE() << "kill " << k << ": a mixed state or warnings ("
                              << (loaded.warnings.empty() ? "" : loaded.warnings[0].message) << ")";
            }
            (isA ? loadedOld : loadedNew) += 1;
        } catch (const Error& e) {
            ++corrupt;
            ADD_FAILURE() << "kill " << k << " during " << phaseName(shared->phase) << ": "
                          << e.what();
        }
    }
    ::munmap(shared, sizeof(SharedProgress));
    std::printf(
        "kill-mid-save: %d kills, %d corrupt; loaded state A %d times, B %d times; one save takes "
        "%.0f µs\n",
        kills, corrupt, loadedOld, loadedNew, saveMicros);
    for (const auto& [phase, count] : killedDuring)
        std::printf("  killed %s: %d\n", phaseName(phase), count);
    EXPECT_EQ(corrupt, 0);
    // The kills must have hit the interesting parts of a save, not only the gaps between saves.
    EXPECT_GT(killedDuring[static_cast<int>(SavePhase::HorizonData)], 10);
    EXPECT_GT(killedDuring[static_cast<int>(SavePhase::Manifest)] +
                  killedDuring[static_cast<int>(SavePhase::Cleanup)],
              0);

    // The next save cleans up what the killed ones left behind.
    saveProject(manifest, a);
    int files = 0;
    for (const auto& e : fs::directory_iterator(dir / "horizons")) {
        (void)e;
        ++files;
    }
    EXPECT_EQ(files, 2);
    for (const auto& e : fs::directory_iterator(dir))
        EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace penumbra
