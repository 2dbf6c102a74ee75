// Dataset folders are replaced whole or not at all: a failed, cancelled, refused or killed import
// leaves the old dataset as it was, and a folder without a complete manifest never opens.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <random>

#include "ChildProcess.h"
#include "KillAtSyscall.h"
#include "SegyTestFiles.h"
#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/seismic/Import.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

// Two SEG-Y files whose datasets differ in shape and content.
struct TwoSurveys {
    fs::path older, newer;
};
TwoSurveys twoSurveys(const fs::path& dir, VolumeShape newerShape = {40, 36, 96}) {
    const auto a = test::smallSurvey({12, 10, 40}, 1);
    const auto b = test::smallSurvey(newerShape, 2);
    writeSegy(dir / "older.sgy", a.volume, a.survey);
    writeSegy(dir / "newer.sgy", b.volume, b.survey);
    return {dir / "older.sgy", dir / "newer.sgy"};
}

// What tells two datasets apart: shape and the exact statistics in the volume header.
struct Fingerprint {
    VolumeShape shape;
    double min = 0, max = 0, mean = 0;
    bool operator==(const Fingerprint&) const = default;
};
Fingerprint fingerprint(const Dataset& d) {
    return {d.volume.shape(), d.info.statistics.min, d.info.statistics.max, d.info.statistics.mean};
}
Fingerprint importedFingerprint(const fs::path& segy, const fs::path& scratch) {
    fs::remove_all(scratch);
    importSegy(segy, scratch);
    return fingerprint(openDataset(scratch));
}

// Names beside `target` that interrupted writes of it left: staging or replaced folders.
std::vector<std::string> leftovers(const fs::path& target) {
    std::vector<std::string> names;
    const std::string prefix = "." + target.filename().string() + ".";
    for (const auto& e : fs::directory_iterator(target.parent_path()))
        if (e.path().filename().string().rfind(prefix, 0) == 0)
            names.push_back(e.path().filename().string());
    return names;
}

ImportOptions replacing() {
    ImportOptions options;
    options.existing = ExistingDataset::Replace;
    return options;
}

}  // namespace

// An existing dataset is replaced only when asked; the refusal changes nothing.
TEST(Dataset, ReplacingAnExistingDatasetMustBeAsked) {
    const auto dir = test::scratchDir();
    const auto files = twoSurveys(dir);
    importSegy(files.older, dir / "ds");
    const Fingerprint old = fingerprint(openDataset(dir / "ds"));
    EXPECT_THROW(importSegy(files.newer, dir / "ds"), DatasetExistsError);
    EXPECT_EQ(fingerprint(openDataset(dir / "ds")), old);
    importSegy(files.newer, dir / "ds", replacing());
    EXPECT_EQ(fingerprint(openDataset(dir / "ds")), importedFingerprint(files.newer, dir / "ref"));
    EXPECT_TRUE(leftovers(dir / "ds").empty());
}

// Cancelled at any point, an import over a dataset leaves the old one (it used to delete
// volume.pvol on any error or Cancel).
TEST(Dataset, CancelledOrFailedImportKeepsTheOldDataset) {
    const auto dir = test::scratchDir();
    const auto files = twoSurveys(dir);
    importSegy(files.older, dir / "ds");
    const Fingerprint old = fingerprint(openDataset(dir / "ds"));
    for (double stopAt : {0.0, 0.05, 0.5, 0.85, 0.95, 0.995}) {
        EXPECT_THROW(
            importSegy(files.newer, dir / "ds", replacing(), [&](double f) { return f < stopAt; }),
            Cancelled);
        EXPECT_EQ(fingerprint(openDataset(dir / "ds")), old) << "cancelled at " << stopAt;
        EXPECT_TRUE(leftovers(dir / "ds").empty()) << "cancelled at " << stopAt;
    }
    // A file that fails half-way (truncated after its headers were scanned) does the same.
    const auto broken = dir / "broken.sgy";
    fs::copy_file(files.newer, broken);
    fs::resize_file(broken, fs::file_size(broken) - 100);
    EXPECT_THROW(importSegy(broken, dir / "ds", replacing()), Error);
    EXPECT_EQ(fingerprint(openDataset(dir / "ds")), old);
}

