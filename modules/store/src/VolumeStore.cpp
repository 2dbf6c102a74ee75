#include "penumbra/store/VolumeStore.h"

#include <algorithm>
#include <cstring>

#include "penumbra/core/Error.h"

namespace penumbra {

const char* toString(StoreCompression compression) {
    return compression == StoreCompression::Deflate ? "deflate" : "none";
}

std::vector<VolumeShape> levelShapes(const VolumeShape& shape) {
    std::vector<VolumeShape> levels{shape};
    auto half = [](int64_t n) { return (n + 1) / 2; };
    while (std::max({levels.back().inlines, levels.back().crosslines, levels.back().samples}) >
           kCoarsestLevelEdge) {
        const VolumeShape& s = levels.back();
        levels.push_back({half(s.inlines), half(s.crosslines), half(s.samples)});
    }
    return levels;
}

namespace {

template <typename T>
void downsample(const T* first, const T* second, int64_t crosslines, int64_t samples, T* coarse) {
    const int64_t coarseXl = (crosslines + 1) / 2, coarseZ = (samples + 1) / 2;
    const int inlineCount = second ? 2 : 1;
    for (int64_t j = 0; j < coarseXl; ++j) {
        const int64_t xl0 = 2 * j, xlCount = std::min<int64_t>(2, crosslines - xl0);
        for (int64_t k = 0; k < coarseZ; ++k) {
            const int64_t z0 = 2 * k, zCount = std::min<int64_t>(2, samples - z0);
            using Sum = std::conditional_t<std::is_same_v<T, float>, double, uint32_t>;
            Sum sum = 0;
            for (int i = 0; i < inlineCount; ++i) {
                const T* line = i == 0 ? first : second;
                for (int64_t x = xl0; x < xl0 + xlCount; ++x)
                    for (int64_t z = z0; z < z0 + zCount; ++z) sum += line[x * samples + z];
            }
            const auto count = static_cast<uint32_t>(inlineCount * xlCount * zCount);
            if constexpr (std::is_same_v<T, float>)
                coarse[j * coarseZ + k] = static_cast<float>(sum / count);
            else
                coarse[j * coarseZ + k] = static_cast<uint8_t>((sum + count / 2) / count);
        }
    }
}

}  // namespace

void downsampleInlines(VoxelType type, const std::byte* first, const std::byte* second,
                       int64_t crosslines, int64_t samples, std::byte* coarse) {
    if (type == VoxelType::Float32)
        downsample(reinterpret_cast<const float*>(first), reinterpret_cast<const float*>(second),
                   crosslines, samples, reinterpret_cast<float*>(coarse));
    else
        downsample(reinterpret_cast<const uint8_t*>(first),
                   reinterpret_cast<const uint8_t*>(second), crosslines, samples,
                   reinterpret_cast<uint8_t*>(coarse));
}

Volume VolumeStore::readLevel(int level, const ProgressCallback& progress) const {
    const StoreLayout& l = layout();
    if (level < 0 || level >= static_cast<int>(l.levels.size()))
        throw Error(path().string(), "has no level " + std::to_string(level));
    const VolumeShape shape = l.levels[static_cast<std::size_t>(level)];
    Volume volume = Volume::allocate(shape, l.type, l.mapping);
    const int64_t step = l.brickSize;
    const std::size_t inlineBytes =
        static_cast<std::size_t>(shape.crosslines * shape.samples) * voxelBytes(l.type);
    for (int64_t il = 0; il < shape.inlines; il += step) {
        const int64_t count = std::min(step, shape.inlines - il);
        read(level, {{il, 0, 0}, {count, shape.crosslines, shape.samples}},
             volume.mutableData() + static_cast<std::size_t>(il) * inlineBytes);
        if (!reportProgress(progress, double(il + count) / double(shape.inlines)))
            throw Cancelled();
    }
    return volume;
}

namespace {

void checkIndex(const VolumeStore& store, int level, int64_t index, int64_t limit,
                const char* axis) {
    if (index < 0 || index >= limit)
        throw Error(store.path().string(), std::string(axis) + " index " + std::to_string(index) +
                                               " outside level " + std::to_string(level));
}

VolumeShape levelShape(const VolumeStore& store, int level) {
    const auto& levels = store.layout().levels;
    if (level < 0 || level >= static_cast<int>(levels.size()))
        throw Error(store.path().string(), "has no level " + std::to_string(level));
    return levels[static_cast<std::size_t>(level)];
}

}  // namespace

// Slice layouts follow Volume's: inline (width crosslines, height samples), crossline (width
// inlines, height samples), time slice (width crosslines, height inlines).
Slice2D VolumeStore::slice(int level, int axis, int64_t index,
                           const ProgressCallback& progress) const {
    static constexpr const char* kAxisNames[3] = {"inline", "crossline", "sample"};
    if (axis < 0 || axis > 2)
        throw Error(path().string(), "has no slice axis " + std::to_string(axis));
    const VolumeShape s = levelShape(*this, level);
    const std::array<int64_t, 3> dims{s.inlines, s.crosslines, s.samples};
    checkIndex(*this, level, index, dims[static_cast<std::size_t>(axis)],
               kAxisNames[static_cast<std::size_t>(axis)]);
    const StoreLayout& l = layout();
    const std::size_t bytes = voxelBytes(l.type);
    const int columnAxis = axis == 1 ? 0 : 1;
    const int rowAxis = axis == 2 ? 0 : 2;
    Slice2D slice{
        dims[static_cast<std::size_t>(columnAxis)], dims[static_cast<std::size_t>(rowAxis)], {}};
    slice.values.resize(static_cast<std::size_t>(slice.width * slice.height));
    // Read a brick layer at a time across the slice (crosslines for an inline, inlines for the
    // others), each a whole number of bricks, so that a newer request can cancel between them.
    const int split = axis == 0 ? 1 : 0;
    const int64_t extent = dims[static_cast<std::size_t>(split)];
    std::vector<std::byte> raw;
    for (int64_t begin = 0; begin < extent; begin += l.brickSize) {
        VoxelBox box{{0, 0, 0}, dims};
        box.begin[static_cast<std::size_t>(axis)] = index;
        box.size[static_cast<std::size_t>(axis)] = 1;
        box.begin[static_cast<std::size_t>(split)] = begin;
        box.size[static_cast<std::size_t>(split)] = std::min<int64_t>(l.brickSize, extent - begin);
        raw.resize(static_cast<std::size_t>(box.voxelCount()) * bytes);
        read(level, box, raw.data());
        // The box's voxels in survey order, samples fastest: along a trace they run down a
        // column (inline, crossline slices) or are one cell (a time slice).
        const int64_t rowStride = rowAxis == 2 ? slice.width : 0;
        auto copy = [&](auto convert) {
            std::size_t at = 0;
            for (int64_t il = box.begin[0]; il < box.begin[0] + box.size[0]; ++il)
                for (int64_t xl = box.begin[1]; xl < box.begin[1] + box.size[1]; ++xl) {
                    const int64_t column = columnAxis == 0 ? il : xl;
                    float* to =
                        slice.values.data() + column + (rowAxis == 0 ? il * slice.width : 0);
                    for (int64_t k = 0; k < box.size[2]; ++k, ++at) to[k * rowStride] = convert(at);
                }
        };
        if (l.type == VoxelType::Float32)
            copy([&](std::size_t at) {
                float value;
                std::memcpy(&value, raw.data() + at * 4, 4);
                return value;
            });
        else
            copy([&](std::size_t at) {
                return static_cast<float>(l.mapping.offset +
                                          l.mapping.scale * static_cast<double>(uint8_t(raw[at])));
            });
        if (!reportProgress(progress, double(box.begin[static_cast<std::size_t>(split)] +
                                             box.size[static_cast<std::size_t>(split)]) /
                                          double(extent)))
            throw Cancelled();
    }
    return slice;
}

void VolumeStore::readTrace(int level, int64_t il, int64_t xl, float* out) const {
    const VolumeShape s = levelShape(*this, level);
    checkIndex(*this, level, il, s.inlines, "inline");
    checkIndex(*this, level, xl, s.crosslines, "crossline");
    const StoreLayout& l = layout();
    const VoxelBox box{{il, xl, 0}, {1, 1, s.samples}};
    if (l.type == VoxelType::Float32) {
        read(level, box, reinterpret_cast<std::byte*>(out));
        return;
    }
    std::vector<std::byte> codes(static_cast<std::size_t>(s.samples));
    read(level, box, codes.data());
    for (int64_t k = 0; k < s.samples; ++k)
        out[k] = static_cast<float>(l.mapping.offset +
                                    l.mapping.scale * static_cast<double>(uint8_t(codes[k])));
}

Slice2D VolumeStore::inlineSlice(int level, int64_t il) const {
    return slice(level, 0, il);
}

Slice2D VolumeStore::crosslineSlice(int level, int64_t xl) const {
    return slice(level, 1, xl);
}

Slice2D VolumeStore::timeSlice(int level, int64_t z) const {
    return slice(level, 2, z);
}

Slice2D previewSlice(const Volume& coarse, int level, int axis, int64_t index,
                     const VolumeShape& full) {
    const std::array<int64_t, 3> dims{full.inlines, full.crosslines, full.samples};
    if (axis < 0 || axis > 2 || index < 0 || index >= dims[static_cast<std::size_t>(axis)])
        throw Error("preview slice", "index " + std::to_string(index) + " outside the volume");
    const VolumeShape c = coarse.shape();
    const std::array<int64_t, 3> coarseDims{c.inlines, c.crosslines, c.samples};
    // The covering coarse index, clamped for a level whose last voxel covers fewer than 2^L fine
    // ones.
    const int64_t fixed = std::min(index >> level, coarseDims[static_cast<std::size_t>(axis)] - 1);
    return upsampledSlice(axis == 0   ? coarse.inlineSlice(fixed)
                          : axis == 1 ? coarse.crosslineSlice(fixed)
                                      : coarse.timeSlice(fixed),
                          level, axis, full);
}

Slice2D upsampledSlice(const Slice2D& coarse, int level, int axis, const VolumeShape& full) {
    const std::array<int64_t, 3> dims{full.inlines, full.crosslines, full.samples};
    if (axis < 0 || axis > 2 || level < 0 || level > 62 || coarse.width < 1 || coarse.height < 1)
        throw Error("preview slice", "no level-" + std::to_string(level) + " slice of axis " +
                                         std::to_string(axis) + " to upsample");
    // Columns and rows as Volume lays them out: inline → (crossline, sample), crossline →
    // (inline, sample), time → (crossline, inline).
    const int columnAxis = axis == 1 ? 0 : 1;
    const int rowAxis = axis == 2 ? 0 : 2;
    Slice2D slice{
        dims[static_cast<std::size_t>(columnAxis)], dims[static_cast<std::size_t>(rowAxis)], {}};
    slice.values.resize(static_cast<std::size_t>(slice.width * slice.height));
    std::vector<int64_t> columns(static_cast<std::size_t>(slice.width));
    for (int64_t column = 0; column < slice.width; ++column)
        columns[static_cast<std::size_t>(column)] = std::min(column >> level, coarse.width - 1);
    for (int64_t row = 0; row < slice.height; ++row) {
        const float* from =
            coarse.values.data() + std::min(row >> level, coarse.height - 1) * coarse.width;
        float* to = slice.values.data() + row * slice.width;
        for (int64_t column = 0; column < slice.width; ++column)
            to[column] = from[columns[static_cast<std::size_t>(column)]];
    }
    return slice;
}

uint64_t sliceBrickBytes(const StoreLayout& layout, int level, int axis) {
    if (level < 0 || level >= static_cast<int>(layout.levels.size()) || axis < 0 || axis > 2)
        return 0;
    const VolumeShape& s = layout.levels[static_cast<std::size_t>(level)];
    const std::array<int64_t, 3> dims{s.inlines, s.crosslines, s.samples};
    const auto edge = static_cast<uint64_t>(layout.brickSize);
    uint64_t bricks = 1;
    for (int a = 0; a < 3; ++a)
        if (a != axis)
            bricks *= (static_cast<uint64_t>(dims[static_cast<std::size_t>(a)]) + edge - 1) / edge;
    return bricks * edge * edge * edge * voxelBytes(layout.type);
}

std::optional<int> intermediateSliceLevel(const StoreLayout& layout, int axis,
                                          uint64_t budgetBytes) {
    const int coarsest = static_cast<int>(layout.levels.size()) - 1;
    if (sliceBrickBytes(layout, 0, axis) <= budgetBytes) return std::nullopt;
    for (int level = 1; level < coarsest; ++level)
        if (sliceBrickBytes(layout, level, axis) <= budgetBytes) return level;
    return std::nullopt;
}

VolumeStatistics computeStatistics(const VolumeStore& store, int bins) {
    const StoreLayout& l = store.layout();
    const VolumeShape shape = l.shape();
    if (shape.voxelCount() == 0) throw Error(store.path().string(), "holds no voxels");
    StatisticsBuilder builder(bins);
    const int64_t step = l.brickSize;
    const std::size_t slabVoxels =
        static_cast<std::size_t>(step * shape.crosslines * shape.samples);
    std::vector<std::byte> raw(slabVoxels * voxelBytes(l.type));
    std::vector<float> amplitudes(slabVoxels);
    std::array<float, 256> table{};
    for (int code = 0; code < 256; ++code)
        table[static_cast<std::size_t>(code)] =
            static_cast<float>(l.mapping.offset + l.mapping.scale * code);
    for (int pass = 0; pass < 2; ++pass) {
        for (int64_t il = 0; il < shape.inlines; il += step) {
            const int64_t count = std::min(step, shape.inlines - il);
            store.read(0, {{il, 0, 0}, {count, shape.crosslines, shape.samples}}, raw.data());
            const auto n = static_cast<std::size_t>(count * shape.crosslines * shape.samples);
            if (l.type == VoxelType::Float32)
                std::memcpy(amplitudes.data(), raw.data(), n * 4);
            else
                for (std::size_t i = 0; i < n; ++i)
                    amplitudes[i] = table[static_cast<std::size_t>(raw[i])];
            const std::span<const float> values(amplitudes.data(), n);
            if (pass == 0)
                builder.addToRange(values);
            else
                builder.addToHistogram(values);
        }
        if (pass == 0) builder.startHistogram();
    }
    return builder.result();
}

}  // namespace penumbra
