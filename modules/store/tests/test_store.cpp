#include <gtest/gtest.h>
#include <hdf5.h>
#include <sys/stat.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <thread>

#include "TestSupport.h"
#include "penumbra/core/Error.h"
#include "penumbra/store/BrickCache.h"
#include "penumbra/store/Hdf5Store.h"
#include "penumbra/volume/Statistics.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

// Amplitudes that differ at every voxel and along every axis, so that a transposed or shifted
// read cannot pass.
Volume makeVolume(VolumeShape shape, VoxelType type) {
    Volume v = Volume::allocate(
        shape, type, type == VoxelType::UInt8 ? ValueMapping{-2.0, 0.0157} : ValueMapping{});
    for (int64_t il = 0; il < shape.inlines; ++il)
        for (int64_t xl = 0; xl < shape.crosslines; ++xl)
            for (int64_t z = 0; z < shape.samples; ++z) {
                const double a = std::sin(0.37 * il + 0.11 * xl * xl) * std::cos(0.05 * z) +
                                 0.01 * double((il * 31 + xl * 7 + z * 3) % 17);
                if (type == VoxelType::Float32)
                    v.mutableF32()[v.index(il, xl, z)] = static_cast<float>(100.0 * a);
                else
                    v.mutableU8()[v.index(il, xl, z)] =
                        static_cast<uint8_t>(std::clamp(std::lround(127.5 + 120.0 * a), 0L, 255L));
            }
    return v;
}

Survey surveyFor(VolumeShape shape) {
    Survey s;
    s.name = "store test";
    s.inlines = {100, 100 + 2 * int(shape.inlines - 1), 2};
    s.crosslines = {300, 300 + int(shape.crosslines) - 1, 1};
    s.z = {ZDomain::Time, ZUnit::Milliseconds, 400.0, 4.0, int(shape.samples)};
    s.transform = {605000.0, 25.0, 0.5, 6070000.0, -0.5, 25.0};
    s.epsg = 23031;
    return s;
}

// Writes `volume` through the writer, in uneven slabs (the writer must not care).
fs::path writeStore(const fs::path& path, const Volume& volume, StoreWriteOptions options = {}) {
    Hdf5StoreWriter writer(path, volume.shape(), volume.type(), volume.mapping(), options);
    const VolumeShape s = volume.shape();
    const std::size_t inlineBytes =
        std::size_t(s.crosslines * s.samples) * voxelBytes(volume.type());
    for (int64_t il = 0; il < s.inlines;) {
        const int64_t count = std::min<int64_t>(il % 3 + 1, s.inlines - il);
        writer.appendInlines(volume.data() + std::size_t(il) * inlineBytes, count);
        il += count;
    }
    writer.commit(surveyFor(s), computeStatistics(volume));
    return path;
}

// The mean of level 0 over the 2^L box a voxel of level L covers (for shapes divisible by 2^L).
double directBoxMean(const Volume& fine, int level, int64_t il, int64_t xl, int64_t z) {
    const int64_t n = int64_t(1) << level;
    double sum = 0.0;
    for (int64_t a = 0; a < n; ++a)
        for (int64_t b = 0; b < n; ++b)
            for (int64_t c = 0; c < n; ++c) {
                const int64_t i = fine.index(il * n + a, xl * n + b, z * n + c);
                sum += fine.type() == VoxelType::Float32 ? fine.f32()[i] : fine.u8()[i];
            }
    return sum / double(n * n * n);
}

