// `penumbra import --format hdf5` streams SEG-Y into the bricked store: the same voxels, mapping
// and statistics as the .pvol import, and the same all-or-nothing replacement of a dataset.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstring>
#include <fstream>

#include "ChildProcess.h"
#include "SegyTestFiles.h"
#include "TestSupport.h"
#include "penumbra/seismic/Import.h"
#include "penumbra/synthetic/Synthetic.h"

using namespace penumbra;
namespace fs = std::filesystem;

namespace {

ImportOptions storeOptions(VoxelType type, StoreCompression compression = StoreCompression::None) {
    ImportOptions options;
    options.output = type;
    options.format = VolumeFormat::Hdf5;
    options.store.compression = compression;
    options.store.brickSize = 16;  // several brick layers and partial bricks in small files
    return options;
}

std::string fileText(const fs::path& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expectSameDataset(const Dataset& store, const Dataset& native) {
    ASSERT_TRUE(store.store);
    EXPECT_EQ(store.volumePath.filename(), kStoreFileName);
    EXPECT_EQ(store.survey, native.survey);
    ASSERT_EQ(store.volume.shape(), native.volume.shape());
    ASSERT_EQ(store.volume.type(), native.volume.type());
    EXPECT_EQ(store.volume.mapping(), native.volume.mapping());
    EXPECT_EQ(std::memcmp(store.volume.data(), native.volume.data(), native.volume.byteSize()), 0);
    const VolumeStatistics &a = store.info.statistics, &b = native.info.statistics;
    EXPECT_EQ(a.min, b.min);
    EXPECT_EQ(a.max, b.max);
    EXPECT_EQ(a.count, b.count);
    EXPECT_EQ(a.histogram, b.histogram);
    // The same sums in another order: 1e-12 of the rms is far above their rounding.
    EXPECT_NEAR(a.mean, b.mean, 1e-12 * b.rms);
    EXPECT_NEAR(a.rms, b.rms, 1e-12 * b.rms);
}

}  // namespace

TEST(StoreImport, EqualsThePvolImportBitForBit) {
    const fs::path dir = test::scratchDir();
    // 70 inlines cross four 16-inline brick layers; 140 samples give the store a second level.
    const auto survey = test::smallSurvey({70, 20, 140}, 11);
    SegyWriteOptions crosslineSorted;
    crosslineSorted.sorting = SegySorting::Crossline;  // the import visits traces by inline anyway
    writeSegy(dir / "inline.sgy", survey.volume, survey.survey);
    writeSegy(dir / "crossline.sgy", survey.volume, survey.survey, crosslineSorted);
    for (const char* file : {"inline.sgy", "crossline.sgy"})
        for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
            SCOPED_TRACE(std::string(file) + " " + toString(type));
            const std::string tag = std::string(file) + toString(type);
            ImportOptions native;
            native.output = type;
            importSegy(dir / file, dir / (tag + "-pvol"), native);
            importSegy(dir / file, dir / (tag + "-h5"),
                       storeOptions(type, type == VoxelType::UInt8 ? StoreCompression::Deflate
                                                                   : StoreCompression::None));
            const Dataset store = openDataset(dir / (tag + "-h5"));
            expectSameDataset(store, openDataset(dir / (tag + "-pvol")));
            EXPECT_EQ(store.store->layout().levels.size(), 2u);
            EXPECT_FALSE(fs::exists(dir / (tag + "-h5") / kVolumeFileName));
        }
}

TEST(StoreImport, RealFilesEqualThePvolImport) {
    if (!fs::exists(test::dataDir() / "f3.sgy")) {
        if (test::testDataRequired()) FAIL() << "no " << test::dataDir() / "f3.sgy";
        GTEST_SKIP() << "no " << test::dataDir() << " beside this checkout";
    }
    const fs::path dir = test::scratchDir();
    for (const char* file : {"small.sgy", "f3.sgy"})
        for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
            SCOPED_TRACE(std::string(file) + " " + toString(type));
            const std::string tag = std::string(file) + toString(type);
            ImportOptions native;
            native.output = type;
            importSegy(test::dataDir() / file, dir / (tag + "-pvol"), native);
            importSegy(test::dataDir() / file, dir / (tag + "-h5"), storeOptions(type));
            expectSameDataset(openDataset(dir / (tag + "-h5")), openDataset(dir / (tag + "-pvol")));
        }
}

