#include <QCommandLineParser>
#include <QFileInfo>

#include <cmath>

#include "Cli.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/HorizonIO.h"
#include "penumbra/horizons/MapGrid.h"
#include "penumbra/seismic/Dataset.h"

namespace penumbra::cli {
namespace {

MapGridFormat gridFormat(const QCommandLineParser& parser, const QString& file) {
    if (parser.isSet("format")) {
        const QString f = parser.value("format");
        if (f == "zmap") return MapGridFormat::ZmapPlus;
        if (f == "cps3") return MapGridFormat::Cps3;
        throw Error("--format must be zmap or cps3, not '" + f.toStdString() + "'");
    }
    if (const auto f = mapGridFormatOf(file.toStdString())) return *f;
    throw Error(file.toStdString() +
                ": give --format zmap or cps3 (the name ends in none of .zmap, .zmp, .dat, .cps, "
                ".cps3, .grd)");
}

}  // namespace

int runGrid(const QStringList& arguments) {
    QCommandLineParser parser;
    parser.setApplicationDescription(QStringLiteral(
        "Exchanges horizon maps with other interpretation systems as ZMAP+ or CPS-3 ASCII grids "
        "(unrotated, in the survey's X/Y; docs/horizons.md). With --horizon, writes the horizon "
        "as a grid; with --horizon and --base, the isochron (base − horizon, thickness in the "
        "survey's Z unit); with --grid, reads a grid back onto the survey's traces and writes it "
        "as a horizon file (IL XL Z, Z in the survey's unit)."));
    parser.addHelpOption();
    parser.addOptions({
        {"volume", "The dataset whose survey places the traces.", "D"},
        {"horizon", "A horizon file (IL XL Z) to write as a grid.", "FILE"},
        {"base", "With --horizon: the deeper horizon of an isochron.", "FILE"},
        {"grid", "A grid to read onto the survey's traces.", "FILE"},
        horizonZOption(),
        {"format", "zmap or cps3 (default: from the grid file's name).", "format"},
        {"spacing", "Grid node spacing in CRS units (0: the smaller bin size).", "S", "0"},
        {"out", "The grid (with --horizon) or horizon file (with --grid) to write.", "FILE"},
    });
    processArguments(parser, arguments);
    try {
        if (!parser.isSet("volume")) throw Error("--volume D is required");
        if (!parser.isSet("out")) throw Error("--out FILE is required");
        if (parser.isSet("horizon") == parser.isSet("grid"))
            throw Error("give either --horizon (to write a grid) or --grid (to read one)");
        if (parser.isSet("base") && !parser.isSet("horizon"))
            throw Error("--base needs --horizon (the isochron's top)");
        const double spacing = numberOption(parser, "spacing", 0, 1e7);
        HorizonTextOptions text;
        text.zAs = horizonZ(parser);
        const Dataset dataset =
            openDataset(parser.value("volume").toStdString(), StoreAccess::Streamed);
        const Survey& survey = dataset.survey;
        const QString out = parser.value("out");
        if (parser.isSet("horizon")) {
            const MapGridFormat format = gridFormat(parser, out);
            Horizon top = readHorizonText(parser.value("horizon").toStdString(), survey, text);
            std::string name = top.name;
            if (parser.isSet("base")) {
                const Horizon base =
                    readHorizonText(parser.value("base").toStdString(), survey, text);
                top.grid = isochronGrid(top.grid, base.grid);
                name = "isochron " + base.name + " - " + top.name;
            }
            const MapGrid grid = mapGridFromHorizon(top.grid, survey, name, spacing);
            writeMapGrid(out.toStdString(), grid, format);
            int64_t defined = 0;
            for (double z : grid.z) defined += std::isfinite(z);
            printLine(QStringLiteral("wrote %1 (%2, %3 × %4 nodes %5 apart, %6 defined)")
                          .arg(out, QString::fromUtf8(toString(format)))
                          .arg(grid.columns)
                          .arg(grid.rows)
                          .arg(grid.dx())
                          .arg(defined));
        } else {
            const QString file = parser.value("grid");
            const MapGrid grid = readMapGrid(file.toStdString(), gridFormat(parser, file));
            Horizon h = makeHorizon(survey, grid.name.empty()
                                                ? QFileInfo(file).completeBaseName().toStdString()
                                                : grid.name);
            h.grid = horizonFromMapGrid(grid, survey);
            HorizonTextOptions written;
            written.zAs = HorizonZ::SurveyUnit;
            writeHorizonText(out.toStdString(), h, survey, written);
            printLine(QStringLiteral("wrote %1 (%2 of %3 traces defined)")
                          .arg(out)
                          .arg(h.grid.definedCount())
                          .arg(h.grid.size()));
        }
        return 0;
    } catch (const std::exception& e) {
        printError(QStringLiteral("grid: %1").arg(QString::fromLocal8Bit(e.what())));
        return 1;
    }
}

}  // namespace penumbra::cli
