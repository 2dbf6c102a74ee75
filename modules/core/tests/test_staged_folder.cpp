// A staged folder replaces its target whole: killed at any step, the target is the old folder or
// the new one, and what the killed process left is cleaned up afterwards.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"
#include "penumbra/core/StagedFolder.h"

namespace penumbra {
namespace {
namespace fs = std::filesystem;

std::string contentOf(const fs::path& folder) {
    std::string text;
    for (const char* name : {"a", "b"})
        text += fs::exists(folder / name) ? readTextFile(folder / name) : "-";
    return text;
}

void writeVersion(const fs::path& folder, const std::string& version) {
    writeFileAtomically(folder / "a", version + "a");
    writeFileAtomically(folder / "b", version + "b");
}

std::vector<std::string> siblingsOf(const fs::path& target) {
    std::vector<std::string> names;
    const std::string prefix = "." + target.filename().string() + ".";
    for (const auto& e : fs::directory_iterator(target.parent_path()))
        if (e.path().filename().string().rfind(prefix, 0) == 0)
            names.push_back(e.path().filename().string());
    return names;
}

TEST(StagedFolder, CreatesReplacesOrLeavesAlone) {
    const auto dir = test::scratchDir();
    const fs::path target = dir / "out";
    {
        StagedFolder first(target);
        writeVersion(first.path(), "1");
        EXPECT_FALSE(fs::exists(target));  // nothing appears before commit()
        first.commit();
    }
    EXPECT_EQ(contentOf(target), "1a1b");
    {
        StagedFolder abandoned(target);
        writeVersion(abandoned.path(), "2");
    }  // destroyed without commit: the old folder stays, the staging folder goes
    EXPECT_EQ(contentOf(target), "1a1b");
    EXPECT_TRUE(siblingsOf(target).empty());
    {
        StagedFolder second(target);
        writeFileAtomically(second.path() / "a", "3a");  // no "b": the old one must not survive
        second.commit();
    }
    EXPECT_EQ(contentOf(target), "3a-");
    EXPECT_TRUE(siblingsOf(target).empty());
    writeFileAtomically(dir / "file", "x");
    StagedFolder ontoFile(dir / "file");
    EXPECT_THROW(ontoFile.commit(), Error);
    EXPECT_EQ(readTextFile(dir / "file"), "x");
}

// A child commits and dies (SIGKILL) at each step: before the swap the old folder is there, after
// it the new one, and cleanUpStagedFolders() removes the dead process's staging folder.
TEST(StagedFolder, KilledAtEachStepLeavesOldOrNew) {
    const auto dir = test::scratchDir();
    const fs::path target = dir / "out";
    struct Case {
        StagedFolder::Step step;
        const char* expected;
    };
    for (const Case c : {Case{StagedFolder::Step::Synced, "oldaoldb"},
                         Case{StagedFolder::Step::Swapped, "newanewb"},
                         Case{StagedFolder::Step::OldRemoved, "newanewb"}}) {
        fs::remove_all(target);
        {
            StagedFolder old(target);
            writeVersion(old.path(), "old");
            old.commit();
        }
        const pid_t child = ::fork();
        if (child == 0) {
            StagedFolder next(target);
            writeVersion(next.path(), "new");
            next.commit([&](StagedFolder::Step at) {
                if (at == c.step) ::raise(SIGKILL);
            });
            ::_exit(0);
        }
        int status = 0;
        ::waitpid(child, &status, 0);
        ASSERT_TRUE(WIFSIGNALED(status));
        EXPECT_EQ(contentOf(target), c.expected);
        if (c.step != StagedFolder::Step::OldRemoved) EXPECT_FALSE(siblingsOf(target).empty());
        cleanUpStagedFolders(target);
        EXPECT_TRUE(siblingsOf(target).empty());
        EXPECT_EQ(contentOf(target), c.expected);
    }
}

// On a file system without renameat2 flags the old folder is renamed aside first; a kill before
// the new one is in place leaves no target, and the clean-up puts the old folder back.
TEST(StagedFolder, OldFolderMovedAsideByAKilledFallbackIsPutBack) {
    const auto dir = test::scratchDir();
    const fs::path target = dir / "out";
    fs::create_directories(dir / "aside");
    writeVersion(dir / "aside", "old");
    const pid_t child = ::fork();
    if (child == 0) ::_exit(0);
    ::waitpid(child, nullptr, 0);
    const fs::path aside =
        dir / (".out.replaced-" + hostName() + "-" + std::to_string(child) + "-5eed");
    fs::rename(dir / "aside", aside);
    cleanUpStagedFolders(target);
    EXPECT_EQ(contentOf(target), "oldaoldb");
    EXPECT_TRUE(siblingsOf(target).empty());
}

}  // namespace
}  // namespace penumbra
