// Input files are checked without blocking, processes are told apart from zombies, and leftovers
// of dead writers are removed.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"

namespace penumbra {
namespace {
namespace fs = std::filesystem;

void expectProblem(const fs::path& path, const std::string& fragment) {
    try {
        ::close(openRegularFileForReading(path));
        ADD_FAILURE() << path << " was opened";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(path.string(), 0), 0u) << e.what();
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

// open() on a FIFO waits for a writer, forever if none comes: it is refused first (alarm turns a
// hang into a failure).
TEST(FileChecks, NonRegularFilesAreRefusedWithoutBlocking) {
    const auto dir = test::scratchDir();
    ASSERT_EQ(::mkfifo((dir / "fifo").c_str(), 0644), 0);
    ::alarm(20);
    expectProblem(dir / "fifo", "is a FIFO (named pipe), not a regular file");
    EXPECT_THROW(readTextFile(dir / "fifo"), Error);
    ::alarm(0);
    expectProblem(dir, "is a folder, not a file");
    expectProblem("/dev/null", "is a device, not a regular file");
    expectProblem(dir / "missing", "file not found");
    writeFileAtomically(dir / "file", "contents");
    EXPECT_FALSE(notARegularFile(dir / "file"));
    EXPECT_EQ(readTextFile(dir / "file"), "contents");
}

// A zombie (exited, not yet reaped) holds nothing any more: it is not running.
TEST(FileChecks, ZombiesAreNotRunning) {
    EXPECT_TRUE(processRunning(::getpid()));
    EXPECT_FALSE(processRunning(0));
    EXPECT_FALSE(processRunning(4194304 + 1));  // above the kernel's PID limit
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    // Wait until it has exited without reaping it: then it is a zombie.
    siginfo_t info{};
    ASSERT_EQ(::waitid(P_PID, child, &info, WEXITED | WNOWAIT), 0);
    EXPECT_FALSE(processRunning(child));
    ::waitpid(child, nullptr, 0);
    EXPECT_FALSE(processRunning(child));
}

// Temporary files of processes that no longer run are removed; those of live ones stay.
TEST(FileChecks, StaleTemporaryFilesOfDeadProcessesAreRemoved) {
    const auto dir = test::scratchDir();
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    const std::string dead = std::to_string(child), alive = std::to_string(::getpid());
    const std::vector<std::string> stale = {".volume.pvol.partial-" + dead + "-1f",
                                            ".survey.json.tmp-" + dead + "-ab"};
    const std::vector<std::string> kept = {".volume.pvol.partial-" + alive + "-1f", "volume.pvol",
                                           ".notes.tmp-x-1", "partial-" + dead + "-1"};
    for (const auto& name : stale) writeFileAtomically(dir / name, "x");
    for (const auto& name : kept) writeFileAtomically(dir / name, "x");
    removeStaleTemporaryFiles(dir);
    for (const auto& name : stale) EXPECT_FALSE(fs::exists(dir / name)) << name;
    for (const auto& name : kept) EXPECT_TRUE(fs::exists(dir / name)) << name;
}

}  // namespace
}  // namespace penumbra
