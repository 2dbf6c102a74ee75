// Crash safety: a save of state B over a saved state A runs in a child traced with ptrace, which is
// killed (SIGKILL) on entering its n-th system call, for every n from the first to the last
// (KillAtSyscall.h: every open, write, fsync, rename and unlink of the save is a kill point, and no
// timing is involved, so the run is the same on a loaded machine). After every kill the project
// must load, without a warning, to exactly A or B: never a mix, never an error.
#include <gtest/gtest.h>

#include <sys/mman.h>

#include <atomic>
#include <cstdio>
#include <map>

#include "KillAtSyscall.h"
#include "ProjectTestSupport.h"
#include "TestSupport.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {
namespace fs = std::filesystem;

const char* phaseName(int phase) {
    switch (phase) {
        case static_cast<int>(SavePhase::HorizonData):
            return "writing horizon grids";
        case static_cast<int>(SavePhase::Manifest):
            return "replacing the manifest";
        case static_cast<int>(SavePhase::Cleanup):
            return "removing superseded files";
        case static_cast<int>(SavePhase::Done):
            return "after the save";
        default:
            return "before the save";
    }
}

TEST(ProjectCrashSafety, KilledAtEverySystemCallOfASaveLoadsOldOrNew) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "crash.penumbra";
    const ProjectState a = test::richProjectState(manifest, 1, 120);  // 120 × 127 grids
    const ProjectState b = test::richProjectState(manifest, 2, 120);
    ASSERT_NE(a, b);
    // Where the save was when it died: its observer writes the phase here (shared with the child).
    auto* phase = static_cast<std::atomic<int>*>(::mmap(nullptr, sizeof(std::atomic<int>),
                                                        PROT_READ | PROT_WRITE,
                                                        MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    ASSERT_NE(phase, MAP_FAILED);
    auto saveKilledAt = [&](long n) {
        saveProject(manifest, a);
        phase->store(-1);
        return test::runKilledAtSyscall(
            [&] {
                saveProject(manifest, b, [&](SavePhase p) { phase->store(static_cast<int>(p)); });
                phase->store(static_cast<int>(SavePhase::Done));
            },
            n);
    };
    const test::TracedRun whole = saveKilledAt(0);
    ASSERT_TRUE(whole.traced) << "ptrace refused: the kill points cannot be chosen";
    ASSERT_EQ(loadProject(manifest).state, b);
    int corrupt = 0, loadedOld = 0, loadedNew = 0;
    std::map<int, int> killedDuring;
    for (long n = 1; n <= whole.syscalls; ++n) {
        const test::TracedRun run = saveKilledAt(n);
        if (!run.killed) continue;  // the count can vary by a call or two (futex waits)
        ++killedDuring[phase->load()];
        try {
            const LoadedProject loaded = loadProject(manifest);
            const bool isA = loaded.state == a, isB = loaded.state == b;
            if ((!isA && !isB) || !loaded.warnings.empty()) {
                ++corrupt;
                ADD_FAILURE() << "kill at call " << n << " (" << phaseName(phase->load())
                              << "): a mixed state or warnings ("
                              << (loaded.warnings.empty() ? "" : loaded.warnings[0].message) << ")";
            }
            (isA ? loadedOld : loadedNew) += 1;
        } catch (const Error& e) {
            ++corrupt;
            ADD_FAILURE() << "kill at call " << n << " during " << phaseName(phase->load()) << ": "
                          << e.what();
        }
    }
    ::munmap(phase, sizeof(std::atomic<int>));
    std::printf(
        "[ figures  ] kill-mid-save: %ld system calls, %d corrupt; loaded A %d times, B %d\n",
        whole.syscalls, corrupt, loadedOld, loadedNew);
    for (const auto& [p, count] : killedDuring)
        std::printf("[ figures  ]   killed %s: %d\n", phaseName(p), count);
    EXPECT_EQ(corrupt, 0);
    // Every step of a save was hit (the kill points are fixed, so this cannot flake).
    for (SavePhase p : {SavePhase::HorizonData, SavePhase::Manifest, SavePhase::Cleanup})
        EXPECT_GT(killedDuring[static_cast<int>(p)], 0) << phaseName(static_cast<int>(p));
    EXPECT_GT(loadedOld, 0);
    EXPECT_GT(loadedNew, 0);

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