void expectRefused(const fs::path& path, const std::string& fragment) {
    try {
        openHdf5Store(path);
        FAIL() << "expected an error for " << path;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

}  // namespace

TEST(VolumeStore, LevelShapesHalveUntilNoAxisExceeds128) {
    const auto levels = levelShapes({1000, 300, 129});
    ASSERT_EQ(levels.size(), 4u);
    EXPECT_EQ(levels[1], (VolumeShape{500, 150, 65}));
    EXPECT_EQ(levels[2], (VolumeShape{250, 75, 33}));
    EXPECT_EQ(levels[3], (VolumeShape{125, 38, 17}));
    EXPECT_EQ(levelShapes({128, 128, 128}).size(), 1u);
}

TEST(VolumeStore, RoundTripKeepsEveryVoxelTheSurveyAndTheStatistics) {
    const fs::path dir = test::scratchDir();
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8})
        for (StoreCompression compression : {StoreCompression::None, StoreCompression::Deflate}) {
            SCOPED_TRACE(std::string(toString(type)) + " " + toString(compression));
            const Volume volume = makeVolume({37, 21, 150}, type);  // nothing a multiple of 16
            const fs::path path =
                dir / (std::string(toString(type)) + toString(compression) + ".h5");
            writeStore(path, volume, {.brickSize = 16, .compression = compression});
            const auto store = openHdf5Store(path);
            EXPECT_EQ(store->layout().type, type);
            EXPECT_EQ(store->layout().mapping, volume.mapping());
            EXPECT_EQ(store->layout().compression, compression);
            EXPECT_EQ(store->layout().levels, levelShapes(volume.shape()));
            EXPECT_EQ(store->survey(), surveyFor(volume.shape()));
            const Volume back = store->readLevel(0);
            ASSERT_EQ(back.shape(), volume.shape());
            EXPECT_EQ(std::memcmp(back.data(), volume.data(), volume.byteSize()), 0);
            const VolumeStatistics expected = computeStatistics(volume);
            EXPECT_EQ(store->statistics().histogram, expected.histogram);
            EXPECT_EQ(store->statistics().min, expected.min);
            EXPECT_EQ(store->statistics().mean, expected.mean);
            // A box across brick boundaries reads what the volume holds there.
            const VoxelBox box{{13, 5, 30}, {20, 12, 40}};
            std::vector<std::byte> raw(std::size_t(box.voxelCount()) * voxelBytes(type));
            store->read(0, box, raw.data());
            const std::size_t bytes = voxelBytes(type);
            for (int64_t i = 0; i < box.size[0]; ++i)
                for (int64_t j = 0; j < box.size[1]; ++j)
                    for (int64_t k = 0; k < box.size[2]; ++k)
                        ASSERT_EQ(
                            std::memcmp(
                                raw.data() +
                                    std::size_t((i * box.size[1] + j) * box.size[2] + k) * bytes,
                                volume.data() +
                                    std::size_t(volume.index(13 + i, 5 + j, 30 + k)) * bytes,
                                bytes),
                            0);
        }
}

TEST(VolumeStore, SlicesEqualTheVolumesSlices) {
    const fs::path dir = test::scratchDir();
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        const Volume volume = makeVolume({19, 23, 29}, type);
        const auto store = openHdf5Store(writeStore(dir / "slices.h5", volume, {.brickSize = 8}));
        for (int64_t i : {0, 7, 18})
            EXPECT_EQ(store->inlineSlice(0, i).values, volume.inlineSlice(i).values);
        for (int64_t i : {0, 8, 22})
            EXPECT_EQ(store->crosslineSlice(0, i).values, volume.crosslineSlice(i).values);
        for (int64_t i : {0, 9, 28})
            EXPECT_EQ(store->timeSlice(0, i).values, volume.timeSlice(i).values);
        EXPECT_THROW(store->inlineSlice(0, 19), Error);
        fs::remove(dir / "slices.h5");
    }
}

// A trace read from the store is the volume's trace (uint8 codes mapped back), directly and through
// a brick cache; an index outside the level is refused with the file named.
TEST(VolumeStore, TracesEqualTheVolumesTraces) {
    const fs::path dir = test::scratchDir();
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        const Volume volume = makeVolume({19, 23, 29}, type);
        const std::shared_ptr<const VolumeStore> store =
            openHdf5Store(writeStore(dir / "traces.h5", volume, {.brickSize = 8}));
        const BrickCache cache(store, std::size_t{1} << 20);
        std::vector<float> expected(29), fromStore(29), fromCache(29);
        for (auto [il, xl] : {std::pair<int64_t, int64_t>{0, 0}, {7, 8}, {18, 22}, {9, 15}}) {
            volume.readTrace(il, xl, expected.data());
            store->readTrace(0, il, xl, fromStore.data());
            cache.readTrace(0, il, xl, fromCache.data());
            EXPECT_EQ(fromStore, expected) << il << "," << xl;
            EXPECT_EQ(fromCache, expected) << il << "," << xl;
        }
        try {
            store->readTrace(0, 19, 0, fromStore.data());
            ADD_FAILURE() << "inline 19 of 19 read";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("traces.h5"), std::string::npos) << e.what();
        }
        EXPECT_THROW(store->readTrace(0, 0, -1, fromStore.data()), Error);
        fs::remove(dir / "traces.h5");
    }
}

