#pragma once

// Helpers shared by the C++ tests: where the shared SEG-Y crops are, and a fresh scratch folder.
#include <gtest/gtest.h>

#include <cstdio>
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

namespace penumbra::test {
// CI sets PENUMBRA_REQUIRE_TEST_DATA=1 (.ci/run), where ../shared/data always exists: there a
// missing crop is a failure. A fresh clone without it skips, loudly.
inline bool testDataRequired() {
    const char* value = std::getenv("PENUMBRA_REQUIRE_TEST_DATA");
    return value && std::string(value) == "1";
}
}  // namespace penumbra::test

#define PENUMBRA_REQUIRE_DATA(file)                                                             \
    do {                                                                                        \
        const auto required_ = penumbra::test::dataDir() / (file);                              \
        if (!std::filesystem::exists(required_)) {                                              \
            if (penumbra::test::testDataRequired())                                             \
                FAIL() << "shared test data missing: " << required_                             \
                       << " (PENUMBRA_REQUIRE_TEST_DATA=1)";                                    \
            std::fprintf(stderr, "SKIPPED: shared test data missing: %s\n", required_.c_str()); \
            GTEST_SKIP() << "shared test data missing: " << required_;                          \
        }                                                                                       \
    } while (0)
