#include <QCommandLineParser>
#include <QStringList>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "Cli.h"
#include "penumbra/core/Error.h"
#include "penumbra/render/Backends.h"
#include "penumbra/render/Downsample.h"
#include "penumbra/scene/DemoSurvey.h"
#include "penumbra/scene/ImageFiles.h"
#include "penumbra/scene/ProjectScene.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/scene/SceneBuilder.h"
#include "penumbra/scene/StreamedVolume.h"
#include "penumbra/seismic/Dataset.h"

namespace penumbra::cli {

int runRender(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Renders a volume headlessly with directional occlusion (do) or "
                       "emission-absorption (ea) and writes the "
                       "image (PNG, TIFF or EXR, from the extension) through OpenImageIO."));
    parser.addHelpOption();
    parser.addOptions({
        {"volume", "Dataset folder or .pvol volume to render.", "DIR|FILE"},
        {"project",
         "Render a project's saved 3D view (its volume, transfer function, horizons, slice "
         "planes, camera and render parameters) as the workspace shows it.",
         "FILE.penumbra"},
        {"demo", "Render the built-in demo survey."},
        {"demo-size", "Edge of the demo survey cube, 32–2048 (0: the default, 256).", "N", "0"},
        {"out", "Output image (.png, .tif, .exr).", "FILE"},
        {"width", "Image width.", "N", "800"},
        {"height", "Image height.", "N", "600"},
        {"tf",
         "Transfer function: gray, seismic, seismic-hide-zero (opacity ramp hiding near-zero "
         "amplitudes), or a JSON file saved by the editor.",
         "PRESET|FILE", "seismic-hide-zero"},
        {"shading", "do (directional occlusion) or ea (emission-absorption).", "do|ea", "do"},
        {"step", "Sampling step Δt in voxels.", "dt", "1"},
        {"occlusion-interval", "Occlusion interval Δb in samples.", "N", "1"},
        {"cone-angle", "Cone angle θ of the phase function, degrees.", "deg", "30"},
        {"absorption", "Absorption: scales the transfer function's opacity.", "x", "1"},
        {"ambient", "Ambient light intensity.", "x", "1"},
        {"light-azimuth",
         "Where the light comes from: degrees clockwise from grid north (--light-frame survey), "
         "or to the right of the viewer's direction (view). Without it: the headlight.",
         "deg"},
        {"light-elevation",
         "The light's elevation: degrees above the horizontal (survey) or above the viewer's "
         "direction (view), in [-90, 90].",
         "deg", "45"},
        {"light-frame", "survey (fixed to the survey, as a hill-shaded map) or view.",
         "survey|view", "survey"},
        {"camera",
         "azimuth,elevation,distance: degrees, degrees, and a multiple of the distance that frames "
         "the "
         "whole volume.",
         "az,el,d", "120,40,1"},
        {"ortho", "Orthographic instead of perspective camera."},
        {"quality", "final, or interactive (half resolution, doubled Δt and Δb).", "level",
         "final"},
        {"vertical-scale", "World units per sample (1 = one trace spacing).", "x", "1"},
        {"backend", "cpu, cuda or auto (CUDA when a device is present).", "name", "auto"},
        {"downsample",
         "Render a copy reduced by N per axis (also offered automatically when the volume does not "
         "fit in GPU memory).",
         "N", "1"},
        {"repeat", "Render N times and report the median time.", "N", "1"},
        {"stream",
         "Stream the volume's bricks from its HDF5 store (volume.h5) instead of reading it into "
         "memory: the first frame from the coarsest level, then frames with the bricks each asked "
         "for, until none is missing."},
        {"brick-budget",
         "With --stream: the memory for bricks, in MiB (0: a quarter of this machine's memory).",
         "MiB", "0"},
        {"device-brick-budget",
         "With --stream on the CUDA backend: the GPU memory for bricks, in MiB (0: half of the "
         "device's free memory).",
         "MiB", "0"},
        {"stats", "Print JSON with samples taken, ms per frame and the backend."},
    });
    processArguments(parser, arguments);
    try {
        if (!parser.isSet("out")) throw Error("--out FILE is required");
        const bool project = parser.isSet("project");
        if (int(parser.isSet("volume")) + int(parser.isSet("demo")) + int(project) != 1)
            throw Error("give exactly one of --volume DIR|FILE, --demo and --project FILE");
        // A project's view is the project's: options that would change it are refused.
        if (project)
            for (const char* name :
                 {"tf", "shading", "step", "occlusion-interval", "cone-angle", "absorption",
                  "ambient", "camera", "ortho", "vertical-scale", "downsample", "demo-size",
                  "light-azimuth", "light-elevation", "light-frame"})
                if (parser.isSet(name))
                    throw Error(std::string("--") + name +
                                " cannot be given with --project: the project's saved view "
                                "decides it");
        // Every option is checked before any work (a demo survey may take seconds to generate).
        const int width = integerOption(parser, "width", 1, 16384);
        const int height = integerOption(parser, "height", 1, 16384);
        const int demoSize = integerOption(parser, "demo-size", 0, 2048);
        if (demoSize != 0 && demoSize < 32)
            throw Error("--demo-size must be 0 (the default size) or in [32, 2048]");
        const double verticalScale = numberOption(parser, "vertical-scale", 0.01, 100);
        const std::vector<double> camera = finiteNumbers(parser.value("camera"), 3);
        if (camera.empty() || !(camera[2] > 0 && camera[2] <= 1000))
            throw Error(
                "--camera takes azimuth,elevation,distance: three numbers, the distance in "
                "(0, 1000], not '" +
                parser.value("camera").toStdString() + "'");
        render::RenderParams params;
        const QString shading = parser.value("shading");
        if (shading != "do" && shading != "ea") throw Error("--shading must be do or ea");
        params.shading = shading == "do" ? render::Shading::DirectionalOcclusion
                                         : render::Shading::EmissionAbsorption;
        params.step = static_cast<float>(numberOption(parser, "step", 0.01, 100));
        params.occlusionInterval = integerOption(parser, "occlusion-interval", 1, 100000);
        params.coneAngleDegrees = static_cast<float>(numberOption(parser, "cone-angle", 0, 88.9));
        params.absorption = static_cast<float>(numberOption(parser, "absorption", 0, 1000));
        params.ambient = static_cast<float>(numberOption(parser, "ambient", 0, 100));
        ProjectLight light;  // the headlight unless asked
        const QString lightFrame = parser.value("light-frame");
        if (lightFrame != "survey" && lightFrame != "view")
            throw Error("--light-frame must be survey or view");
        if (!parser.isSet("light-azimuth") &&
            (parser.isSet("light-elevation") || parser.isSet("light-frame")))
            throw Error("--light-elevation and --light-frame need --light-azimuth");
        if (parser.isSet("light-azimuth")) {
            light.frame = lightFrame == "survey" ? LightFrame::Survey : LightFrame::View;
            light.azimuthDegrees = light.frame == LightFrame::Survey
                                       ? numberOption(parser, "light-azimuth", 0, 360)
                                       : numberOption(parser, "light-azimuth", -180, 180);
            if (light.frame == LightFrame::Survey && light.azimuthDegrees == 360.0)
                light.azimuthDegrees = 0.0;
            light.elevationDegrees = numberOption(parser, "light-elevation", -90, 90);
        }
        const QString quality = parser.value("quality");
        if (quality != "final" && quality != "interactive")
            throw Error("--quality must be final or interactive");
        params.quality = quality == "final" ? render::Quality::Final : render::Quality::Interactive;
        params.background = {0.08f, 0.09f, 0.11f};
        int factor = integerOption(parser, "downsample", 1, 64);
        const int repeat = integerOption(parser, "repeat", 1, 1000);
        const render::Backend backend = render::parseBackend(parser.value("backend").toStdString());
        const bool stream = parser.isSet("stream");
        const int budgetMiB = integerOption(parser, "brick-budget", 0, 1 << 30);
        const int deviceBudgetMiB = integerOption(parser, "device-brick-budget", 0, 1 << 30);
        if (stream) {
            if (factor > 1) throw Error("--stream and --downsample exclude each other");
            if (parser.isSet("demo"))
                throw Error("--stream needs --volume: a dataset stored as HDF5");
        }

        // What is rendered: a project's saved view, or a dataset (or the demo) seen from the
        // options' camera with no planes or horizons. Both through the one scene builder.
        ProjectSceneSource opened;
        render::Scene scene;
        std::shared_ptr<StreamedVolume> streamed;
        double openMilliseconds = 0;
        if (project) {
            const auto start = std::chrono::steady_clock::now();
            opened = openProjectScene(parser.value("project").toStdString(),
                                      stream ? StoreAccess::Streamed : StoreAccess::Automatic);
            streamed = opened.streamed;
            openMilliseconds =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                    .count();
            for (const ProjectWarning& w : opened.project.warnings)
                std::fprintf(stderr, "penumbra: render: %s\n", w.message.c_str());
            // The workspace's session starts from these parameters; the project sets the rest.
            render::RenderParams base;
            base.quality = params.quality;
            scene = buildScene(opened.source(), opened.project.state.view, base, params.quality);
        } else {
            const std::filesystem::path sourcePath =
                parser.isSet("demo") ? ensureDemoSurvey(demoSize)
                                     : std::filesystem::path(parser.value("volume").toStdString());
            opened.dataset =
                openDataset(sourcePath, stream ? StoreAccess::Streamed : StoreAccess::InMemory);
            const Dataset& dataset = opened.dataset;
            if (stream) {
                if (!dataset.store)
                    throw Error(dataset.volumePath.string(),
                                "is not an HDF5 store, which --stream needs (penumbra convert "
                                "DATASET --out DIR --format hdf5 makes one)");
                const auto start = std::chrono::steady_clock::now();
                const std::size_t budget =
                    budgetMiB > 0 ? std::size_t(budgetMiB) << 20 : StreamedVolume::defaultBudget();
                streamed = std::make_shared<StreamedVolume>(dataset.store, budget);
                opened.streamed = streamed;
                openMilliseconds = std::chrono::duration<double, std::milli>(
                                       std::chrono::steady_clock::now() - start)
                                       .count();
            }
            const std::string tfName = parser.value("tf").toStdString();
            const double clip = symmetricClip(dataset.info.statistics);
            const auto presets = TransferFunction::presetNames();
            if (!parser.isSet("tf"))
                opened.transfer = defaultTransferFunction(dataset);  // coherence for semblance
            else if (std::find(presets.begin(), presets.end(), tfName) != presets.end() ||
                     tfName == "opacity-ramp")
                opened.transfer = TransferFunction::preset(tfName, clip);
            else
                opened.transfer = loadTransferFunction(tfName);
            ViewState view;
            view.slicePlanesShown = false;
            view.verticalScale = verticalScale;
            view.render = fromRenderParams(params);
            view.light = light;
            const SceneSource source = opened.source();
            render::Camera framing = framingCamera(
                sceneVolume(source, resolvedVerticalScale(dataset.info.shape, verticalScale)),
                static_cast<float>(camera[0]),
                static_cast<float>(std::clamp(camera[1], -89.0, 89.0)),
                static_cast<float>(camera[2]));
            framing.orthographic = parser.isSet("ortho");
            view.camera = fromCamera(framing);
            scene = buildScene(source, view, params, params.quality);
        }
        const Dataset& dataset = opened.dataset;
        if (const render::EffectiveLight used =
                render::effectiveLight(scene.params.light, scene.params.coneAngleDegrees);
            used.limited && scene.params.shading == render::Shading::DirectionalOcclusion)
            std::fprintf(stderr,
                         "penumbra: render: the light is %.0f° off the view axis, beyond the %.0f° "
                         "the occlusion cone allows%s: using %.0f° instead\n",
                         used.requestedTiltDegrees, used.tiltDegrees,
                         used.requestedTiltDegrees > 90.0f ? " (behind the volume)" : "",
                         used.tiltDegrees);
        const int w = std::max(1, static_cast<int>(width * scene.params.resolutionScale()));
        const int h = std::max(1, static_cast<int>(height * scene.params.resolutionScale()));

        std::string chosen;
        auto renderer = render::createRenderer(backend, &chosen);
        renderer->setBrickBudget(std::size_t(deviceBudgetMiB) << 20);
        render::DownsampledVolume reduced;
        if (factor > 1) {
            reduced = render::downsampleVolume(scene.volume, factor);
            scene.volume = reduced.view;
        }
        render::Image image;
        image.resize(w, h);
        std::vector<double> times;
        render::RenderStats stats;
        StreamedRenderReport streaming;
        if (streamed) {
            // The frames until convergence; --repeat then times the converged frame.
            streaming = renderStreamed(*renderer, scene, *streamed, image);
            stats = streaming.last;
        }
        for (int i = 0; i < repeat; ++i) {
            try {
                stats = renderer->render(scene, image);
            } catch (const render::VolumeTooLargeError& e) {
                // Offer (and take) the downsampled copy rather than failing.
                std::fprintf(stderr, "penumbra: render: %s\n", e.what());
                factor *= e.suggestedDownsample;
                reduced = render::downsampleVolume(volumeView(dataset.volume, 1.0f), factor);
                scene.volume = reduced.view;
                stats = renderer->render(scene, image);
            }
            times.push_back(stats.milliseconds);
        }
        std::sort(times.begin(), times.end());
        stats.milliseconds = times[times.size() / 2];

        const std::filesystem::path out = parser.value("out").toStdString();
        std::string extension = out.extension().string();
        std::transform(extension.begin(), extension.end(), extension.begin(),
                       [](unsigned char c) { return std::tolower(c); });
        if (extension == ".exr")
            writeImageFloat(out, w, h, image.pixels);
        else
            writeImageRgba8(out, w, h, image.toRgba8(scene.params.background));
        if (parser.isSet("stats")) {
            nlohmann::json j;
            j["backend"] = stats.backend;
            j["backend_detail"] = chosen;
            j["shading"] = toString(scene.params.shading);
            j["width"] = w;
            j["height"] = h;
            j["samples"] = stats.samples;
            j["ms_per_frame"] = stats.milliseconds;
            j["samples_per_second"] =
                stats.milliseconds > 0 ? stats.samples / (stats.milliseconds / 1000.0) : 0.0;
            j["occlusion_intervals"] = stats.intervals;
            j["step"] = stats.step;
            j["frames"] = repeat;
            j["downsample"] = factor;
            j["volume"] = {scene.volume.dims.z, scene.volume.dims.y, scene.volume.dims.x};
            if (streamed) {
                j["stream"] = {
                    {"open_ms", openMilliseconds},
                    {"first_frame_ms", streaming.first.milliseconds},
                    {"frames_to_converge", streaming.frames},
                    {"bricks_loaded", streaming.bricksLoaded},
                    {"bytes_loaded", streaming.bytesLoaded},
                    {"load_ms", streaming.loadMilliseconds},
                    {"bricks_left_out", streaming.bricksSkipped},
                    {"device_uploads", streaming.deviceUploads},
                    {"bricks_missing", stats.bricks.missing.size()},
                    {"bricks_used", stats.bricks.used.size()},
                    {"coarser_samples", stats.bricks.coarserSamples},
                    {"budget_bytes", streamed->budget()},
                };
            }
            printLine(QString::fromStdString(j.dump()));
        }
        return 0;
    } catch (const std::exception& e) {
        printError(QStringLiteral("render: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

}  // namespace penumbra::cli