// An uncompressed store's partial reads (HDF5 reads only the selected bytes of a chunk) and a
// compressed one's (whole chunks through the filter and the chunk cache) give the same voxels
// for boxes of every alignment, inside one chunk, across chunks and at a level's far edges.
TEST(VolumeStore, UncompressedAndCompressedStoresReadEveryBoxAlike) {
    const fs::path dir = test::scratchDir();
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        SCOPED_TRACE(toString(type));
        const Volume volume = makeVolume({45, 38, 70}, type);
        const auto plain = openHdf5Store(writeStore(dir / "plain.h5", volume, {.brickSize = 16}));
        const auto packed =
            openHdf5Store(writeStore(dir / "packed.h5", volume,
                                     {.brickSize = 16, .compression = StoreCompression::Deflate}));
        const std::size_t bytes = voxelBytes(type);
        for (int level = 0; level < int(plain->layout().levels.size()); ++level) {
            const VolumeShape s = plain->layout().levels[std::size_t(level)];
            const std::array<int64_t, 3> dims{s.inlines, s.crosslines, s.samples};
            for (int pattern = 0; pattern < 12; ++pattern) {
                VoxelBox box;
                for (std::size_t a = 0; a < 3; ++a) {
                    // Begins on, before and after chunk edges; sizes of one voxel to the end.
                    box.begin[a] =
                        std::min<int64_t>((pattern * 7 + int64_t(a) * 5) % 19, dims[a] - 1);
                    const int64_t room = dims[a] - box.begin[a];
                    box.size[a] = pattern % 4 == 0   ? 1
                                  : pattern % 4 == 1 ? room
                                                     : 1 + (pattern * 11 + int64_t(a)) % room;
                }
                SCOPED_TRACE("level " + std::to_string(level) + " pattern " +
                             std::to_string(pattern));
                std::vector<std::byte> fromPlain(std::size_t(box.voxelCount()) * bytes),
                    fromPacked(fromPlain.size());
                plain->read(level, box, fromPlain.data());
                packed->read(level, box, fromPacked.data());
                ASSERT_EQ(std::memcmp(fromPlain.data(), fromPacked.data(), fromPlain.size()), 0);
            }
        }
        fs::remove(dir / "plain.h5");
        fs::remove(dir / "packed.h5");
    }
}

// The preview of a slice from a coarse level: every cell is the coarse voxel covering it, and
// from level 0 itself the preview is the slice.
TEST(VolumeStore, PreviewSlicesTakeTheCoarseVoxelCoveringEachCell) {
    const fs::path dir = test::scratchDir();
    const Volume volume = makeVolume({300, 140, 133}, VoxelType::Float32);
    const auto store = openHdf5Store(writeStore(dir / "preview.h5", volume, {.brickSize = 32}));
    ASSERT_EQ(store->layout().levels.size(), 3u);  // 300 → 150 → 75 inlines
    const VolumeShape full = volume.shape();
    EXPECT_EQ(previewSlice(volume, 0, 0, 17, full).values, volume.inlineSlice(17).values);
    EXPECT_EQ(previewSlice(volume, 0, 1, 139, full).values, volume.crosslineSlice(139).values);
    EXPECT_EQ(previewSlice(volume, 0, 2, 132, full).values, volume.timeSlice(132).values);
    const Volume coarse = store->readLevel(2);  // 75 × 35 × 34: the last sample covers 1 of 4
    const struct {
        int axis;
        int64_t index;
    } cases[] = {{0, 0}, {0, 299}, {1, 77}, {2, 132}, {2, 5}};
    for (const auto& c : cases) {
        SCOPED_TRACE("axis " + std::to_string(c.axis) + " index " + std::to_string(c.index));
        const Slice2D p = previewSlice(coarse, 2, c.axis, c.index, full);
        const Slice2D exact = c.axis == 0   ? volume.inlineSlice(c.index)
                              : c.axis == 1 ? volume.crosslineSlice(c.index)
                                            : volume.timeSlice(c.index);
        ASSERT_EQ(p.width, exact.width);
        ASSERT_EQ(p.height, exact.height);
        for (int64_t row = 0; row < p.height; ++row)
            for (int64_t column = 0; column < p.width; ++column) {
                std::array<int64_t, 3> at{};
                at[std::size_t(c.axis)] = c.index / 4;
                at[c.axis == 1 ? 0 : 1] = column / 4;
                at[c.axis == 2 ? 0 : 2] = row / 4;
                ASSERT_EQ(p.at(column, row), coarse.amplitude(at[0], at[1], at[2]))
                    << column << ", " << row;
            }
    }
    EXPECT_THROW(previewSlice(coarse, 2, 1, 140, full), Error);
    EXPECT_THROW(previewSlice(coarse, 2, 3, 0, full), Error);
}

