#include <gtest/gtest.h>

#include "penumbra/core/Error.h"
#include "penumbra/volume/Volume.h"

using namespace penumbra;

namespace {

// value(il, xl, z) = 100·il + 10·xl + z: every slice value can be checked by hand.
Volume makeIndexedVolume(VolumeShape shape) {
    Volume v = Volume::allocate(shape, VoxelType::Float32);
    for (int64_t il = 0; il < shape.inlines; ++il)
        for (int64_t xl = 0; xl < shape.crosslines; ++xl)
            for (int64_t z = 0; z < shape.samples; ++z)
                v.mutableF32()[v.index(il, xl, z)] = static_cast<float>(100 * il + 10 * xl + z);
    return v;
}

}  // namespace

TEST(Volume, LayoutIsInlineCrosslineSample) {
    Volume v = makeIndexedVolume({3, 4, 5});
    EXPECT_EQ(v.index(0, 0, 1), 1);
    EXPECT_EQ(v.index(0, 1, 0), 5);
    EXPECT_EQ(v.index(1, 0, 0), 20);
    EXPECT_FLOAT_EQ(v.amplitude(2, 3, 4), 234.0f);
    EXPECT_EQ(v.byteSize(), 3u * 4u * 5u * 4u);
}

TEST(Volume, InlineSliceMatchesHandComputedValues) {
    Volume v = makeIndexedVolume({3, 4, 5});
    Slice2D s = v.inlineSlice(2);
    ASSERT_EQ(s.width, 4);
    ASSERT_EQ(s.height, 5);
    EXPECT_FLOAT_EQ(s.at(0, 0), 200.0f);
    EXPECT_FLOAT_EQ(s.at(3, 0), 230.0f);
    EXPECT_FLOAT_EQ(s.at(1, 4), 214.0f);
}

TEST(Volume, CrosslineSliceMatchesHandComputedValues) {
    Volume v = makeIndexedVolume({3, 4, 5});
    Slice2D s = v.crosslineSlice(1);
    ASSERT_EQ(s.width, 3);
    ASSERT_EQ(s.height, 5);
    EXPECT_FLOAT_EQ(s.at(0, 0), 10.0f);
    EXPECT_FLOAT_EQ(s.at(2, 3), 213.0f);
}

TEST(Volume, TimeSliceMatchesHandComputedValues) {
    Volume v = makeIndexedVolume({3, 4, 5});
    Slice2D s = v.timeSlice(4);
    ASSERT_EQ(s.width, 4);
    ASSERT_EQ(s.height, 3);
    EXPECT_FLOAT_EQ(s.at(0, 0), 4.0f);
    EXPECT_FLOAT_EQ(s.at(3, 2), 234.0f);
    EXPECT_FLOAT_EQ(s.at(1, 1), 114.0f);
}

TEST(Volume, UInt8SlicesApplyValueMapping) {
    Volume v = Volume::allocate({2, 2, 2}, VoxelType::UInt8, ValueMapping{-1.0, 2.0 / 255.0});
    v.mutableU8()[v.index(1, 0, 1)] = 255;
    v.mutableU8()[v.index(0, 1, 1)] = 0;
    EXPECT_NEAR(v.amplitude(1, 0, 1), 1.0f, 1e-6);
    EXPECT_NEAR(v.timeSlice(1).at(0, 1), 1.0f, 1e-6);
    EXPECT_NEAR(v.inlineSlice(0).at(1, 1), -1.0f, 1e-6);
}

TEST(Volume, OutOfRangeSliceThrows) {
    Volume v = makeIndexedVolume({3, 4, 5});
    EXPECT_THROW(v.inlineSlice(3), Error);
    EXPECT_THROW(v.crosslineSlice(-1), Error);
    EXPECT_THROW(v.timeSlice(5), Error);
}

TEST(Volume, RejectsEmptyShape) {
    EXPECT_THROW(Volume::allocate({0, 4, 5}, VoxelType::Float32), Error);
}

// The renderers cache what they derive from a volume by its storage's identity: two storages
// never share one, even when the second lands at the first one's address; copies of a Volume
// share their storage's.
TEST(Volume, EachStorageHasItsOwnIdentity) {
    const VolumeShape shape{4, 5, 6};
    const Volume a = Volume::allocate(shape, VoxelType::Float32);
    const Volume copy = a;
    const Volume b = Volume::allocate(shape, VoxelType::Float32);
    EXPECT_NE(a.storageIdentity(), 0u);
    EXPECT_EQ(a.storageIdentity(), copy.storageIdentity());
    EXPECT_NE(a.storageIdentity(), b.storageIdentity());
    uint64_t first = 0;
    {
        const Volume gone = Volume::allocate(shape, VoxelType::UInt8);
        first = gone.storageIdentity();
    }
    EXPECT_NE(Volume::allocate(shape, VoxelType::UInt8).storageIdentity(), first);
}
