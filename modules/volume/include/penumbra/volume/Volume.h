#pragma once

#include "penumbra/data/Export.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace penumbra {

enum class VoxelType : uint32_t { UInt8 = 1, Float32 = 2 };

PENUMBRA_DATA_EXPORT std::size_t voxelBytes(VoxelType type);
PENUMBRA_DATA_EXPORT const char* toString(VoxelType type);

// Grid shape in survey order: inlines × crosslines × samples. Samples vary fastest, then
// crosslines, then inlines, so one trace and one inline are contiguous in memory.
struct PENUMBRA_DATA_EXPORT VolumeShape {
    int64_t inlines = 0;
    int64_t crosslines = 0;
    int64_t samples = 0;

    int64_t traceCount() const { return inlines * crosslines; }
    int64_t voxelCount() const { return inlines * crosslines * samples; }
    bool operator==(const VolumeShape&) const = default;
};

// How a stored uint8 code maps back to amplitude: amplitude = offset + scale * code.
// Float32 volumes use the identity.
struct PENUMBRA_DATA_EXPORT ValueMapping {
    double offset = 0.0;
    double scale = 1.0;
    bool operator==(const ValueMapping&) const = default;
};

// A 2D array of amplitudes, row-major: values[row * width + column].
struct PENUMBRA_DATA_EXPORT Slice2D {
    int64_t width = 0;
    int64_t height = 0;
    std::vector<float> values;

    float at(int64_t column, int64_t row) const { return values[row * width + column]; }
};

// Backing store of a volume's voxels: heap memory or a read-only file mapping.
class PENUMBRA_DATA_EXPORT VoxelStorage {
  public:
    VoxelStorage();
    virtual ~VoxelStorage() = default;
    virtual const std::byte* data() const = 0;
    virtual std::byte* mutableData() { return nullptr; }  // null for read-only mappings
    virtual std::size_t size() const = 0;
    // Unique to this storage within the process, never reused: the renderers cache copies of a
    // volume (on the device, a coarse level) by it, since a later volume may be mapped at the
    // address of one that is gone.
    uint64_t identity() const { return identity_; }

  private:
    uint64_t identity_;
};

// A regular-grid seismic volume of uint8 or float32 voxels. Copies share the voxels.
class PENUMBRA_DATA_EXPORT Volume {
  public:
    Volume() = default;
    Volume(VolumeShape shape, VoxelType type, std::shared_ptr<VoxelStorage> storage,
           ValueMapping mapping = {});

    // A zero-filled volume in memory.
    static Volume allocate(VolumeShape shape, VoxelType type, ValueMapping mapping = {});

    bool empty() const { return !storage_; }
    VolumeShape shape() const { return shape_; }
    VoxelType type() const { return type_; }
    ValueMapping mapping() const { return mapping_; }
    void setMapping(ValueMapping mapping) { mapping_ = mapping; }
    std::size_t byteSize() const {
        return static_cast<std::size_t>(shape_.voxelCount()) * voxelBytes(type_);
    }

    const std::byte* data() const { return storage_ ? storage_->data() : nullptr; }
    uint64_t storageIdentity() const { return storage_ ? storage_->identity() : 0; }
    std::byte* mutableData();  // throws for read-only (mapped) volumes
    const uint8_t* u8() const { return reinterpret_cast<const uint8_t*>(data()); }
    const float* f32() const { return reinterpret_cast<const float*>(data()); }
    uint8_t* mutableU8() { return reinterpret_cast<uint8_t*>(mutableData()); }
    float* mutableF32() { return reinterpret_cast<float*>(mutableData()); }

    int64_t index(int64_t il, int64_t xl, int64_t z) const {
        return (il * shape_.crosslines + xl) * shape_.samples + z;
    }
    bool contains(int64_t il, int64_t xl, int64_t z) const {
        return il >= 0 && xl >= 0 && z >= 0 && il < shape_.inlines && xl < shape_.crosslines &&
               z < shape_.samples;
    }
    // Amplitude at a voxel (uint8 codes are mapped back through mapping()).
    float amplitude(int64_t il, int64_t xl, int64_t z) const;
    // Amplitude of each uint8 code (identity for float32 volumes is not needed).
    std::array<float, 256> codeAmplitudes() const;
    // Copies one trace's amplitudes into out[0..samples).
    void readTrace(int64_t il, int64_t xl, float* out) const;

    // Slices by index (0-based). Inline: width = crosslines, height = samples.
    // Crossline: width = inlines, height = samples. Time slice: width = crosslines, height =
    // inlines.
    Slice2D inlineSlice(int64_t il) const;
    Slice2D crosslineSlice(int64_t xl) const;
    Slice2D timeSlice(int64_t z) const;

  private:
    void checkIndex(int64_t value, int64_t limit, const char* axis) const;

    VolumeShape shape_;
    VoxelType type_ = VoxelType::Float32;
    ValueMapping mapping_;
    std::shared_ptr<VoxelStorage> storage_;
};

}  // namespace penumbra