// slice() reads a brick layer at a time: the same slice as the axis's own function, the
// fraction read after each layer, and Cancelled once the callback says so.
TEST(VolumeStore, SlicesReadByBrickLayersCanBeCancelled) {
    const fs::path dir = test::scratchDir();
    const Volume volume = makeVolume({300, 140, 133}, VoxelType::UInt8);
    const auto store = openHdf5Store(writeStore(dir / "layers.h5", volume, {.brickSize = 32}));
    for (int axis = 0; axis < 3; ++axis) {
        SCOPED_TRACE("axis " + std::to_string(axis));
        std::vector<double> fractions;
        const Slice2D s = store->slice(0, axis, 77, [&](double f) {
            fractions.push_back(f);
            return true;
        });
        const Slice2D exact = axis == 0   ? volume.inlineSlice(77)
                              : axis == 1 ? volume.crosslineSlice(77)
                                          : volume.timeSlice(77);
        EXPECT_EQ(s.width, exact.width);
        EXPECT_EQ(s.values, exact.values);
        // Layers of 32 across the slice: 140 crosslines for an inline (5), 300 inlines else (10).
        ASSERT_EQ(fractions.size(), axis == 0 ? 5u : 10u);
        EXPECT_TRUE(std::is_sorted(fractions.begin(), fractions.end()));
        EXPECT_EQ(fractions.back(), 1.0);
        int calls = 0;
        EXPECT_THROW(store->slice(0, axis, 77, [&](double) { return ++calls < 2; }), Cancelled);
        EXPECT_EQ(calls, 2);  // stopped after the second layer
    }
    EXPECT_THROW(store->slice(0, 3, 0), Error);
    EXPECT_THROW(store->slice(0, 1, 140), Error);
}

// A slice read at a coarse level, upsampled, is the preview that level's volume gives.
TEST(VolumeStore, UpsampledSlicesOfALevelAreItsPreview) {
    const fs::path dir = test::scratchDir();
    const Volume volume = makeVolume({300, 140, 133}, VoxelType::Float32);
    const auto store = openHdf5Store(writeStore(dir / "upsampled.h5", volume, {.brickSize = 32}));
    const Volume coarse = store->readLevel(1);
    const VolumeShape full = volume.shape();
    EXPECT_EQ(upsampledSlice(store->inlineSlice(1, 149), 1, 0, full).values,
              previewSlice(coarse, 1, 0, 299, full).values);
    EXPECT_EQ(upsampledSlice(store->crosslineSlice(1, 38), 1, 1, full).values,
              previewSlice(coarse, 1, 1, 77, full).values);
    EXPECT_EQ(upsampledSlice(store->timeSlice(1, 66), 1, 2, full).values,
              previewSlice(coarse, 1, 2, 132, full).values);
    EXPECT_THROW(upsampledSlice(Slice2D{}, 1, 0, full), Error);
}

// The level read between the coarsest preview and level 0: on a 40 GB survey (2500 × 2000 ×
// 2000 float32, 64³ bricks of 1 MiB) a time slice crosses 40 × 32 bricks at level 0, 20 × 16 at
// level 1, 10 × 8 at 2 and 5 × 4 at 3.
TEST(VolumeStore, IntermediateSliceLevelIsTheFinestWithinTheBudget) {
    StoreLayout big;
    big.type = VoxelType::Float32;
    big.levels = levelShapes({2500, 2000, 2000});
    ASSERT_EQ(big.levels.size(), 6u);
    constexpr uint64_t MiB = 1 << 20;
    EXPECT_EQ(sliceBrickBytes(big, 0, 2), 1280 * MiB);
    EXPECT_EQ(sliceBrickBytes(big, 3, 2), 20 * MiB);
    EXPECT_EQ(sliceBrickBytes(big, 0, 0), 32 * 32 * MiB);
    EXPECT_EQ(intermediateSliceLevel(big, 2, 64 * MiB), 3);
    EXPECT_EQ(intermediateSliceLevel(big, 1, 64 * MiB), 3);  // 40 × 32 bricks, as the time slice
    EXPECT_EQ(intermediateSliceLevel(big, 0, 64 * MiB), 2);  // 8 × 8 bricks at level 2
    EXPECT_EQ(intermediateSliceLevel(big, 2, 80 * MiB), 2);
    EXPECT_EQ(intermediateSliceLevel(big, 2, 1280 * MiB), std::nullopt);  // level 0 fits
    EXPECT_EQ(intermediateSliceLevel(big, 2, 5 * MiB), std::nullopt);     // only the coarsest fits
    StoreLayout small = big;  // uint8: a quarter of the bytes
    small.type = VoxelType::UInt8;
    small.levels = levelShapes({400, 300, 200});  // 7 × 5 bricks a time slice: 8.75 MiB
    EXPECT_EQ(intermediateSliceLevel(small, 2, 64 * MiB), std::nullopt);
}

