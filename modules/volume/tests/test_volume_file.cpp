#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>

#include "TestSupport.h"
#include "penumbra/core/Error.h"
#include "penumbra/volume/VolumeFile.h"

using namespace penumbra;

namespace {

Volume makeVolume(VoxelType type) {
    Volume v = Volume::allocate({4, 5, 6}, type, ValueMapping{-3.0, 0.25});
    for (int64_t i = 0; i < v.shape().voxelCount(); ++i) {
        if (type == VoxelType::Float32)
            v.mutableF32()[i] = std::sin(0.1f * static_cast<float>(i)) * 100.0f;
        else
            v.mutableU8()[i] = static_cast<uint8_t>(i * 7);
    }
    return v;
}

void expectRejected(const std::filesystem::path& path, const std::string& fragment) {
    try {
        openVolume(path);
        FAIL() << "expected an error for " << path;
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
}

}  // namespace

TEST(VolumeFile, RoundTripFloat32AndUInt8) {
    const auto dir = test::scratchDir();
    for (VoxelType type : {VoxelType::Float32, VoxelType::UInt8}) {
        const Volume original = makeVolume(type);
        const auto path = dir / (std::string(toString(type)) + ".pvol");
        writeVolume(path, original);
        VolumeFileInfo info;
        const Volume loaded = openVolume(path, &info);
        ASSERT_EQ(loaded.shape(), original.shape());
        ASSERT_EQ(loaded.type(), type);
        EXPECT_EQ(loaded.mapping(), original.mapping());
        ASSERT_EQ(std::memcmp(loaded.data(), original.data(), original.byteSize()), 0);
        const VolumeStatistics expected = computeStatistics(original);
        EXPECT_DOUBLE_EQ(info.statistics.min, expected.min);
        EXPECT_DOUBLE_EQ(info.statistics.max, expected.max);
        EXPECT_EQ(info.statistics.histogram, expected.histogram);
        EXPECT_THROW(const_cast<Volume&>(loaded).mutableData(), Error);  // mapped read-only
    }
}

TEST(VolumeFile, TruncatedFileGivesErrorNotCrash) {
    const auto dir = test::scratchDir();
    const auto path = dir / "v.pvol";
    writeVolume(path, makeVolume(VoxelType::Float32));
    const auto full = std::filesystem::file_size(path);
    for (std::uintmax_t keep : {full - 1, full / 2, std::uintmax_t{65536}, std::uintmax_t{100},
                                std::uintmax_t{3}, std::uintmax_t{0}}) {
        const auto cut = dir / ("cut" + std::to_string(keep) + ".pvol");
        std::filesystem::copy_file(path, cut);
        std::filesystem::resize_file(cut, keep);
        expectRejected(cut, "truncated");
    }
}

TEST(VolumeFile, CorruptHeaderAndForeignFilesAreRejected) {
    const auto dir = test::scratchDir();
    const auto path = dir / "v.pvol";
    writeVolume(path, makeVolume(VoxelType::UInt8));
    {
        std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(40);  // inside the shape fields
        f.put('\x7f');
    }
    expectRejected(path, "checksum");
    const auto foreign = dir / "notes.pvol";
    std::ofstream(foreign) << std::string(70000, 'x');
    expectRejected(foreign, "not a Penumbra volume");
    expectRejected(dir / "missing.pvol", "file not found");
}

TEST(VolumeFile, WriterLeavesNothingWhenNotCommitted) {
    const auto dir = test::scratchDir();
    {
        VolumeFileWriter writer(dir / "big.pvol", {8, 8, 8}, VoxelType::Float32);
        writer.volume().mutableF32()[5] = 1.0f;
    }
    EXPECT_TRUE(std::filesystem::is_empty(dir));
    {
        VolumeFileWriter writer(dir / "big.pvol", {8, 8, 8}, VoxelType::Float32);
        writer.volume().mutableF32()[5] = 1.0f;
        writer.commit();
    }
    const Volume v = openVolume(dir / "big.pvol");
    EXPECT_FLOAT_EQ(v.f32()[5], 1.0f);
    EXPECT_FLOAT_EQ(v.f32()[6], 0.0f);
}
