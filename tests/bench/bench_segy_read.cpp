// SEG-Y read throughput: scan (every trace header) plus reading every trace into a float32
// volume in memory, the same work segyio.tools.cube does. Prints MB/s of SEG-Y file.
//   bench_segy_read FILE [repeats]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "penumbra/core/Error.h"
#include "penumbra/seismic/Segy.h"

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: bench_segy_read FILE [repeats]\n");
        return 2;
    }
    const int repeats = argc > 2 ? std::atoi(argv[2]) : 3;
    const double megabytes = std::filesystem::file_size(argv[1]) / 1e6;
    double best = 1e30;
    try {
        for (int r = 0; r < repeats; ++r) {
            const auto t0 = std::chrono::steady_clock::now();
            const penumbra::SegyInfo info = penumbra::scanSegy(argv[1]);
            const penumbra::Volume volume = penumbra::readSegyVolume(info);
            const double s =
                std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            best = std::min(best, s);
            std::printf("run %d: %.3f s, %.0f MB/s (%lld samples)\n", r + 1, s, megabytes / s,
                        static_cast<long long>(volume.shape().voxelCount()));
        }
    } catch (const penumbra::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 1;
    }
    std::printf("best: %.3f s, %.0f MB/s of SEG-Y\n", best, megabytes / best);
    return 0;
}