// Cancelled anywhere, a store import over a dataset leaves the old one, and no staging file.
TEST(StoreImport, CancelledImportKeepsTheOldDataset) {
    const fs::path dir = test::scratchDir();
    const auto older = test::smallSurvey({12, 10, 40}, 1),
               newer = test::smallSurvey({40, 36, 96}, 2);
    writeSegy(dir / "older.sgy", older.volume, older.survey);
    writeSegy(dir / "newer.sgy", newer.volume, newer.survey);
    importSegy(dir / "older.sgy", dir / "ds", storeOptions(VoxelType::UInt8));
    const Dataset before = openDataset(dir / "ds");
    for (double stopAt : {0.0, 0.05, 0.3, 0.65, 0.75, 0.95, 0.995}) {
        ImportOptions options = storeOptions(VoxelType::UInt8);
        options.existing = ExistingDataset::Replace;
        EXPECT_THROW(importSegy(dir / "newer.sgy", dir / "ds", options,
                                [&](double f) { return f < stopAt; }),
                     Cancelled);
        const Dataset after = openDataset(dir / "ds");
        EXPECT_EQ(after.volume.shape(), before.volume.shape()) << "cancelled at " << stopAt;
        EXPECT_EQ(after.info.statistics.histogram, before.info.statistics.histogram);
        int entries = 0;
        for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
        EXPECT_EQ(entries, 3) << "older.sgy, newer.sgy and ds only; cancelled at " << stopAt;
    }
}

// A full disk (a file-size limit, in a child process) fails naming the store; the old dataset
// stays.
TEST(StoreImport, FullDiskNamesTheStoreAndKeepsTheOldDataset) {
    const fs::path dir = test::scratchDir();
    const auto older = test::smallSurvey({12, 10, 40}, 1),
               newer = test::smallSurvey({64, 64, 128}, 2);
    writeSegy(dir / "older.sgy", older.volume, older.survey);
    writeSegy(dir / "newer.sgy", newer.volume, newer.survey);
    importSegy(dir / "older.sgy", dir / "ds", storeOptions(VoxelType::Float32));
    const std::string message = test::errorInChild([&] {
        ::signal(SIGXFSZ, SIG_IGN);  // a write past the limit then fails with EFBIG
        const rlimit limit{512 * 1024, 512 * 1024};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        ImportOptions options = storeOptions(VoxelType::Float32);
        options.existing = ExistingDataset::Replace;
        importSegy(dir / "newer.sgy", dir / "ds", options);
    });
    EXPECT_NE(message.find((dir / "ds" / kStoreFileName).string()), std::string::npos) << message;
    EXPECT_EQ(openDataset(dir / "ds").volume.shape(), (VolumeShape{12, 10, 40}));
}

// A lone store opens with the survey it carries; a damaged one is refused naming the file.
TEST(StoreImport, LoneStoresOpenWithTheirSurveyAndDamagedOnesAreRefused) {
    const fs::path dir = test::scratchDir();
    const auto survey = test::smallSurvey({10, 9, 40}, 3);
    writeSegy(dir / "s.sgy", survey.volume, survey.survey);
    importSegy(dir / "s.sgy", dir / "ds", storeOptions(VoxelType::Float32));
    fs::copy_file(dir / "ds" / kStoreFileName, dir / "lone.h5");
    const Dataset lone = openDataset(dir / "lone.h5");
    EXPECT_EQ(lone.survey, openDataset(dir / "ds").survey);
    std::ofstream(dir / "text.h5") << "plain text";
    for (const fs::path& bad : {dir / "text.h5", dir / "missing.h5"}) {
        try {
            openDataset(bad);
            ADD_FAILURE() << bad << " opened";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(bad.string()), std::string::npos) << e.what();
        }
    }
}

