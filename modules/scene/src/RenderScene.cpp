#include "penumbra/scene/RenderScene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "penumbra/core/AtomicFile.h"

namespace penumbra {

glm::mat4 surveyVoxelToWorld(const VolumeShape& shape, float verticalScale) {
    const glm::ivec3 dims(static_cast<int>(shape.samples), static_cast<int>(shape.crosslines),
                          static_cast<int>(shape.inlines));
    const glm::mat3 axes(glm::vec3(0, -1, 0), glm::vec3(1, 0, 0), glm::vec3(0, 0, -1));
    return render::centredVoxelToWorld(dims, glm::vec3(verticalScale, 1.0f, 1.0f), axes);
}

render::VolumeView volumeView(const Volume& volume, float verticalScale) {
    render::VolumeView v;
    v.voxels = volume.data();
    v.format = volume.type() == VoxelType::UInt8 ? render::VoxelFormat::UInt8
                                                 : render::VoxelFormat::Float32;
    const VolumeShape s = volume.shape();
    v.dims = {static_cast<int>(s.samples), static_cast<int>(s.crosslines),
              static_cast<int>(s.inlines)};
    v.voxelToWorld = surveyVoxelToWorld(s, verticalScale);
    v.revision = volume.storageIdentity();
    return v;
}

render::TransferTable transferTable(const TransferFunction& tf, const Volume& volume) {
    return transferTable(tf, volume.type(), volume.mapping());
}

render::TransferTable transferTable(const TransferFunction& tf, VoxelType type,
                                    const ValueMapping& mapping) {
    render::TransferTable t;
    const auto fill = [&](const std::vector<Rgba>& entries) {
        t.entries.assign(entries.begin(), entries.end());
    };
    if (type == VoxelType::UInt8) {
        fill(tf.tableForCodes(mapping.offset, mapping.scale));
    } else {
        fill(tf.table(1024));
        t.valueMin = static_cast<float>(tf.valueMin);
        t.valueMax = static_cast<float>(tf.valueMax);
    }
    return t;
}

std::vector<std::array<float, 3>> planeColourTable(const render::TransferTable& table,
                                                   const Volume& volume, SeismicColormap map,
                                                   double clip, bool reversed) {
    return planeColourTable(table, volume.type(), volume.mapping(), map, clip, reversed);
}

std::vector<std::array<float, 3>> planeColourTable(const render::TransferTable& table,
                                                   VoxelType type, const ValueMapping& mapping,
                                                   SeismicColormap map, double clip,
                                                   bool reversed) {
    const std::size_t n = table.entries.size();
    std::vector<std::array<float, 3>> colours(n);
    std::array<float, 256> codes{};
    for (int code = 0; code < 256; ++code)
        codes[static_cast<std::size_t>(code)] =
            static_cast<float>(mapping.offset + mapping.scale * code);  // as Volume::codeAmplitudes
    const double span = clip > 0.0 ? clip : 1.0;
    for (std::size_t i = 0; i < n; ++i) {
        const double amplitude =
            type == VoxelType::UInt8 && n == 256
                ? codes[i]
                : table.valueMin + (table.valueMax - table.valueMin) * static_cast<double>(i) /
                                       static_cast<double>(std::max<std::size_t>(n - 1, 1));
        const double t = std::clamp(0.5 + 0.5 * amplitude / span, 0.0, 1.0);
        const auto c = colormapColour(map, reversed ? 1.0 - t : t);
        colours[i] = {c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f};
    }
    return colours;
}

double defaultVerticalScale(const VolumeShape& shape) {
    const double across = static_cast<double>(std::max(shape.inlines, shape.crosslines));
    if (shape.samples <= 0) return 1.0;
    return std::clamp(across / static_cast<double>(shape.samples), 0.01, 1.0);
}

double symmetricClip(const VolumeStatistics& stats, double percentile) {
    const double clip = std::max(std::abs(stats.percentile(percentile)),
                                 std::abs(stats.percentile(100.0 - percentile)));
    if (std::isfinite(clip) && clip > 0.0) return std::min(clip, 1e38);
    // Statistics that give no percentile: the largest magnitude, or 1 where even that is not
    // finite (a volume without data, a damaged header). Never NaN: every colour table and
    // transfer function is built on this clip.
    if (std::isfinite(stats.min) && std::isfinite(stats.max))
        return std::min(std::max({std::abs(stats.min), std::abs(stats.max), 1e-6}), 1e38);
    return 1.0;
}

TransferFunction defaultTransferFunction(const VolumeStatistics& stats) {
    return TransferFunction::seismicHideZero(symmetricClip(stats));
}

TransferFunction defaultTransferFunction(const Dataset& dataset) {
    const std::filesystem::path record = dataset.folder / kAttributeFileName;
    std::error_code ec;
    if (!dataset.folder.empty() && std::filesystem::is_regular_file(record, ec)) {
        std::string kind;
        try {
            kind = nlohmann::json::parse(readTextDocument(record, 1 << 16)).value("kind", "");
        } catch (const std::exception&) {
            kind.clear();  // an unreadable record: the dataset is still a volume of numbers
        }
        if (kind == "semblance") {
            TransferFunction tf;
            tf.name = "coherence";
            tf.valueMin = 0.0;
            tf.valueMax = 1.0;
            tf.colors = {{0.0, 0.0f, 0.0f, 0.0f}, {1.0, 1.0f, 1.0f, 1.0f}};
            tf.opacity = {{0.0, 0.9f}, {0.5, 0.6f}, {0.85, 0.05f}, {1.0, 0.0f}};
            return tf;
        }
    }
    return defaultTransferFunction(dataset.info.statistics);
}

namespace {

// The centre and the bounding radius of the volume's box in world space.
std::pair<glm::vec3, float> boundingSphere(const render::VolumeView& view) {
    glm::vec3 lo(1e30f), hi(-1e30f);
    for (int c = 0; c < 8; ++c) {
        const glm::vec3 v((c & 1) ? view.dims.x - 0.5f : -0.5f,
                          (c & 2) ? view.dims.y - 0.5f : -0.5f,
                          (c & 4) ? view.dims.z - 0.5f : -0.5f);
        const glm::vec3 w(view.voxelToWorld * glm::vec4(v, 1.0f));
        lo = glm::min(lo, w);
        hi = glm::max(hi, w);
    }
    return {0.5f * (lo + hi), 0.5f * glm::length(hi - lo)};
}

}  // namespace

render::Camera framingCamera(const render::VolumeView& view, float azimuth, float elevation,
                             float distanceFactor) {
    const auto [centre, radius] = boundingSphere(view);
    render::Camera camera;
    camera.azimuthDegrees = azimuth;
    camera.elevationDegrees = elevation;
    camera.frame(centre, radius);
    camera.distance *= std::max(distanceFactor, 0.05f);
    camera.orthographicHeight *= std::max(distanceFactor, 0.05f);
    camera.fitClipPlanes(centre, radius);
    return camera;
}

render::Camera framingCamera(const render::VolumeView& view, const render::Camera& like) {
    const auto [centre, radius] = boundingSphere(view);
    render::Camera camera = like;
    camera.frame(centre, radius);
    camera.fitClipPlanes(centre, radius);
    return camera;
}

std::array<uint8_t, 3> depthColour(double t) {
    // Google's Turbo colormap (polynomial fit), reversed: shallow red, deep blue.
    const double x = std::clamp(1.0 - t, 0.0, 1.0);
    const double r =
        0.13572138 +
        x * (4.61539260 +
             x * (-42.66032258 + x * (132.13108234 + x * (-152.94239396 + x * 59.28637943))));
    const double g =
        0.09140261 + x * (2.19418839 + x * (4.84296658 + x * (-14.18503333 +
                                                              x * (4.27729857 + x * 2.82956604))));
    const double b =
        0.10667330 +
        x * (12.64194608 +
             x * (-60.58204836 + x * (110.36276771 + x * (-89.90310912 + x * 27.34824973))));
    auto byte = [](double v) {
        return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
    };
    return {byte(r), byte(g), byte(b)};
}

}  // namespace penumbra
