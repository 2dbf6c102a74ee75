#include <QCommandLineParser>

#include <cmath>

#include "Cli.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/HorizonIO.h"
#include "penumbra/project/Project.h"
#include "penumbra/project/ProjectLock.h"
#include "penumbra/scene/ProjectScene.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/seismic/Dataset.h"

namespace penumbra::cli {

int runNewProject(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(
        QStringLiteral("Creates a project (FILE.penumbra) for a dataset, with horizons read from "
                       "ASCII files (as written by "
                       "'penumbra track' or 'penumbra synth'). The project then opens with "
                       "'penumbra FILE.penumbra'."));
    parser.addHelpOption();
    parser.addOptions({
        {"volume", "Dataset folder or .pvol file.", "DIR"},
        {"horizon", "Horizon ASCII file; repeat for more.", "FILE"},
        horizonZOption(),
        {"out", "The project manifest to write (…/name.penumbra).", "FILE"},
        {"absorption", "Opacity scale of the 3D view (1: as the transfer function says).", "X",
         "1"},
        {"slices",
         "Where the inline, crossline and time slices open: IL,XL,Z (line numbers, Z in the "
         "survey's unit).",
         "IL,XL,Z"},
    });
    processArguments(parser, arguments);
    if (!parser.isSet("volume") || !parser.isSet("out")) {
        printError(
            QStringLiteral("new-project: --volume DIR and --out FILE.penumbra are required"));
        return 1;
    }
    try {
        std::filesystem::path manifest =
            std::filesystem::absolute(parser.value("out").toStdString());
        if (manifest.extension() != kProjectExtension)
            throw Error(manifest.string(), "a project file must end in .penumbra");
        const double absorption = numberOption(parser, "absorption", 0.001, 100);
        const Dataset dataset = openDataset(parser.value("volume").toStdString());
        std::error_code folderError;
        std::filesystem::create_directories(projectFolder(manifest), folderError);
        if (folderError)
            throw Error(projectFolder(manifest).string(),
                        "cannot create the project folder: " + folderError.message());
        // Every writer of a project holds its lock; the "already exists" check is made under it,
        // so that of two runs to the same file exactly one writes it.
        ProjectLock lock;
        if (const auto holder = ProjectLock::acquire(manifest, lock))
            throw Error(manifest.string(), "is open in " + holder->describe());
        if (std::filesystem::exists(manifest))
            throw Error(manifest.string(), "already exists; not overwritten");
        ProjectState state;
        state.name = manifest.stem().string();
        state.survey = dataset.survey;
        state.volumes = {{"seismic", manifestVolumePath(manifest, dataset.volumePath), ""}};
        state.transferFunctions = {defaultTransferFunction(dataset)};
        HorizonTextOptions text;
        text.zAs = horizonZ(parser);
        int n = 0;
        for (const QString& file : parser.values("horizon")) {
            ProjectHorizon h;
            h.horizon = readHorizonText(file.toStdString(), dataset.survey, text);
            h.horizon.colour = horizonPalette(n++);
            state.horizons.push_back(std::move(h));
        }
        const VolumeShape shape = dataset.volume.shape();
        state.view.slices = {static_cast<int>(shape.inlines / 2),
                             static_cast<int>(shape.crosslines / 2),
                             static_cast<int>(shape.samples / 2)};
        if (parser.isSet("slices")) {
            const QStringList parts = parser.value("slices").split(QLatin1Char(','));
            const std::vector<double> v = finiteNumbers(parser.value("slices"), 3);
            if (v.empty()) throw Error("--slices takes IL,XL,Z: three numbers");
            const Survey& s = dataset.survey;
            const long index[3] = {std::lround(s.inlines.indexOf(v[0])),
                                   std::lround(s.crosslines.indexOf(v[1])),
                                   std::lround(s.z.indexOf(v[2]))};
            const long count[3] = {s.inlines.count(), s.crosslines.count(), s.z.count};
            for (int a = 0; a < 3; ++a) {
                if (index[a] < 0 || index[a] >= count[a])
                    throw Error("--slices: " + parts[a].toStdString() + " lies outside the survey");
                state.view.slices[static_cast<std::size_t>(a)] = static_cast<int>(index[a]);
            }
        }
        state.view.camera = fromCamera(framingCamera(volumeView(dataset.volume), 120.0f, 40.0f));
        state.view.activeHorizon = state.horizons.empty() ? -1 : 0;
        state.view.render.absorption = absorption;
        saveProject(manifest, state);
        printLine(QStringLiteral("wrote %1: %2 horizon(s)")
                      .arg(QString::fromStdString(manifest.string()))
                      .arg(state.horizons.size()));
        return 0;
    } catch (const Error& e) {
        printError(QStringLiteral("new-project: %1").arg(QString::fromStdString(e.what())));
        return 1;
    }
}

}  // namespace penumbra::cli