// Three levels (512 → 256 → 128 samples); level 2 is the iterated 2× mean, compared with one
// direct 4 × 4 × 4 box mean of level 0. float32: each level rounds its double mean to float once,
// so two levels differ from the direct mean by at most 2 float roundings, < 2.5e-7 of the largest
// |amplitude| (100). uint8: each level rounds half up (≤ 0.5 code), the direct mean is rounded
// too (≤ 0.5): integers at most 1 code apart.
TEST(VolumeStore, CoarseLevelsAreTheBoxFilterOfLevelZero) {
    const fs::path dir = test::scratchDir();
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        SCOPED_TRACE(toString(type));
        const Volume volume = makeVolume({24, 16, 512}, type);
        const auto store = openHdf5Store(writeStore(dir / "levels.h5", volume, {.brickSize = 16}));
        ASSERT_EQ(store->layout().levels.size(), 3u);
        for (int level : {1, 2}) {
            const Volume coarse = store->readLevel(level);
            double worst = 0.0;
            for (int64_t il = 0; il < coarse.shape().inlines; ++il)
                for (int64_t xl = 0; xl < coarse.shape().crosslines; ++xl)
                    for (int64_t z = 0; z < coarse.shape().samples; ++z) {
                        const double direct = directBoxMean(volume, level, il, xl, z);
                        const int64_t i = coarse.index(il, xl, z);
                        const double got =
                            type == VoxelType::Float32 ? coarse.f32()[i] : coarse.u8()[i];
                        worst = std::max(worst, type == VoxelType::Float32
                                                    ? std::abs(got - direct)
                                                    : std::abs(got - std::floor(direct + 0.5)));
                    }
            EXPECT_LE(worst, type == VoxelType::Float32 ? 100.0 * 2.5e-7 : 1.0)
                << "level " << level;
        }
        fs::remove(dir / "levels.h5");
    }
}

// At an odd edge a coarse voxel averages only the voxels that exist.
TEST(VolumeStore, OddEdgesAverageTheVoxelsThatExist) {
    const float first[] = {1, 2, 3, 4, 5, 6};  // 2 crosslines × 3 samples
    const float second[] = {7, 8, 9, 10, 11, 12};
    float coarse[2] = {};
    downsampleInlines(VoxelType::Float32, reinterpret_cast<const std::byte*>(first),
                      reinterpret_cast<const std::byte*>(second), 2, 3,
                      reinterpret_cast<std::byte*>(coarse));
    EXPECT_EQ(coarse[0], (1 + 2 + 4 + 5 + 7 + 8 + 10 + 11) / 8.0f);
    EXPECT_EQ(coarse[1], (3 + 6 + 9 + 12) / 4.0f);
    downsampleInlines(VoxelType::Float32, reinterpret_cast<const std::byte*>(first), nullptr, 2, 3,
                      reinterpret_cast<std::byte*>(coarse));
    EXPECT_EQ(coarse[1], (3 + 6) / 2.0f);
    const uint8_t codes[] = {1, 2, 2, 2};  // mean 1.75 → 2; {1, 2} → 1.5 → 2 (half up)
    uint8_t code = 0;
    downsampleInlines(VoxelType::UInt8, reinterpret_cast<const std::byte*>(codes), nullptr, 2, 2,
                      reinterpret_cast<std::byte*>(&code));
    EXPECT_EQ(code, 2);
}

TEST(VolumeStore, StreamedStatisticsEqualTheInMemoryOnes) {
    const fs::path dir = test::scratchDir();
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        const Volume volume = makeVolume({33, 17, 40}, type);
        const auto store = openHdf5Store(writeStore(dir / "stats.h5", volume, {.brickSize = 8}));
        const VolumeStatistics expected = computeStatistics(volume),
                               got = computeStatistics(*store);
        EXPECT_EQ(got.min, expected.min);
        EXPECT_EQ(got.max, expected.max);
        EXPECT_EQ(got.count, expected.count);
        EXPECT_EQ(got.histogram, expected.histogram);
        // Sums in another order: 1e-12 relative is far above double rounding over 22 440 values.
        EXPECT_NEAR(got.mean, expected.mean, 1e-12 * std::max(1.0, std::abs(expected.rms)));
        EXPECT_NEAR(got.rms, expected.rms, 1e-12 * expected.rms);
        EXPECT_EQ(got.percentile(0.5), expected.percentile(0.5));
        fs::remove(dir / "stats.h5");
    }
}

