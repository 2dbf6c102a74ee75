#include "penumbra/seismic/Import.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <functional>
#include <optional>

#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"
#include "penumbra/survey/Geodesy.h"
#include "penumbra/survey/SurveyJson.h"

namespace penumbra {
namespace detail {
void readSegyInto(const SegyInfo& info, const SegyReadOptions& options, Volume& volume,
                  const ProgressCallback& progress);
void readSegyByInline(const SegyInfo& info, const SegyReadOptions& options,
                      const std::function<void(const float*)>& deliver,
                      const ProgressCallback& progress);
}  // namespace detail

namespace {

// Maps a sub-range of an overall progress bar onto a callback.
ProgressCallback subRange(const ProgressCallback& progress, double from, double to) {
    if (!progress) return {};
    return [=](double f) { return progress(from + (to - from) * f); };
}

const std::byte* bytesOf(const void* p) {
    return static_cast<const std::byte*>(p);
}

// The second statistics pass over a finished store's level 0, a brick layer at a time.
// `amplitudes(raw, n)` gives the n voxels' amplitudes.
template <typename Amplitudes>
void histogramPass(const Hdf5StoreWriter& store, const VolumeShape& shape, VoxelType type,
                   int64_t step, StatisticsBuilder& builder, Amplitudes&& amplitudes) {
    builder.startHistogram();
    std::vector<std::byte> raw(static_cast<std::size_t>(step * shape.crosslines * shape.samples) *
                               voxelBytes(type));
    for (int64_t il = 0; il < shape.inlines; il += step) {
        const int64_t count = std::min(step, shape.inlines - il);
        store.readInlines(il, count, raw.data());
        builder.addToHistogram(amplitudes(
            raw.data(), static_cast<std::size_t>(count * shape.crosslines * shape.samples)));
    }
}

}  // namespace

// The statistics' first pass runs on the way in, their second reads the store back.
VolumeStatistics writeStoreFromInlines(const Survey& s, const std::filesystem::path& path,
                                       VoxelType type, const QuantizeOptions& quantize,
                                       const StoreWriteOptions& storeOptions,
                                       const std::filesystem::path& stagingFolder,
                                       const InlineProducer& produce,
                                       const ProgressCallback& progress) {
    VolumeStatistics statistics;
    const VolumeShape shape{s.inlines.count(), s.crosslines.count(), s.z.count};
    const auto inlineVoxels = static_cast<std::size_t>(shape.crosslines * shape.samples);
    const int64_t step = storeOptions.brickSize;
    auto floatsOf = [](const std::byte* raw, std::size_t n) {
        return std::span<const float>(reinterpret_cast<const float*>(raw), n);
    };
    const bool quantise = type == VoxelType::UInt8;
    StoreWriteOptions floatOptions = storeOptions;
    if (quantise) floatOptions = {.brickSize = storeOptions.brickSize, .coarseLevels = false};
    Hdf5StoreWriter floats(quantise ? stagingFolder / ".staging-float32.h5" : path, shape,
                           VoxelType::Float32, {}, floatOptions);
    StatisticsBuilder floatStats;
    produce(
        [&](const float* line) {
            floatStats.addToRange({line, inlineVoxels});
            floats.appendInlines(bytesOf(line), 1);
        },
        subRange(progress, 0.0, quantise ? 0.55 : 0.9));
    floats.finish();
    histogramPass(floats, shape, VoxelType::Float32, step, floatStats, floatsOf);
    if (!quantise) {
        statistics = floatStats.result();
        floats.commit(s, statistics);
        writeXdmfSidecar(*openHdf5Store(path),
                         std::filesystem::path(path).replace_extension(kXdmfSidecarExtension));
        return statistics;
    }
    if (!reportProgress(progress, 0.65)) throw Cancelled();
    const auto [lo, hi] = quantizeRange(floatStats.result(), quantize);
    const ValueMapping mapping{lo, (hi - lo) / 255.0};
    const double toCode = 255.0 / (hi - lo);
    Volume table = Volume::allocate({1, 1, 1}, VoxelType::UInt8, mapping);
    const std::array<float, 256> amplitudeOf = table.codeAmplitudes();
    std::vector<float> amplitudes(static_cast<std::size_t>(step) * inlineVoxels);
    auto codesToAmplitudes = [&](const std::byte* raw, std::size_t n) {
        for (std::size_t i = 0; i < n; ++i)
            amplitudes[i] = amplitudeOf[static_cast<uint8_t>(raw[i])];
        return std::span<const float>(amplitudes.data(), n);
    };
    Hdf5StoreWriter codes(path, shape, VoxelType::UInt8, mapping, storeOptions);
    StatisticsBuilder codeStats;
    std::vector<float> slab(static_cast<std::size_t>(step) * inlineVoxels);
    std::vector<uint8_t> quantised(slab.size());
    for (int64_t il = 0; il < shape.inlines; il += step) {
        const int64_t count = std::min(step, shape.inlines - il);
        const std::size_t n = static_cast<std::size_t>(count) * inlineVoxels;
        floats.readInlines(il, count, reinterpret_cast<std::byte*>(slab.data()));
        for (std::size_t i = 0; i < n; ++i) quantised[i] = quantizedCode(slab[i], lo, toCode);
        codeStats.addToRange(codesToAmplitudes(bytesOf(quantised.data()), n));
        codes.appendInlines(bytesOf(quantised.data()), count);
        if (!reportProgress(progress, 0.65 + 0.3 * double(il + count) / double(shape.inlines)))
            throw Cancelled();
    }
    codes.finish();
    histogramPass(codes, shape, VoxelType::UInt8, step, codeStats, codesToAmplitudes);
    statistics = codeStats.result();
    codes.commit(s, statistics);
    writeXdmfSidecar(*openHdf5Store(path),
                     std::filesystem::path(path).replace_extension(kXdmfSidecarExtension));
    return statistics;
}

VolumeFormat resolveVolumeFormat(VolumeFormat format, const VolumeShape& shape, VoxelType type,
                                 double memoryBytes) {
    if (format != VolumeFormat::Automatic) return format;
    if (memoryBytes <= 0) memoryBytes = physicalMemoryBytes();
    const double bytes = double(shape.voxelCount()) * double(voxelBytes(type));
    return bytes > kInMemoryShare * memoryBytes ? VolumeFormat::Hdf5 : VolumeFormat::Native;
}

namespace {

// Writes the volume, the survey and the manifest into the staging folder and swaps it in.
void writeDataset(ImportResult& result, DatasetWriter& dataset, const ImportOptions& options,
                  const std::filesystem::path& segyPath, const ProgressCallback& progress) {
    const Survey& s = result.info.survey;
    const VolumeShape shape{s.inlines.count(), s.crosslines.count(), s.z.count};
    if (options.format == VolumeFormat::Hdf5) {
        result.statistics = writeStoreFromInlines(
            s, dataset.storePath(), options.output, options.quantize, options.store,
            dataset.folder(),
            [&](const std::function<void(const float*)>& deliver,
                const ProgressCallback& inlineProgress) {
                detail::readSegyByInline(result.info, options.read, deliver, inlineProgress);
            },
            subRange(progress, 0.1, 0.99));
    } else if (options.output == VoxelType::Float32) {
        VolumeFileWriter writer(dataset.volumePath(), shape, VoxelType::Float32);
        detail::readSegyInto(result.info, options.read, writer.volume(),
                             subRange(progress, 0.1, 0.9));
        writer.commit(subRange(progress, 0.9, 0.99));
    } else {
        // Quantisation needs the amplitude distribution first: read into a hidden float32 file
        // (never committed), then quantise into the real one.
        VolumeFileWriter staging(dataset.folder() / ".staging-float32.pvol", shape,
                                 VoxelType::Float32);
        detail::readSegyInto(result.info, options.read, staging.volume(),
                             subRange(progress, 0.1, 0.7));
        const VolumeStatistics floatStats = computeStatistics(staging.volume());
        if (!reportProgress(progress, 0.75)) throw Cancelled();
        const auto [lo, hi] = quantizeRange(floatStats, options.quantize);
        VolumeFileWriter writer(dataset.volumePath(), shape, VoxelType::UInt8,
                                ValueMapping{lo, (hi - lo) / 255.0});
        const Volume quantised = quantizeToUInt8(staging.volume(), floatStats, options.quantize);
        std::memcpy(writer.volume().mutableData(), quantised.data(), quantised.byteSize());
        writer.commit(subRange(progress, 0.9, 0.99));
    }
    if (options.format == VolumeFormat::Native)
        result.statistics = readVolumeInfo(dataset.volumePath()).statistics;
    saveSurvey(dataset.surveyPath(), s);
    if (!reportProgress(progress, 0.995)) throw Cancelled();
    dataset.commit("penumbra import " + segyPath.filename().string(), options.commitObserver);
}

}  // namespace

ImportResult importSegy(const std::filesystem::path& segyPath,
                        const std::filesystem::path& outputFolder, const ImportOptions& options,
                        const ProgressCallback& progress) {
    if (options.epsg) GeoReference check(*options.epsg);  // fail early on an unknown CRS
    checkDatasetTarget(outputFolder, options.existing);   // and on a folder it may not replace
    ImportResult result;
    result.info = scanSegy(segyPath, options.read, false, subRange(progress, 0.0, 0.1));
    if (result.info.hasCoordinates)
        result.info.survey.epsg = options.epsg;
    else
        result.crsDropped = options.epsg.has_value();  // line numbers are no CRS's coordinates

    const Survey& s = result.info.survey;
    ImportOptions resolved = options;
    resolved.format = resolveVolumeFormat(
        options.format, {s.inlines.count(), s.crosslines.count(), s.z.count}, options.output);
    result.format = resolved.format;
    DatasetWriter dataset(outputFolder, options.existing);
    dataset.write([&] { writeDataset(result, dataset, resolved, segyPath, progress); });
    result.volumePath = dataset.target() /
                        (resolved.format == VolumeFormat::Hdf5 ? kStoreFileName : kVolumeFileName);
    result.surveyPath = dataset.target() / kSurveyFileName;
    reportProgress(progress, 1.0);
    return result;
}

namespace {

// Reads whole inlines of a .pvol with pread, so that nothing of it is mapped (mapped pages would
// count as resident memory).
class PvolInlineReader {
  public:
    explicit PvolInlineReader(const std::filesystem::path& path)
        : path_(path), info_(readVolumeInfo(path)), fd_(openRegularFileForReading(path)) {}
    ~PvolInlineReader() { ::close(fd_); }
    PvolInlineReader(const PvolInlineReader&) = delete;
    PvolInlineReader& operator=(const PvolInlineReader&) = delete;

