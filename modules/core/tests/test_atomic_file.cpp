#include <gtest/gtest.h>

#include <filesystem>

#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

using namespace penumbra;

TEST(AtomicFile, ReplacesContentsAndLeavesNoTemporary) {
    const auto dir = test::scratchDir();
    const auto target = dir / "file.txt";
    writeFileAtomically(target, "old");
    writeFileAtomically(target, "new contents");
    EXPECT_EQ(readTextFile(target), "new contents");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, UncommittedWriterKeepsOldFile) {
    const auto dir = test::scratchDir();
    const auto target = dir / "file.txt";
    writeFileAtomically(target, "old");
    {
        AtomicFileWriter writer(target);
        writer.write("half of the new");
        EXPECT_TRUE(std::filesystem::exists(writer.temporaryPath()));
    }
    EXPECT_EQ(readTextFile(target), "old");
    int entries = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
    EXPECT_EQ(entries, 1);
}

TEST(AtomicFile, MissingFileErrorNamesTheFile) {
    const auto path = test::scratchDir() / "absent.json";
    try {
        readTextFile(path);
        FAIL() << "expected an error";
    } catch (const Error& e) {
        EXPECT_EQ(e.path(), path.string());
        EXPECT_NE(std::string(e.what()).find("file not found"), std::string::npos);
    }
}

TEST(AtomicFile, UnwritableFolderGivesError) {
    EXPECT_THROW(writeFileAtomically("/nonexistent-folder/x.txt", "x"), Error);
}