TEST(VolumeStore, NothingAppearsUntilCommitAndAnAbandonedWriteLeavesNothing) {
    const fs::path dir = test::scratchDir() / "abandoned";
    fs::create_directories(dir);
    const Volume volume = makeVolume({10, 4, 5}, VoxelType::Float32);
    {
        Hdf5StoreWriter writer(dir / "v.h5", volume.shape(), volume.type());
        writer.appendInlines(volume.data(), 4);
        EXPECT_FALSE(fs::exists(dir / "v.h5"));
        EXPECT_THROW(writer.commit(surveyFor(volume.shape()), {}), Error);  // 4 of 10 inlines
    }
    EXPECT_TRUE(fs::is_empty(dir));
}

TEST(VolumeStore, DamagedOrForeignFilesAreRefusedWithTheFileNamed) {
    const fs::path dir = test::scratchDir() / "damaged";
    fs::create_directories(dir);
    const Volume volume = makeVolume({40, 30, 50}, VoxelType::Float32);
    const fs::path good = writeStore(dir / "good.h5", volume, {.brickSize = 16});

    std::ofstream(dir / "text.h5") << "not an HDF5 file at all\n";
    expectRefused(dir / "text.h5", "not an HDF5 file");
    expectRefused(dir / "missing.h5", "not found");
    ASSERT_EQ(::mkfifo((dir / "fifo.h5").c_str(), 0600), 0);
    expectRefused(dir / "fifo.h5", "FIFO");

    // Truncated: the voxels' chunks (written before the attributes and the index) are cut off.
    const auto size = fs::file_size(good);
    for (const double keep : {0.5, 0.95}) {
        const fs::path cut = dir / ("cut" + std::to_string(int(keep * 100)) + ".h5");
        fs::copy_file(good, cut, fs::copy_options::overwrite_existing);
        fs::resize_file(cut, static_cast<uintmax_t>(double(size) * keep));
        try {
            const auto store = openHdf5Store(cut);
            store->readLevel(0);
            FAIL() << "a truncated store read without an error";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(cut.string()), std::string::npos) << e.what();
        }
    }

    // Bytes overwritten inside the voxels of a compressed store: deflate's checks catch it.
    const fs::path packed = writeStore(dir / "packed.h5", volume,
                                       {.brickSize = 16, .compression = StoreCompression::Deflate});
    {
        std::fstream f(packed, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(static_cast<std::streamoff>(fs::file_size(packed) / 3));
        const std::string junk(4096, '\x5a');
        f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
    }
    try {
        openHdf5Store(packed)->readLevel(0);
        FAIL() << "a damaged compressed store read without an error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(packed.string()), std::string::npos) << e.what();
    }
}

// The brick cache reads what the store holds, for any box, from several threads at once.
TEST(BrickCache, ReadsEqualTheStoreFromSeveralThreads) {
    const fs::path dir = test::scratchDir();
    const Volume volume = makeVolume({45, 33, 150}, VoxelType::Float32);
    std::shared_ptr<const VolumeStore> store =
        openHdf5Store(writeStore(dir / "cache.h5", volume, {.brickSize = 16}));
    const BrickCache cache(store, 64 * 16 * 16 * 16 * 4);  // 64 of the level's 3·3·10 bricks
    std::vector<std::thread> threads;
    std::atomic<int> mismatches{0};
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (int n = 0; n < 40; ++n) {
                const int64_t a = (n * 7 + t * 13) % 40, b = (n * 5 + t) % 30,
                              c = (n * 11 + t * 3) % 140;
                const VoxelBox box{{a, b, c},
                                   {45 - a, std::min<int64_t>(33 - b, 1 + n % 20), 150 - c}};
                std::vector<std::byte> viaCache(std::size_t(box.voxelCount()) * 4),
                    direct(viaCache.size());
                cache.read(0, box, viaCache.data());
                store->read(0, box, direct.data());
                if (viaCache != direct) ++mismatches;
            }
        });
    for (auto& thread : threads) thread.join();
    EXPECT_EQ(mismatches.load(), 0);
    EXPECT_LE(cache.counters().residentBytes, cache.budget());
    EXPECT_EQ(cache.inlineSlice(1, 7).values, store->inlineSlice(1, 7).values);
}