// A full disk (a file-size limit below the new volume, in a child process) fails with an error
// naming the file, and the old dataset is untouched.
TEST(Dataset, FullDiskKeepsTheOldDataset) {
    const auto dir = test::scratchDir();
    const auto files = twoSurveys(dir, {64, 64, 128});
    importSegy(files.older, dir / "ds");
    const Fingerprint old = fingerprint(openDataset(dir / "ds"));
    const std::string message = test::errorInChild([&] {
        ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG
        const rlimit limit{512 * 1024, 512 * 1024};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        importSegy(files.newer, dir / "ds", replacing());
    });
    EXPECT_NE(message.find("File too large"), std::string::npos) << message;
    EXPECT_NE(message.find("volume.pvol"), std::string::npos) << message;
    EXPECT_EQ(fingerprint(openDataset(dir / "ds")), old);
}

// The new dataset is the new one only: horizon and model files of a replaced synthetic dataset
// do not survive into it.
TEST(Dataset, StaleFilesOfTheOldDatasetDoNotSurvive) {
    const auto dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {24, 20, 48};
    writeSyntheticDataset(SyntheticModel(spec), dir / "ds");
    ASSERT_TRUE(fs::exists(dir / "ds" / "horizon_1.txt"));
    importSegy(twoSurveys(dir).newer, dir / "ds", replacing());
    EXPECT_FALSE(fs::exists(dir / "ds" / "horizon_1.txt"));
    EXPECT_FALSE(fs::exists(dir / "ds" / "synthetic.json"));
    EXPECT_NO_THROW(openDataset(dir / "ds"));
}

// A folder holding files Penumbra did not write is never replaced: that would delete them.
TEST(Dataset, FoldersWithOtherFilesAreNeverReplaced) {
    const auto dir = test::scratchDir();
    const auto files = twoSurveys(dir);
    fs::create_directories(dir / "mine");
    writeFileAtomically(dir / "mine" / "notes.txt", "my notes\n");
    for (const auto existing : {ExistingDataset::Refuse, ExistingDataset::Replace}) {
        ImportOptions options;
        options.existing = existing;
        try {
            importSegy(files.older, dir / "mine", options);
            FAIL() << "a folder with other files was replaced";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("notes.txt"), std::string::npos) << e.what();
        }
        EXPECT_EQ(readTextFile(dir / "mine" / "notes.txt"), "my notes\n");
    }
    // A file where the folder should be is refused too.
    writeFileAtomically(dir / "file", "x");
    EXPECT_THROW(importSegy(files.older, dir / "file", replacing()), Error);
    EXPECT_EQ(readTextFile(dir / "file"), "x");
}

// Without a complete manifest a folder is not a dataset: a volume without survey.json (what a
// kill between the two renames used to leave), a file of another size than listed, or no
// manifest at all.
TEST(Dataset, IncompleteFoldersAreNeverOpened) {
    const auto dir = test::scratchDir();
    importSegy(twoSurveys(dir).older, dir / "ds");
    auto expectRefused = [](const fs::path& folder, const std::string& fragment) {
        try {
            openDataset(folder);
            ADD_FAILURE() << folder << " opened";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
        }
    };
    fs::create_directories(dir / "volume-only");
    fs::copy_file(dir / "ds" / kVolumeFileName, dir / "volume-only" / kVolumeFileName);
    expectRefused(dir / "volume-only", "not a complete Penumbra dataset");
    EXPECT_NO_THROW(openDataset(dir / "volume-only" / kVolumeFileName));  // a lone volume opens
    fs::copy(dir / "ds", dir / "grown", fs::copy_options::recursive);
    std::ofstream(dir / "grown" / kSurveyFileName, std::ios::app) << " ";
    expectRefused(dir / "grown", "where the dataset manifest lists");
    fs::copy(dir / "ds", dir / "no-manifest", fs::copy_options::recursive);
    fs::remove(dir / "no-manifest" / kDatasetManifestName);
    expectRefused(dir / "no-manifest", "not a complete Penumbra dataset");
    expectRefused(dir / "no-manifest" / kVolumeFileName, "not a complete Penumbra dataset");
    EXPECT_NO_THROW(openDataset(dir / "ds" / kVolumeFileName));
    // Issue "Daily-use defects" 3.6: a manifest followed by NUL bytes, a few or 10 GB of them
    // (sparse), is refused at once, without reading the padding.
    fs::copy(dir / "ds", dir / "padded", fs::copy_options::recursive);
    const fs::path manifest = dir / "padded" / kDatasetManifestName;
    fs::resize_file(manifest, fs::file_size(manifest) + 64);
    expectRefused(dir / "padded", "holds NUL bytes");
    fs::resize_file(manifest, uintmax_t(10) << 30);
    expectRefused(dir / "padded", "larger than the 16777216 bytes allowed");
}