// `penumbra convert`: a synthetic dataset (volume, survey, horizons, model) to the store and back
// keeps every voxel, the statistics and the other files byte for byte.
TEST(StoreImport, ConvertingToTheStoreAndBackKeepsEverything) {
    const fs::path dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {70, 24, 150};  // several 16-inline layers, a partial one, two levels
    spec.seed = 9;
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        SCOPED_TRACE(toString(type));
        const std::string tag = toString(type);
        writeSyntheticDataset(SyntheticModel(spec), dir / (tag + "-pvol"), {.format = type});
        ConvertOptions toStore;
        toStore.store.brickSize = 16;
        const fs::path store = convertDataset(dir / (tag + "-pvol"), dir / (tag + "-h5"), toStore);
        EXPECT_EQ(store, dir / (tag + "-h5") / kStoreFileName);
        ConvertOptions toPvol;
        toPvol.format = VolumeFormat::Native;
        convertDataset(dir / (tag + "-h5"), dir / (tag + "-back"), toPvol);
        const Dataset original = openDataset(dir / (tag + "-pvol"));
        expectSameDataset(openDataset(dir / (tag + "-h5")), original);
        const Dataset back = openDataset(dir / (tag + "-back"));
        EXPECT_FALSE(back.store);
        EXPECT_EQ(
            std::memcmp(back.volume.data(), original.volume.data(), original.volume.byteSize()), 0);
        EXPECT_EQ(back.info.statistics.histogram, original.info.statistics.histogram);
        for (const char* name : {"horizon_1.txt", "synthetic.json"}) {
            EXPECT_EQ(fileText(dir / (tag + "-h5") / name), fileText(dir / (tag + "-pvol") / name))
                << name;
            EXPECT_EQ(fileText(dir / (tag + "-back") / name),
                      fileText(dir / (tag + "-pvol") / name))
                << name;
        }
    }
    // Converting into the source folder, or over a dataset without --force, is refused.
    EXPECT_THROW(convertDataset(dir / "float32-pvol", dir / "float32-pvol",
                                {.existing = ExistingDataset::Replace}),
                 Error);
    EXPECT_THROW(convertDataset(dir / "float32-pvol", dir / "float32-h5"), DatasetExistsError);
}

// A store whose full resolution does not fit in the memory left is refused with the file and the
// size named, not a crash (a child process under an address-space limit).
TEST(StoreImport, AStoreTooLargeForMemoryIsRefusedWithItsSize) {
    const fs::path dir = test::scratchDir();
    SyntheticSpec spec;
    spec.shape = {256, 256, 512};  // 128 MiB of float32
    spec.snr = 0;
    writeSyntheticDataset(SyntheticModel(spec), dir / "ds", {.store = true});
    const std::string message = test::errorInChild([&] {
        // Room for what the process already maps and for HDF5, not for 128 MiB more.
        std::ifstream statm("/proc/self/statm");
        std::size_t pages = 0;
        statm >> pages;
        const rlim_t limit = pages * std::size_t(::sysconf(_SC_PAGE_SIZE)) + (64u << 20);
        const rlimit rl{limit, limit};
        ::setrlimit(RLIMIT_AS, &rl);
        openDataset(dir / "ds");
    });
    EXPECT_NE(message.find((dir / "ds" / kStoreFileName).string()), std::string::npos) << message;
    EXPECT_NE(message.find("not enough free memory for its full resolution (0.1 GB)"),
              std::string::npos)
        << message;
}

// The import's default: the store for a cube the workspace would stream (over half of memory),
// the .pvol otherwise; the voxel type counts (uint8 is a quarter of float32). An explicit
// format stays.
TEST(StoreImport, TheDefaultFormatIsTheStoreForCubesOverHalfOfMemory) {
    const VolumeShape cube{1000, 1000, 1000};  // 4 GB of float32, 1 GB of uint8
    EXPECT_EQ(resolveVolumeFormat(VolumeFormat::Automatic, cube, VoxelType::Float32, 7.9e9),
              VolumeFormat::Hdf5);
    EXPECT_EQ(resolveVolumeFormat(VolumeFormat::Automatic, cube, VoxelType::Float32, 8.1e9),
              VolumeFormat::Native);
    EXPECT_EQ(resolveVolumeFormat(VolumeFormat::Automatic, cube, VoxelType::UInt8, 2.1e9),
              VolumeFormat::Native);
    EXPECT_EQ(resolveVolumeFormat(VolumeFormat::Automatic, cube, VoxelType::UInt8, 1.9e9),
              VolumeFormat::Hdf5);
    EXPECT_EQ(resolveVolumeFormat(VolumeFormat::Native, cube, VoxelType::Float32, 1e9),
              VolumeFormat::Native);
    EXPECT_EQ(resolveVolumeFormat(VolumeFormat::Hdf5, {10, 10, 10}, VoxelType::Float32, 1e12),
              VolumeFormat::Hdf5);
    // This machine: a small file imports as a .pvol, and the result says what was written.
    const fs::path dir = test::scratchDir();
    const auto small = test::smallSurvey();
    writeSegy(dir / "small.sgy", small.volume, small.survey);
    const ImportResult r = importSegy(dir / "small.sgy", dir / "ds");
    EXPECT_EQ(r.format, VolumeFormat::Native);
    EXPECT_EQ(r.volumePath, dir / "ds" / kVolumeFileName);
}
