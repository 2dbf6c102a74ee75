// Volume store read benchmark: for each file given (a .pvol or an HDF5 store, .h5), the time to
// open it and read the middle inline, crossline and time slice of full resolution (and, for a
// store, of its coarsest level and of the level the slice views read between the two, each
// axis's intermediateSliceLevel within kSlicePreviewBudget: the cell names it), with the file
// dropped from the page cache first (posix_fadvise DONTNEED: "cold") and again once cached
// ("warm"); then the whole full-resolution cube, cold.
//   bench_store FILE...
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "penumbra/store/Hdf5Store.h"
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

// "dataset/volume.h5": the folder tells the stores apart.
std::string label(const std::filesystem::path& path) {
    return (path.parent_path().filename() / path.filename()).string();
}

// One line of the table: the open time, and each slice's time, at level 0 or, for a store, at
// `which` level, as the table's cells; a cell of the intermediate line names its level ("—":
// none, level 0 or the coarsest is read instead).
struct Slices {
    double open = 0;
    std::string cells[3];
};

enum class Level { Full, Intermediate, Coarsest };

Slices timeSlices(const std::filesystem::path& path, Level which) {
    Slices t;
    float sink = 0;
    auto cell = [](double ms, int level) {
        char text[64];
        std::snprintf(text, sizeof text, level > 0 ? "%.1f (level %d)" : "%.1f", ms, level);
        return std::string(text);
    };
    if (path.extension() == kStoreFileExtension) {
        std::unique_ptr<VolumeStore> store;
        t.open = ms([&] { store = openHdf5Store(path); });
        const StoreLayout& layout = store->layout();
        const int coarsest = int(layout.levels.size()) - 1;
        for (int axis = 0; axis < 3; ++axis) {
            const auto step = intermediateSliceLevel(layout, axis, kSlicePreviewBudget);
            if (which == Level::Intermediate && !step) {
                t.cells[axis] = "—";
                continue;
            }
            const int level = which == Level::Full       ? 0
                              : which == Level::Coarsest ? coarsest
                                                         : *step;
            const VolumeShape s = layout.levels[std::size_t(level)];
            const int64_t middle[3] = {s.inlines / 2, s.crosslines / 2, s.samples / 2};
            const double time =
                ms([&] { sink += store->slice(level, axis, middle[axis]).values[0]; });
            t.cells[axis] = cell(time, which == Level::Intermediate ? level : 0);
        }
    } else {
        Volume v;
        t.open = ms([&] { v = openVolume(path); });
        const VolumeShape s = v.shape();
        t.cells[0] = cell(ms([&] { sink += v.inlineSlice(s.inlines / 2).values[0]; }), 0);
        t.cells[1] = cell(ms([&] { sink += v.crosslineSlice(s.crosslines / 2).values[0]; }), 0);
        t.cells[2] = cell(ms([&] { sink += v.timeSlice(s.samples / 2).values[0]; }), 0);
    }
    if (sink == 12345.678f) std::printf(" ");
    return t;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: bench_store FILE...\n");
        return 2;
    }
    std::printf(
        "| file | MB | level | cache | open ms | inline ms | crossline ms | time slice ms |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path path = argv[i];
        const double mb = double(std::filesystem::file_size(path)) / 1e6;
        const bool isStore = path.extension() == kStoreFileExtension;
        for (const Level which : {Level::Full, Level::Intermediate, Level::Coarsest}) {
            if (which != Level::Full && !isStore) continue;
            for (const char* cache : {"cold", "warm"}) {
                if (cache[0] == 'c') dropFromPageCache(path);
                const Slices t = timeSlices(path, which);
                std::printf(
                    "| %s | %.0f | %s | %s | %.1f | %s | %s | %s |\n", label(path).c_str(), mb,
                    which == Level::Full           ? "0"
                    : which == Level::Intermediate ? "intermediate"
                                                   : "coarsest",
                    cache, t.open, t.cells[0].c_str(), t.cells[1].c_str(), t.cells[2].c_str());
            }
        }
    }
    std::printf("\n| file | whole cube, cold: ms | MB/s of voxels |\n|---|---|---|\n");
    const double memory = double(::sysconf(_SC_PHYS_PAGES)) * double(::sysconf(_SC_PAGE_SIZE));
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path path = argv[i];
        // A cube larger than half the memory is not read whole (that is the point of the store).
        if (double(std::filesystem::file_size(path)) > 0.5 * memory) {
            std::printf("| %s | (larger than half the memory: not read whole) | |\n",
                        label(path).c_str());
            continue;
        }
        dropFromPageCache(path);
        double bytes = 0;
        const double t = ms([&] {
            if (path.extension() == kStoreFileExtension) {
                bytes = double(openHdf5Store(path)->readLevel(0).byteSize());
            } else {
                const Volume v = openVolume(path);
                volatile uint64_t sum = 0;  // touch every page of the mapping
                for (std::size_t b = 0; b < v.byteSize(); b += 4096) sum += uint8_t(v.data()[b]);
                bytes = double(v.byteSize());
            }
        });
        std::printf("| %s | %.0f | %.0f |\n", label(path).c_str(), t, bytes / 1e6 / (t / 1e3));
    }
    return 0;
}
