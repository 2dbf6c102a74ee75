#include <gtest/gtest.h>

#include <atomic>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "penumbra/core/Parallel.h"

using namespace penumbra;

TEST(Parallel, VisitsEveryIndexOnce) {
    for (int threads : {1, 2, 3, 8}) {
        std::vector<std::atomic<int>> hits(1000);
        parallelFor(
            0, 1000, [&](int64_t i) { hits[static_cast<std::size_t>(i)]++; }, threads);
        for (const auto& h : hits) ASSERT_EQ(h.load(), 1) << threads << " threads";
    }
}

TEST(Parallel, RethrowsWorkerException) {
    EXPECT_THROW(parallelFor(
                     0, 100,
                     [](int64_t i) {
                         if (i == 57) throw std::runtime_error("boom");
                     },
                     4),
                 std::runtime_error);
}

TEST(Parallel, EmptyRangeDoesNothing) {
    int calls = 0;
    parallelFor(5, 5, [&](int64_t) { ++calls; });
    EXPECT_EQ(calls, 0);
}
