// The project lock is the operating system's: exclusive between processes, shared within one,
// released when its holder exits, is killed or becomes a zombie, and never held twice, also when
// several processes race for the lock of a holder that died.
#include <gtest/gtest.h>

#include <sched.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>

#include <nlohmann/json.hpp>

#include "ProjectTestSupport.h"
#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/FileChecks.h"
#include "penumbra/project/Project.h"
#include "penumbra/project/ProjectLock.h"

namespace penumbra {
namespace {
namespace fs = std::filesystem;

// A child process that takes the lock, says so through a pipe, and then waits for `release` to be
// called (or dies as the test decides). It is forked before this process takes any lock, so that
// it inherits none.
class LockHolder {
  public:
    explicit LockHolder(const fs::path& manifest) {
        int ready[2], go[2];
        EXPECT_EQ(::pipe(ready), 0);
        EXPECT_EQ(::pipe(go), 0);
        pid_ = ::fork();
        if (pid_ == 0) {
            ::close(ready[0]);
            ::close(go[1]);
            ProjectLock lock;
            const bool took = !ProjectLock::acquire(manifest, lock);
            const char answer = took ? 'y' : 'n';
            ::write(ready[1], &answer, 1);
            char c;
            ::read(go[0], &c, 1);  // until told (or until the parent goes)
            ::_exit(c == 'z' ? 0 : 0);
        }
        ::close(ready[1]);
        ::close(go[0]);
        goFd_ = go[1];
        char answer = 'n';
        ::read(ready[0], &answer, 1);
        ::close(ready[0]);
        took_ = answer == 'y';
    }
    ~LockHolder() {
        if (goFd_ >= 0) ::close(goFd_);
        if (pid_ > 0) ::waitpid(pid_, nullptr, 0);
    }
    bool took() const { return took_; }
    pid_t pid() const { return pid_; }
    // The holder exits normally, without releasing (no destructors run).
    void exitWithoutRelease() {
        const char c = 'z';
        ::write(goFd_, &c, 1);
    }

