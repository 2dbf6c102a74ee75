// The project lock: exclusive, released on destruction, stale locks of dead processes taken over.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/project/Project.h"
#include "penumbra/project/ProjectLock.h"

namespace penumbra {
namespace {
namespace fs = std::filesystem;

TEST(ProjectLock, IsExclusiveAndReleased) {
    const fs::path manifest = test::scratchDir() / "p.penumbra";
    {
        ProjectLock lock;
        EXPECT_FALSE(ProjectLock::acquire(manifest, lock));
        EXPECT_TRUE(lock.held());
        EXPECT_TRUE(fs::exists(lockPath(manifest)));
        const auto owner = readProjectLock(manifest);
        ASSERT_TRUE(owner);
        EXPECT_EQ(owner->pid, ::getpid());
        EXPECT_FALSE(owner->stale);

        // Another process (a second instance) is refused and told who holds it.
        const pid_t child = ::fork();
        if (child == 0) {
            ProjectLock other;
            const auto holder = ProjectLock::acquire(manifest, other);
            ::_exit(holder && holder->pid == ::getppid() && !holder->stale && !other.held() ? 0
                                                                                            : 1);
        }
        int status = 0;
        ::waitpid(child, &status, 0);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    }
    EXPECT_FALSE(fs::exists(lockPath(manifest)));  // released with the object
}

TEST(ProjectLock, StaleLockOfADeadProcessIsTakenOver) {
    const fs::path manifest = test::scratchDir() / "p.penumbra";
    // A process that takes the lock and dies without releasing it (as in a crash).
    const pid_t child = ::fork();
    if (child == 0) {
        ProjectLock lock;
        ProjectLock::acquire(manifest, lock);
        ::_exit(0);  // no destructors: the lock file stays
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    ASSERT_TRUE(fs::exists(lockPath(manifest)));
    const auto owner = readProjectLock(manifest);
    ASSERT_TRUE(owner);
    EXPECT_EQ(owner->pid, child);
    EXPECT_TRUE(owner->stale);
    ProjectLock lock;
    EXPECT_FALSE(ProjectLock::acquire(manifest, lock));
    EXPECT_TRUE(lock.held());
    EXPECT_EQ(readProjectLock(manifest)->pid, ::getpid());
}

TEST(ProjectLock, ReusedPidIsStaleAndOtherHostsAreRespected) {
    const fs::path manifest = test::scratchDir() / "p.penumbra";
    LockOwner me = currentProcessOwner();
    // This process's PID but another start time: the PID was reused after the holder died.
    nlohmann::json j{{"host", me.host},
                     {"user", me.user},
                     {"pid", me.pid},
                     {"process_start", me.processStart + 1},
                     {"since", "x"}};
    writeFileAtomically(lockPath(manifest), j.dump());
    EXPECT_TRUE(readProjectLock(manifest)->stale);
    // A lock from another machine cannot be checked: it is live, the caller decides.
    j["host"] = "colleagues-workstation";
    j["pid"] = 1;
    writeFileAtomically(lockPath(manifest), j.dump());
    ProjectLock lock;
    const auto holder = ProjectLock::acquire(manifest, lock);
    ASSERT_TRUE(holder);
    EXPECT_FALSE(holder->stale);
    EXPECT_EQ(holder->host, "colleagues-workstation");
    EXPECT_FALSE(lock.held());
    EXPECT_NE(holder->describe().find("colleagues-workstation"), std::string::npos);
    // An unreadable lock (a crash while writing it) is stale.
    writeFileAtomically(lockPath(manifest), "{\"ho");
    EXPECT_TRUE(readProjectLock(manifest)->stale);
    EXPECT_FALSE(ProjectLock::acquire(manifest, lock));
    EXPECT_TRUE(lock.held());
}

}  // namespace
}  // namespace penumbra