// Under a budget of two bricks, the least recently used one goes first, and a brick larger than
// the budget is returned but never kept.
TEST(BrickCache, EvictsTheLeastRecentlyUsedBrickUnderATinyBudget) {
    const fs::path dir = test::scratchDir();
    const Volume volume = makeVolume({32, 16, 16}, VoxelType::UInt8);
    std::shared_ptr<const VolumeStore> store = openHdf5Store(
        writeStore(dir / "tiny.h5", volume, {.brickSize = 8}));  // 4·2·2 bricks of 512 B
    const BrickCache cache(store, 2 * 512);
    const BrickKey a{0, {0, 0, 0}}, b{0, {1, 0, 0}}, c{0, {2, 0, 0}};
    cache.brick(a);
    cache.brick(b);
    cache.brick(a);  // a is now the most recent
    EXPECT_EQ(cache.counters().hits, 1u);
    cache.brick(c);  // evicts b, the least recently used
    EXPECT_TRUE(cache.resident(a));
    EXPECT_FALSE(cache.resident(b));
    EXPECT_TRUE(cache.resident(c));
    const auto counters = cache.counters();
    EXPECT_EQ(counters.misses, 3u);
    EXPECT_EQ(counters.evictions, 1u);
    EXPECT_EQ(counters.residentBytes, 2u * 512u);
    // The evicted brick comes back from the store, equal to the voxels.
    const auto again = cache.brick(b);
    EXPECT_EQ(std::memcmp(again->voxels.data(), volume.data() + volume.index(8, 0, 0), 8), 0);

    const BrickCache none(store, 100);  // smaller than one brick
    const auto kept = none.brick(a);
    EXPECT_EQ(kept->voxels.size(), 512u);
    EXPECT_FALSE(none.resident(a));
    EXPECT_EQ(none.counters().residentBytes, 0u);
    EXPECT_THROW(none.brick({0, {4, 0, 0}}), Error);
}

// The writer holds one brick layer per level (brickSize inlines of each), and nothing once
// finished: the statistics' second pass then has the memory to itself. (finish() used to keep
// the layers' capacity, so an import held two level-0 layers at its peak.)
TEST(VolumeStore, TheWriterHoldsOneBrickLayerPerLevelAndNothingOnceFinished) {
    const fs::path dir = test::scratchDir();
    const Volume volume = makeVolume({40, 30, 300}, VoxelType::Float32);  // levels of 300, 150, 75
    Hdf5StoreWriter writer(dir / "v.h5", volume.shape(), volume.type(), {}, {.brickSize = 16});
    const std::size_t inline0 = 30 * 300 * 4, inline1 = 15 * 150 * 4, inline2 = 8 * 75 * 4;
    // Layers of 16 inlines per level, plus one unpaired inline and one coarse inline per level
    // that has a next one.
    const std::size_t expected =
        16 * (inline0 + inline1 + inline2) + (inline0 + inline1) + (inline1 + inline2);
    EXPECT_EQ(writer.bufferedBytes(), expected);
    writer.appendInlines(volume.data(), 40);
    writer.finish();
    EXPECT_EQ(writer.bufferedBytes(), 0u);
    writer.commit(surveyFor(volume.shape()), computeStatistics(volume));
}

// Issue "Daily-use defects" 3.2, 3.4, 3.5, 3.6: a store that names data outside itself, or whose
// chunks are not what a brick can be, is refused with the file named, before HDF5 follows a link
// (an external link to a FIFO blocked forever) or decodes a chunk (a short chunk was over-read,
// a zip bomb decoded to a gigabyte). One case a row.
namespace {

// An HDF5 identifier closed when it goes out of scope.
class Handle {
  public:
    Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() {
        if (id_ >= 0) close_(id_);
    }
    hid_t get() const { return id_; }
    bool valid() const { return id_ >= 0; }