// Kills during an import over an existing dataset, at every step of the folder swap and at every
// one of the import's system calls, over 200 (KillAtSyscall.h: no timing involved). Each
// time the folder opens as the old dataset or the new one, and opening it removes what the killed
// process left beside it.
TEST(Dataset, KilledImportLeavesTheOldOrTheNewDataset) {
    const auto dir = test::scratchDir();
    const auto files = twoSurveys(dir);
    const Fingerprint older = importedFingerprint(files.older, dir / "ref-older");
    const Fingerprint newer = importedFingerprint(files.newer, dir / "ref-newer");
    ASSERT_NE(older, newer);
    const fs::path target = dir / "ds";
    // Imports the newer file over a fresh copy of the older dataset in a child killed at `killAt`
    // (or at `step` of the swap); returns what the folder then opens as: 0 old, 1 new, -1 neither.
    auto importKilled = [&](long killAt, std::optional<StagedFolder::Step> step, long* calls) {
        fs::remove_all(target);
        importSegy(files.older, target);
        const test::TracedRun run = test::runKilledAtSyscall(
            [&] {
                ImportOptions options = replacing();
                options.commitObserver = [&](StagedFolder::Step at) {
                    if (step && at == *step) ::raise(SIGKILL);
                };
                importSegy(files.newer, target, options);
            },
            killAt);
        EXPECT_TRUE(run.traced) << "ptrace refused: the kill points cannot be chosen";
        if (calls) *calls = run.syscalls;
        const Fingerprint found = fingerprint(openDataset(target));
        EXPECT_TRUE(leftovers(target).empty()) << "after the open";
        return found == older ? 0 : found == newer ? 1 : -1;
    };
    using Step = StagedFolder::Step;
    EXPECT_EQ(importKilled(0, Step::Synced, nullptr), 0);
    EXPECT_EQ(importKilled(0, Step::Swapped, nullptr), 1);
    EXPECT_EQ(importKilled(0, Step::OldRemoved, nullptr), 1);
    long total = 0;
    ASSERT_EQ(importKilled(0, std::nullopt, &total), 1);
    ASSERT_GE(total, 200) << "fewer than 200 kill points";
    int counts[3] = {0, 0, 0};  // neither, old, new
    long firstNew = 0;
    for (long at = 1; at <= total; ++at) {
        const int found = importKilled(at, std::nullopt, nullptr);
        ++counts[found + 1];
        if (found == 1 && !firstNew) firstNew = at;
    }
    std::printf(
        "[ figures  ] %ld kills, one at each system call of an import: %d old, %d new, %d "
        "neither (new from call %ld)\n",
        total, counts[1], counts[2], counts[0], firstNew);
    EXPECT_EQ(counts[0], 0);
    EXPECT_GT(counts[1], 0);  // kills before the swap, which is near the end, leave the old one
    EXPECT_GT(counts[2], 0);  // the last call is after it
}