  private:
    pid_t pid_ = -1;
    int goFd_ = -1;
    bool took_ = false;
};

TEST(ProjectLock, IsExclusiveBetweenProcessesAndRemovedOnRelease) {
    const fs::path manifest = test::scratchDir() / "p.penumbra";
    {
        LockHolder other(manifest);
        ASSERT_TRUE(other.took());
        ProjectLock lock;
        const auto holder = ProjectLock::acquire(manifest, lock);
        ASSERT_TRUE(holder);  // refused, and told who holds it
        EXPECT_EQ(holder->pid, other.pid());
        EXPECT_FALSE(lock.held());
        EXPECT_FALSE(readProjectLock(manifest)->stale);
        EXPECT_NE(holder->describe().find(std::to_string(other.pid())), std::string::npos);
    }
    ProjectLock lock;
    EXPECT_FALSE(ProjectLock::acquire(manifest, lock));
    EXPECT_TRUE(lock.held());
    EXPECT_EQ(readProjectLock(manifest)->pid, ::getpid());
    EXPECT_FALSE(readProjectLock(manifest)->stale);
    lock.release();
    EXPECT_FALSE(fs::exists(lockPath(manifest)));
}

// A second lock of the same project in one process shares the first: the project stays locked
// until both are released.
TEST(ProjectLock, LocksOfOneProcessAreShared) {
    const fs::path manifest = test::scratchDir() / "p.penumbra";
    ProjectLock first, second;
    EXPECT_FALSE(ProjectLock::acquire(manifest, first));
    EXPECT_FALSE(ProjectLock::acquire(manifest, second));
    first.release();
    EXPECT_TRUE(fs::exists(lockPath(manifest)));
    EXPECT_FALSE(readProjectLock(manifest)->stale);
    second.release();
    EXPECT_FALSE(fs::exists(lockPath(manifest)));
}

// The OS releases the lock of a holder that dies: killed, exited without releasing, or exited
// and not yet reaped (a zombie, which was once taken for a live holder).
TEST(ProjectLock, HoldersThatDieReleaseTheLock) {
    const fs::path manifest = test::scratchDir() / "p.penumbra";
    {
        LockHolder killed(manifest);
        ASSERT_TRUE(killed.took());
        ::kill(killed.pid(), SIGKILL);
        ::waitpid(killed.pid(), nullptr, 0);
        ASSERT_TRUE(fs::exists(lockPath(manifest)));  // the file stays, the lock does not
        EXPECT_TRUE(readProjectLock(manifest)->stale);
        ProjectLock lock;
        EXPECT_FALSE(ProjectLock::acquire(manifest, lock));
    }
    LockHolder zombie(manifest);
    ASSERT_TRUE(zombie.took());
    zombie.exitWithoutRelease();
    siginfo_t info{};
    ASSERT_EQ(::waitid(P_PID, zombie.pid(), &info, WEXITED | WNOWAIT), 0);  // exited, not reaped
    const auto owner = readProjectLock(manifest);
    ASSERT_TRUE(owner);
    EXPECT_EQ(owner->pid, zombie.pid());
    EXPECT_TRUE(owner->stale);
    ProjectLock lock;
    EXPECT_FALSE(ProjectLock::acquire(manifest, lock));
    EXPECT_EQ(readProjectLock(manifest)->pid, ::getpid());
}

// What a lock file says holds nothing by itself: a file naming a live process (PID 1), another
// host, or nothing readable is taken over, since no process holds the OS lock.
TEST(ProjectLock, LockFileContentAloneHoldsNothing) {
    const fs::path manifest = test::scratchDir() / "p.penumbra";
    for (const std::string& content :
         {nlohmann::json({{"host", hostName()}, {"user", "colleague"}, {"pid", 1}}).dump(),
          nlohmann::json({{"host", "colleagues-workstation"}, {"pid", 1}}).dump(),
          std::string("{\"ho")}) {
        writeFileAtomically(lockPath(manifest), content);
        EXPECT_TRUE(readProjectLock(manifest)->stale) << content;
        ProjectLock lock;
        EXPECT_FALSE(ProjectLock::acquire(manifest, lock)) << content;
        EXPECT_EQ(readProjectLock(manifest)->pid, ::getpid());
    }
}

// Stress: in each of 1000 rounds a holder takes the lock and dies, then 4 processes race to take
// it over and save the project. Never two holders at once, and after every round the manifest
// loads, without warnings, as one of the states that were saved (no grid file missing).
TEST(ProjectLock, FourProcessesThousandRoundsNeverTwoHoldersNorAMissingFile) {
    constexpr int kWorkers = 4, kRounds = 1000, kStates = 8;
    const fs::path manifest = test::scratchDir() / "race.penumbra";
    std::vector<ProjectState> states;
    for (int v = 1; v <= kStates; ++v) states.push_back(test::richProjectState(manifest, v, 12));
    saveProject(manifest, states[0]);
    struct Shared {
        std::atomic<int> round, finished, holders, doubleHolders, saves, failures;
    };
    auto* shared = static_cast<Shared*>(
        ::mmap(nullptr, sizeof(Shared), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0));
    ASSERT_NE(shared, MAP_FAILED);
    new (shared) Shared{};
    std::vector<pid_t> workers;
    for (int w = 0; w < kWorkers; ++w) {
        const pid_t pid = ::fork();
        if (pid == 0) {
            for (int r = 1; r <= kRounds; ++r) {
                while (shared->round.load() < r) ::sched_yield();
                try {
                    ProjectLock lock;
                    if (!ProjectLock::acquire(manifest, lock)) {
                        if (shared->holders.fetch_add(1) != 0) shared->doubleHolders.fetch_add(1);
                        saveProject(manifest, states[(w + r) % kStates]);
                        shared->saves.fetch_add(1);
                        shared->holders.fetch_sub(1);
                    }
                } catch (const std::exception&) {
                    shared->failures.fetch_add(1);
                }
                shared->finished.fetch_add(1);
            }
            ::_exit(0);
        }
        workers.push_back(pid);
    }
    int badManifests = 0;
    for (int r = 1; r <= kRounds; ++r) {
        // The holder that dies with the lock: its lock file stays, its lock goes.
        const pid_t dying = ::fork();
        if (dying == 0) {
            ProjectLock lock;
            ProjectLock::acquire(manifest, lock);
            ::_exit(0);
        }
        ::waitpid(dying, nullptr, 0);
        shared->round.store(r);
        while (shared->finished.load() < kWorkers * r) ::sched_yield();
        try {
            const LoadedProject loaded = loadProject(manifest);
            const bool known =
                std::find(states.begin(), states.end(), loaded.state) != states.end();
            if (!loaded.warnings.empty() || !known) ++badManifests;
        } catch (const std::exception&) {
            ++badManifests;
        }
    }
    for (pid_t pid : workers) ::waitpid(pid, nullptr, 0);
    std::printf(
        "[ figures  ] %d processes x %d rounds: %d saves, %d double holders, %d bad "
        "manifests, %d errors\n",
        kWorkers, kRounds, shared->saves.load(), shared->doubleHolders.load(), badManifests,
        shared->failures.load());
    EXPECT_EQ(shared->doubleHolders.load(), 0);
    EXPECT_EQ(badManifests, 0);
    EXPECT_EQ(shared->failures.load(), 0);
    EXPECT_GE(shared->saves.load(), kRounds);  // every round, someone took the lock
    ::munmap(shared, sizeof(Shared));
}

}  // namespace
}  // namespace penumbra
