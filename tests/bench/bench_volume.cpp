// Native volume benchmark: time to first slice on a 1 GiB volume (open = memory map, then one
// inline), and inline / crossline / time-slice extraction on 512³ float32, with the file dropped
// from the page cache first (posix_fadvise DONTNEED: "cold") and again once it is cached ("warm").
//   bench_volume WORKDIR
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <vector>

#include "penumbra/core/Parallel.h"
#include "penumbra/volume/VolumeFile.h"

using namespace penumbra;

namespace {

double ms(const std::function<void()>& f) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void dropFromPageCache(const std::filesystem::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY);
    if (fd < 0) return;
    ::fdatasync(fd);
    ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
    ::close(fd);
}

void makeVolume(const std::filesystem::path& path, VolumeShape shape, VoxelType type) {
    if (std::filesystem::exists(path)) return;
    VolumeFileWriter writer(path, shape, type, ValueMapping{-1.0, 2.0 / 255.0});
    Volume& v = writer.volume();
    parallelFor(0, shape.inlines, [&](int64_t il) {
        for (int64_t xl = 0; xl < shape.crosslines; ++xl)
            for (int64_t z = 0; z < shape.samples; ++z) {
                const float value =
                    static_cast<float>(((il * 7 + xl * 13 + z * 3) % 255) / 127.0 - 1.0);
                if (type == VoxelType::Float32)
                    v.mutableF32()[v.index(il, xl, z)] = value;
                else
                    v.mutableU8()[v.index(il, xl, z)] =
                        static_cast<uint8_t>((il * 7 + xl * 13 + z * 3) % 255);
            }
    });
    writer.commit();
}

}  // namespace

int main(int argc, char** argv) {
    const std::filesystem::path work = argc > 1 ? argv[1] : "bench-volume";
    std::filesystem::create_directories(work);
    const auto big = work / "gib-uint8.pvol";
    const auto cube = work / "512-float32.pvol";
    std::printf("writing test volumes (once)...\n");
    makeVolume(big, {1024, 1024, 1024}, VoxelType::UInt8);
    makeVolume(cube, {512, 512, 512}, VoxelType::Float32);

    std::printf(
        "\n| volume | file | open (ms) | first inline slice (ms) | time to first slice (ms) "
        "|\n|---|---|---|---|---|\n");
    for (bool cold : {true, false}) {
        if (cold) dropFromPageCache(big);
        Volume v;
        const double open = ms([&] { v = openVolume(big); });
        const double slice = ms([&] { v.inlineSlice(512); });
        std::printf("| 1024³ uint8 (1 GiB) | %s | %.3f | %.2f | %.2f |\n", cold ? "cold" : "warm",
                    open, slice, open + slice);
    }
    std::printf(
        "\n| 512³ float32 | file | inline (ms) | crossline (ms) | time slice (ms) "
        "|\n|---|---|---|---|---|\n");
    for (bool cold : {true, false}) {
        double inl = 0, xl = 0, ts = 0;
        const int repeats = 5;
        std::vector<double> a, b, c;
        for (int r = 0; r < repeats; ++r) {
            if (cold) dropFromPageCache(cube);
            const Volume v = openVolume(cube);
            const int64_t index = 100 + 60 * r;  // a different slice each time
            a.push_back(ms([&] { v.inlineSlice(index); }));
            if (cold) dropFromPageCache(cube);
            b.push_back(ms([&] { v.crosslineSlice(index); }));
            if (cold) dropFromPageCache(cube);
            c.push_back(ms([&] { v.timeSlice(index); }));
        }
        std::sort(a.begin(), a.end());
        std::sort(b.begin(), b.end());
        std::sort(c.begin(), c.end());
        inl = a[repeats / 2], xl = b[repeats / 2], ts = c[repeats / 2];
        std::printf("| 512³ float32 (512 MiB) | %s | %.2f | %.2f | %.2f |\n",
                    cold ? "cold" : "warm", inl, xl, ts);
    }
    return 0;
}
