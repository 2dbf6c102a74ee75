#pragma once

// Helpers shared by the C++ tests: where the shared SEG-Y crops are, and a fresh scratch folder.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace penumbra::test {

inline std::filesystem::path envPath(const char* name, const char* fallback) {
    const char* value = std::getenv(name);
    return value && *value ? std::filesystem::path(value) : std::filesystem::path(fallback);
}

// Folder with small.sgy and f3.sgy (../shared/data beside the checkout).
inline std::filesystem::path dataDir() {
    return envPath("PENUMBRA_TEST_DATA", "../shared/data");
}

inline std::filesystem::path sourceDir() {
    return envPath("PENUMBRA_SOURCE_DIR", ".");
}
inline std::filesystem::path binaryDir() {
    return envPath("PENUMBRA_BINARY_DIR", ".");
}

// A scratch folder unique to the running test case, emptied first.
inline std::filesystem::path scratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::filesystem::path dir = envPath("PENUMBRA_TEST_SCRATCH", "test-scratch");
    if (info) dir /= std::string(info->test_suite_name()) + "." + info->name();
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

}  // namespace penumbra::test

// Skips (visibly) when one of the shared SEG-Y crops is absent, e.g. in a clone outside /work.
#define PENUMBRA_REQUIRE_DATA(file)                                                               \
    do {                                                                                          \
        if (!std::filesystem::exists(penumbra::test::dataDir() / (file)))                         \
            GTEST_SKIP() << "shared test data missing: " << (penumbra::test::dataDir() / (file)); \
    } while (0)
