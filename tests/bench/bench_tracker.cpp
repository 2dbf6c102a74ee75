// Horizon tracking speed: 1000 × 1000 traces of the synthetic survey (64 samples, SNR 8), one
// seed per fault block, best of 3 runs, on 2 threads and, as the peer from the same run, on 1
// (there is no tracker among the Debian packages to compare with). Also times hole filling.
//   bench_tracker [--traces N] [--samples N] [--repeats N]
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>

#include "penumbra/horizons/Gridding.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;

namespace {

double seconds(const std::function<void()>& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
    int64_t traces = 1000, samples = 64;
    int repeats = 3;
    for (int i = 1; i + 1 < argc; i += 2) {
        if (!std::strcmp(argv[i], "--traces")) traces = std::atoll(argv[i + 1]);
        if (!std::strcmp(argv[i], "--samples")) samples = std::atoll(argv[i + 1]);
        if (!std::strcmp(argv[i], "--repeats")) repeats = std::atoi(argv[i + 1]);
    }
    SyntheticSpec spec;
    spec.shape = {traces, traces, samples};
    const SyntheticModel model(spec);
    Volume volume = Volume::allocate(spec.shape, VoxelType::Float32);
    std::printf("generating %lld × %lld × %lld float32...\n", (long long)traces, (long long)traces,
                (long long)samples);
    model.fill(volume);
    const TrueHorizon truth = model.trueHorizons()[1];
    const auto seeds = seedsPerFaultBlock(truth, traces);

    std::printf(
        "| traces | seeds | threads | tracked | best of %d (s) | traces/s "
        "|\n|---|---|---|---|---|---|\n",
        repeats);
    TrackResult last;
    for (int threads : {2, 1}) {
        double best = 1e30;
        for (int r = 0; r < repeats; ++r)
            best = std::min(best,
                            seconds([&] { last = trackHorizon(volume, seeds, {}, {}, threads); }));
        int64_t tracked = 0;
        for (float z : last.z) tracked += !std::isnan(z);
        std::printf("| %lld × %lld | %zu | %d | %lld | %.3f | %.2e |\n", (long long)traces,
                    (long long)traces, seeds.size(), threads, (long long)tracked, best,
                    double(tracked) / best);
    }
    // Hole filling of the tracked grid (fault gaps, 100 m reach).
    HorizonGrid grid(traces, traces);
    for (std::size_t t = 0; t < last.z.size(); ++t)
        if (!std::isnan(last.z[t]))
            grid.set(int64_t(t) / traces, int64_t(t) % traces, last.z[t], HorizonCell::Tracked);
    int64_t filled = 0;
    const double fill = seconds([&] { filled = fillHoles(grid, GriddingParams{}); });
    std::printf("\nhole filling (IDW, 100 m reach, 2 threads): %lld cells in %.3f s\n",
                (long long)filled, fill);
    return 0;
}
