#include "penumbra/attributes/Attributes.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include "TraceAttributes.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/seismic/Import.h"
#include "penumbra/survey/SurveyJson.h"

namespace penumbra {
namespace {

struct KindName {
    AttributeKind kind;
    const char* name;
    const char* title;
};
constexpr KindName kKinds[] = {
    {AttributeKind::Envelope, "envelope", "Envelope"},
    {AttributeKind::Phase, "phase", "Instantaneous phase"},
    {AttributeKind::Frequency, "frequency", "Instantaneous frequency"},
    {AttributeKind::CosinePhase, "cosphase", "Cosine of phase"},
    {AttributeKind::Rms, "rms", "RMS amplitude"},
    {AttributeKind::Semblance, "semblance", "Semblance"},
};

const KindName& entry(AttributeKind kind) {
    for (const KindName& k : kKinds)
        if (k.kind == kind) return k;
    return kKinds[0];
}

int threadCount(const AttributeParams& params) {
    if (params.threads > 0) return params.threads;
    return std::max(1u, std::thread::hardware_concurrency());
}

}  // namespace

const char* toString(AttributeKind kind) {
    return entry(kind).name;
}

const char* attributeTitle(AttributeKind kind) {
    return entry(kind).title;
}

std::optional<AttributeKind> attributeKindFromString(std::string_view name) {
    for (const KindName& k : kKinds)
        if (name == k.name) return k.kind;
    return std::nullopt;
}

const char* attributeUnit(AttributeKind kind, ZDomain domain) {
    switch (kind) {
        case AttributeKind::Phase:
            return "degrees";
        case AttributeKind::Frequency:
            return domain == ZDomain::Time ? "Hz" : "cycles per 1000 units";
        default:
            return "";
    }
}

double attributeSampleInterval(const ZAxis& z) {
    // Milliseconds to seconds (Hz); metres or feet to thousands of them (cycles per km or kft).
    return z.step / 1000.0;
}

void checkAttributeParams(const AttributeParams& params) {
    if (usesWindow(params.kind) && (params.window < 1 || params.window > kMaxAttributeWindow))
        throw Error(std::string("the ") + toString(params.kind) + " window must be 1 to " +
                    std::to_string(kMaxAttributeWindow) + " samples either side");
    if (!(std::isfinite(params.sampleInterval) && params.sampleInterval > 0.0))
        throw Error("the sample interval must be a positive number");
    if (params.threads < 0) throw Error("the thread count must not be negative");
}

void streamAttribute(const VolumeShape& shape, const AttributeParams& params, int64_t slabInlines,
                     const InlineRead& read, const InlineWrite& write,
                     const ProgressCallback& progress) {
    checkAttributeParams(params);
    if (shape.inlines <= 0 || shape.crosslines <= 0 || shape.samples <= 0) return;
    if (shape.samples > (int64_t(1) << 30)) throw Error("traces of more than 2^30 samples");
    slabInlines = std::clamp<int64_t>(slabInlines, 1, shape.inlines);
    const int64_t nx = shape.crosslines, ns = shape.samples;
    const auto inlineValues = static_cast<std::size_t>(nx * ns);
    const bool neighbours = params.kind == AttributeKind::Semblance;
    const int64_t halo = neighbours ? 1 : 0;
    attributes::TracePlans plans(static_cast<int>(ns));
    const int threads = static_cast<int>(
        std::min<int64_t>(threadCount(params), std::max<int64_t>(1, slabInlines * nx)));
    std::vector<std::unique_ptr<attributes::TraceKernel>> kernels;
    for (int t = 0; t < threads; ++t)
        kernels.push_back(std::make_unique<attributes::TraceKernel>(plans, params));
    std::vector<float> input(static_cast<std::size_t>(slabInlines + 2 * halo) * inlineValues);
    std::vector<float> output(static_cast<std::size_t>(slabInlines) * inlineValues);
    for (int64_t first = 0; first < shape.inlines; first += slabInlines) {
        const int64_t count = std::min(slabInlines, shape.inlines - first);
        const int64_t lo = std::max<int64_t>(0, first - halo);
        const int64_t hi = std::min(shape.inlines, first + count + halo);
        read(lo, hi - lo, input.data());
        auto traceAt = [&](int64_t il, int64_t xl) -> const float* {
            if (il < lo || il >= hi || xl < 0 || xl >= nx) return nullptr;
            return input.data() + static_cast<std::size_t>((il - lo) * nx + xl) * ns;
        };
        const int64_t traces = count * nx;
        auto work = [&](int t) {
            attributes::TraceKernel& kernel = *kernels[static_cast<std::size_t>(t)];
            for (int64_t i = traces * t / threads; i < traces * (t + 1) / threads; ++i) {
                const int64_t il = first + i / nx, xl = i % nx;
                attributes::TraceNeighbourhood around{};
                if (neighbours) {
                    for (int a = -1; a <= 1; ++a)
                        for (int b = -1; b <= 1; ++b)
                            around[static_cast<std::size_t>((a + 1) * 3 + b + 1)] =
                                traceAt(il + a, xl + b);
                } else {
                    around[4] = traceAt(il, xl);
                }
                kernel.compute(around, output.data() + static_cast<std::size_t>(i) * ns);
            }
        };
        if (threads == 1) {
            work(0);
        } else {
            std::vector<std::jthread> pool;
            for (int t = 0; t < threads; ++t) pool.emplace_back(work, t);
        }
        // Progress per inline written, so that a survey of one slab still shows it move.
        for (int64_t k = 0; k < count; ++k) {
            write(output.data() + static_cast<std::size_t>(k) * inlineValues);
            if (!reportProgress(progress, double(first + k + 1) / double(shape.inlines)))
                throw Cancelled();
        }
    }
}

Volume computeAttribute(const Volume& amplitudes, const AttributeParams& params,
                        const ProgressCallback& progress) {
    const VolumeShape shape = amplitudes.shape();
    Volume out = Volume::allocate(shape, VoxelType::Float32);
    const auto inlineValues = static_cast<std::size_t>(shape.crosslines * shape.samples);
    float* next = out.mutableF32();
    streamAttribute(
        shape, params, shape.inlines,
        [&](int64_t first, int64_t count, float* values) {
            if (amplitudes.type() == VoxelType::Float32) {
                std::memcpy(values,
                            amplitudes.f32() + static_cast<std::size_t>(first) * inlineValues,
                            static_cast<std::size_t>(count) * inlineValues * sizeof(float));
                return;
            }
            const std::array<float, 256> amplitudeOf = amplitudes.codeAmplitudes();
            const uint8_t* codes = amplitudes.u8() + static_cast<std::size_t>(first) * inlineValues;
            for (std::size_t i = 0; i < static_cast<std::size_t>(count) * inlineValues; ++i)
                values[i] = amplitudeOf[codes[i]];
        },
        [&](const float* values) {
            std::memcpy(next, values, inlineValues * sizeof(float));
            next += inlineValues;
        },
        progress);
    return out;
}

std::filesystem::path computeAttributeDataset(const std::filesystem::path& source,
                                              const std::filesystem::path& outputFolder,
                                              const AttributeDatasetOptions& options,
                                              const ProgressCallback& progress) {
    namespace fs = std::filesystem;
    checkDatasetTarget(outputFolder, options.existing);
    const Dataset dataset = openDataset(source, StoreAccess::Streamed);
    std::error_code ec;
    if (fs::exists(outputFolder, ec) && fs::equivalent(outputFolder, dataset.folder, ec))
        throw Error(outputFolder.string(), "is the attribute's input; choose a new folder");
    AttributeParams params = options.params;
    if (!(params.sampleInterval > 0.0))
        params.sampleInterval = attributeSampleInterval(dataset.survey.z);
    checkAttributeParams(params);
    const VolumeShape shape = dataset.info.shape;
    const VoxelType type = dataset.info.type;
    const auto inlineValues = static_cast<std::size_t>(shape.crosslines * shape.samples);
    const std::size_t inlineBytes = inlineValues * sizeof(float);
    // Input (with its halo) and output slabs within the budget, aligned to the store's bricks
    // where they fit, so that a brick layer is read once.
    int64_t slab =
        std::max<int64_t>(1, static_cast<int64_t>(options.slabBytes / (3 * inlineBytes)));
    if (dataset.store) {
        const int64_t brick = dataset.store->layout().brickSize;
        slab = slab >= brick ? slab / brick * brick : slab;
    }
    const std::array<float, 256> amplitudeOf =
        type == VoxelType::UInt8
            ? Volume::allocate({1, 1, 1}, VoxelType::UInt8, dataset.info.mapping).codeAmplitudes()
            : std::array<float, 256>{};
    std::vector<std::byte> raw;
    const InlineRead read = [&](int64_t first, int64_t count, float* values) {
        const std::size_t n = static_cast<std::size_t>(count) * inlineValues;
        const std::byte* bytes = nullptr;
        const VoxelBox box{{first, 0, 0}, {count, shape.crosslines, shape.samples}};
        if (dataset.store && type == VoxelType::Float32) {
            dataset.store->read(0, box, reinterpret_cast<std::byte*>(values));  // no copy
            return;
        }
        if (dataset.store) {
            raw.resize(n);
            dataset.store->read(0, box, raw.data());
            bytes = raw.data();
        } else {
            bytes = dataset.volume.data() +
                    static_cast<std::size_t>(first) * inlineValues * voxelBytes(type);
        }
        if (type == VoxelType::Float32) {
            std::memcpy(values, bytes, n * sizeof(float));
        } else {
            for (std::size_t i = 0; i < n; ++i)
                values[i] = amplitudeOf[static_cast<uint8_t>(bytes[i])];
        }
    };
    DatasetWriter writer(outputFolder, options.existing);
    writer.write([&] {
        writeStoreFromInlines(
            dataset.survey, writer.storePath(), VoxelType::Float32, {}, options.store,
            writer.folder(),
            [&](const std::function<void(const float*)>& deliver, const ProgressCallback& p) {
                streamAttribute(shape, params, slab, read, deliver, p);
            },
            [&](double f) { return reportProgress(progress, 0.98 * f); });
        saveSurvey(writer.surveyPath(), dataset.survey);
        nlohmann::json record = {
            {"kind", toString(params.kind)},
            {"title", attributeTitle(params.kind)},
            {"unit", attributeUnit(params.kind, dataset.survey.z.domain)},
            {"source", fs::absolute(dataset.folder).lexically_normal().string()}};
        if (usesWindow(params.kind)) record["window"] = params.window;
        if (params.kind == AttributeKind::Frequency)
            record["sampleInterval"] = params.sampleInterval;
        writeFileAtomically(writer.folder() / kAttributeFileName, record.dump(2) + "\n");
        if (!reportProgress(progress, 0.99)) throw Cancelled();
        writer.commit(std::string("penumbra attribute ") + toString(params.kind) + " " +
                      source.filename().string());
    });
    reportProgress(progress, 1.0);
    return writer.target() / kStoreFileName;
}

}  // namespace penumbra