    const VolumeFileInfo& info() const { return info_; }
    void read(int64_t first, int64_t count, std::byte* out) const {
        const std::size_t inlineBytes =
            static_cast<std::size_t>(info_.shape.crosslines * info_.shape.samples) *
            voxelBytes(info_.type);
        std::size_t left = inlineBytes * static_cast<std::size_t>(count);
        auto offset = static_cast<off_t>(info_.dataOffset + inlineBytes * std::size_t(first));
        while (left > 0) {
            const ssize_t n = ::pread(fd_, out, left, offset);
            if (n <= 0)
                throw Error(path_.string(),
                            n == 0 ? "ends before its voxels do (truncated)"
                                   : std::string("cannot read: ") + std::strerror(errno));
            out += n;
            offset += n;
            left -= static_cast<std::size_t>(n);
        }
    }

  private:
    std::filesystem::path path_;
    VolumeFileInfo info_;
    int fd_;
};

}  // namespace

std::filesystem::path convertDataset(const std::filesystem::path& source,
                                     const std::filesystem::path& outputFolder,
                                     const ConvertOptions& options,
                                     const ProgressCallback& progress) {
    namespace fs = std::filesystem;
    checkDatasetTarget(outputFolder, options.existing);
    // Opening checks the manifest, the survey against the volume, and (for a store) reads its
    // level 0; a .pvol is only mapped, and read below by pread.
    const Dataset dataset = openDataset(source);
    const VolumeShape shape = dataset.volume.shape();
    const VoxelType type = dataset.volume.type();
    std::error_code ec;
    if (fs::exists(outputFolder, ec) && fs::equivalent(outputFolder, dataset.folder, ec))
        throw Error(outputFolder.string(), "is the dataset being converted; choose a new folder");
    DatasetWriter writer(outputFolder, options.existing);
    fs::path written;
    writer.write([&] {
        if (options.format == VolumeFormat::Hdf5) {
            Hdf5StoreWriter store(writer.storePath(), shape, type, dataset.volume.mapping(),
                                  options.store);
            const int64_t step = options.store.brickSize;
            const std::size_t inlineBytes =
                static_cast<std::size_t>(shape.crosslines * shape.samples) * voxelBytes(type);
            std::optional<PvolInlineReader> pvol;
            if (!dataset.store) pvol.emplace(dataset.volumePath);
            std::vector<std::byte> slab(pvol ? inlineBytes * std::size_t(step) : 0);
            for (int64_t il = 0; il < shape.inlines; il += step) {
                const int64_t count = std::min(step, shape.inlines - il);
                if (pvol) {
                    pvol->read(il, count, slab.data());
                    store.appendInlines(slab.data(), count);
                } else {
                    store.appendInlines(dataset.volume.data() + inlineBytes * std::size_t(il),
                                        count);
                }
                if (!reportProgress(progress, 0.95 * double(il + count) / double(shape.inlines)))
                    throw Cancelled();
            }
            store.commit(dataset.survey, dataset.info.statistics);
            writeXdmfSidecar(*openHdf5Store(writer.storePath()), writer.folder() / kXdmfFileName);
            written = kStoreFileName;
        } else {
            writeVolume(writer.volumePath(), dataset.volume, &dataset.info.statistics);
            written = kVolumeFileName;
        }
        saveSurvey(writer.surveyPath(), dataset.survey);
        // The dataset's other files: horizons and the synthetic model, as they are.
        if (!notARegularFile(dataset.folder / kDatasetManifestName))
            for (const auto& entry : fs::directory_iterator(dataset.folder)) {
                const std::string name = entry.path().filename().string();
                if (name.empty() || name[0] == '.' || !entry.is_regular_file() ||
                    name == kVolumeFileName || name == kStoreFileName || name == kXdmfFileName ||
                    name == kSurveyFileName || name == kDatasetManifestName)
                    continue;
                if (name.rfind("horizon_", 0) == 0 || name == "synthetic.json")
                    fs::copy_file(entry.path(), writer.folder() / name);
            }
        if (!reportProgress(progress, 0.99)) throw Cancelled();
        writer.commit("penumbra convert " + source.filename().string());
    });
    reportProgress(progress, 1.0);
    return writer.target() / written;
}

}  // namespace penumbra
