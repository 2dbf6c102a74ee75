#include "penumbra/volume/Volume.h"

#include <atomic>
#include <cstring>

#include "penumbra/core/Error.h"

namespace penumbra {

VoxelStorage::VoxelStorage() {
    static std::atomic<uint64_t> next{1};
    identity_ = next.fetch_add(1);
}

namespace {

class HeapStorage final : public VoxelStorage {
  public:
    explicit HeapStorage(std::size_t bytes) : bytes_(bytes), data_(new std::byte[bytes]()) {}
    const std::byte* data() const override { return data_.get(); }
    std::byte* mutableData() override { return data_.get(); }
    std::size_t size() const override { return bytes_; }

  private:
    std::size_t bytes_;
    std::unique_ptr<std::byte[]> data_;
};

}  // namespace

std::size_t voxelBytes(VoxelType type) {
    return type == VoxelType::UInt8 ? 1 : 4;
}

const char* toString(VoxelType type) {
    return type == VoxelType::UInt8 ? "uint8" : "float32";
}

Volume::Volume(VolumeShape shape, VoxelType type, std::shared_ptr<VoxelStorage> storage,
               ValueMapping mapping)
    : shape_(shape), type_(type), mapping_(mapping), storage_(std::move(storage)) {
    if (shape_.inlines <= 0 || shape_.crosslines <= 0 || shape_.samples <= 0)
        throw Error("volume shape must be positive in every axis");
    if (storage_ && storage_->size() < byteSize())
        throw Error("volume storage is smaller than its shape requires");
}

Volume Volume::allocate(VolumeShape shape, VoxelType type, ValueMapping mapping) {
    if (shape.inlines <= 0 || shape.crosslines <= 0 || shape.samples <= 0)
        throw Error("volume shape must be positive in every axis");
    const auto bytes = static_cast<std::size_t>(shape.voxelCount()) * voxelBytes(type);
    return Volume(shape, type, std::make_shared<HeapStorage>(bytes), mapping);
}

std::byte* Volume::mutableData() {
    std::byte* writable = storage_ ? storage_->mutableData() : nullptr;
    if (!writable) throw Error("volume is read-only");
    return writable;
}

float Volume::amplitude(int64_t il, int64_t xl, int64_t z) const {
    const int64_t i = index(il, xl, z);
    if (type_ == VoxelType::Float32) return f32()[i];
    return static_cast<float>(mapping_.offset + mapping_.scale * u8()[i]);
}

void Volume::readTrace(int64_t il, int64_t xl, float* out) const {
    const int64_t first = index(il, xl, 0);
    if (type_ == VoxelType::Float32) {
        std::memcpy(out, f32() + first, sizeof(float) * shape_.samples);
        return;
    }
    const uint8_t* codes = u8() + first;
    const auto table = codeAmplitudes();
    for (int64_t z = 0; z < shape_.samples; ++z) out[z] = table[codes[z]];
}

std::array<float, 256> Volume::codeAmplitudes() const {
    std::array<float, 256> table{};
    for (int code = 0; code < 256; ++code)
        table[code] = static_cast<float>(mapping_.offset + mapping_.scale * code);
    return table;
}

void Volume::checkIndex(int64_t value, int64_t limit, const char* axis) const {
    if (empty()) throw Error("volume is empty");
    if (value < 0 || value >= limit)
        throw Error(std::string(axis) + " index " + std::to_string(value) + " outside [0, " +
                    std::to_string(limit) + ")");
}

Slice2D Volume::inlineSlice(int64_t il) const {
    checkIndex(il, shape_.inlines, "inline");
    Slice2D slice{shape_.crosslines, shape_.samples, {}};
    slice.values.resize(static_cast<std::size_t>(slice.width * slice.height));
    std::vector<float> trace(static_cast<std::size_t>(shape_.samples));
    for (int64_t xl = 0; xl < shape_.crosslines; ++xl) {
        readTrace(il, xl, trace.data());
        for (int64_t z = 0; z < shape_.samples; ++z) slice.values[z * slice.width + xl] = trace[z];
    }
    return slice;
}

Slice2D Volume::crosslineSlice(int64_t xl) const {
    checkIndex(xl, shape_.crosslines, "crossline");
    Slice2D slice{shape_.inlines, shape_.samples, {}};
    slice.values.resize(static_cast<std::size_t>(slice.width * slice.height));
    std::vector<float> trace(static_cast<std::size_t>(shape_.samples));
    for (int64_t il = 0; il < shape_.inlines; ++il) {
        readTrace(il, xl, trace.data());
        for (int64_t z = 0; z < shape_.samples; ++z) slice.values[z * slice.width + il] = trace[z];
    }
    return slice;
}

Slice2D Volume::timeSlice(int64_t z) const {
    checkIndex(z, shape_.samples, "sample");
    Slice2D slice{shape_.crosslines, shape_.inlines, {}};
    slice.values.resize(static_cast<std::size_t>(slice.width * slice.height));
    const int64_t stride = shape_.samples;
    const int64_t traces = shape_.traceCount();
    float* out = slice.values.data();
    if (type_ == VoxelType::Float32) {
        const float* in = f32() + z;
        for (int64_t t = 0; t < traces; ++t) out[t] = in[t * stride];
    } else {
        const uint8_t* in = u8() + z;
        const auto table = codeAmplitudes();
        for (int64_t t = 0; t < traces; ++t) out[t] = table[in[t * stride]];
    }
    return slice;
}

}  // namespace penumbra