  private:
    hid_t id_;
    herr_t (*close_)(hid_t);
};

using Tamper = std::function<void(hid_t file, const fs::path& dir)>;

void replaceLevel0WithExternalLink(hid_t file, const fs::path& dir) {
    ASSERT_GE(H5Ldelete(file, "levels/0", H5P_DEFAULT), 0);
    ASSERT_GE(H5Lcreate_external((dir / "other.h5").c_str(), "/levels/0", file, "levels/0",
                                 H5P_DEFAULT, H5P_DEFAULT),
              0);
}

void replaceLevelsWithLinkToAFifo(hid_t file, const fs::path& dir) {
    ASSERT_GE(H5Ldelete(file, "levels", H5P_DEFAULT), 0);
    ASSERT_GE(H5Lcreate_external((dir / "pipe.h5").c_str(), "/levels", file, "levels", H5P_DEFAULT,
                                 H5P_DEFAULT),
              0);
}

void replaceLevel0WithSoftLink(hid_t file, const fs::path&) {
    ASSERT_GE(H5Lmove(file, "levels/0", file, "moved", H5P_DEFAULT, H5P_DEFAULT), 0);
    ASSERT_GE(H5Lcreate_soft("/moved", file, "levels/0", H5P_DEFAULT, H5P_DEFAULT), 0);
}

void replaceHistogramWithExternalLink(hid_t file, const fs::path& dir) {
    ASSERT_GE(H5Ldelete(file, "statistics/histogram", H5P_DEFAULT), 0);
    ASSERT_GE(H5Lcreate_external((dir / "other.h5").c_str(), "/statistics/histogram", file,
                                 "statistics/histogram", H5P_DEFAULT, H5P_DEFAULT),
              0);
}

// Chunk (0, 0, 0) of level 0 replaced by a deflate stream of `decodedBytes` bytes, written as
// stored (HDF5 keeps an unfiltered chunk at its full size whatever is written, so only filtered
// chunks can be short or long).
Tamper writeChunk0(std::size_t decodedBytes) {
    return [=](hid_t file, const fs::path&) {
        const Handle data(H5Dopen2(file, "levels/0", H5P_DEFAULT), H5Dclose);
        const std::vector<unsigned char> plain(decodedBytes, 7);
        uLongf size = compressBound(uLong(plain.size()));
        std::vector<unsigned char> stored(size);
        ASSERT_EQ(compress2(stored.data(), &size, plain.data(), uLong(plain.size()), 9), Z_OK);
        stored.resize(size);
        const hsize_t offset[3] = {0, 0, 0};
        ASSERT_GE(H5Dwrite_chunk(data.get(), H5P_DEFAULT, 0, offset, stored.size(), stored.data()),
                  0);
    };
}

}  // namespace

TEST(VolumeStore, StoresNamingOtherFilesOrHoldingImpossibleChunksAreRefused) {
    const fs::path dir = test::scratchDir() / "hostile-store";
    fs::create_directories(dir);
    const Volume volume = makeVolume({40, 30, 50}, VoxelType::Float32);
    const std::size_t brick = 16 * 16 * 16 * 4;  // bytes of a 16³ float32 chunk
    writeStore(dir / "other.h5", makeVolume({40, 30, 50}, VoxelType::Float32), {.brickSize = 16});
    ASSERT_EQ(::mkfifo((dir / "pipe.h5").c_str(), 0600), 0);
    struct Case {
        const char* name;
        StoreCompression compression;
        Tamper tamper;
        const char* message;
    };
    const Case cases[] = {
        {"external link for a level", StoreCompression::None, replaceLevel0WithExternalLink,
         "'levels/0' is an external link to another file"},
        {"external link to a FIFO", StoreCompression::None, replaceLevelsWithLinkToAFifo,
         "'levels' is an external link to another file"},
        {"soft link for a level", StoreCompression::None, replaceLevel0WithSoftLink,
         "'levels/0' is a soft link"},
        {"external link for the histogram", StoreCompression::None,
         replaceHistogramWithExternalLink, "'statistics/histogram' is an external link"},
        {"short chunk, deflated", StoreCompression::Deflate, writeChunk0(100),
         "brick (0, 0, 0) of level 0 decodes to 100 bytes, where a brick holds 16384"},
        {"zip bomb chunk", StoreCompression::Deflate, writeChunk0(64 << 20),
         "brick (0, 0, 0) of level 0 is stored in"},
        {"chunk deflating to more than a brick", StoreCompression::Deflate, writeChunk0(2 * brick),
         "decodes to more than a brick"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path path = dir / (std::string(c.name) + ".h5");
        writeStore(path, volume, {.brickSize = 16, .compression = c.compression});
        {
            const Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
            ASSERT_TRUE(file.valid());
            c.tamper(file.get(), dir);
        }
        // Opening, reading a brick and reading a thin slab (HDF5's own partial read) all refuse.
        try {
            const auto store = openHdf5Store(path);
            std::vector<std::byte> out(brick);
            store->read(0, {{0, 0, 0}, {16, 16, 16}}, out.data());
            std::vector<std::byte> slab(std::size_t(30 * 50 * 4));
            store->read(0, {{0, 0, 0}, {1, 30, 50}}, slab.data());
            FAIL() << "read without an error";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
        }
    }
}
