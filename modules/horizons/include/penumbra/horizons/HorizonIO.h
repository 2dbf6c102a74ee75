#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/horizons/Horizon.h"
#include "penumbra/survey/Survey.h"

namespace penumbra {

enum class HorizonColumn { Inline, Crossline, X, Y, Z };
PENUMBRA_DATA_EXPORT const char* toString(HorizonColumn column);  // "IL", "XL", "X", "Y", "Z"

// Z of an ASCII file: in the survey's unit (ms or m) or as sample indices of the volume.
enum class HorizonZ { SurveyUnit, Samples };

struct PENUMBRA_DATA_EXPORT HorizonTextOptions {
    std::vector<HorizonColumn> columns{HorizonColumn::Inline, HorizonColumn::Crossline,
                                       HorizonColumn::Z};
    HorizonZ zAs = HorizonZ::SurveyUnit;
    // Written for undefined traces; none: undefined traces are left out.
    std::optional<double> undefinedValue;
    bool header = true;  // "# ..." lines with the name, survey, columns and units
};

// ASCII export: one line per trace, whitespace-separated columns.
PENUMBRA_DATA_EXPORT void writeHorizonText(const std::filesystem::path& path,
                                           const Horizon& horizon, const Survey& survey,
                                           const HorizonTextOptions& options = {});

// ASCII import. Columns come from a "# columns:" header line when the file has one, otherwise
// from options.columns. A point is placed by IL/XL, or by X/Y through the survey transform when
// the file has no IL/XL. Values equal to the undefined value, points outside the survey and points
// off the bin grid (by more than a quarter bin) are skipped and counted.
struct PENUMBRA_DATA_EXPORT HorizonImportReport {
    int64_t points = 0;
    int64_t undefined = 0;
    int64_t outsideSurvey = 0;
    int64_t duplicates = 0;
};
PENUMBRA_DATA_EXPORT Horizon readHorizonText(const std::filesystem::path& path,
                                             const Survey& survey,
                                             const HorizonTextOptions& options = {},
                                             HorizonImportReport* report = nullptr);
// The Z unit a horizon ASCII file states in its "# z:" header line; none for a file without one
// (plain "IL XL Z" lines, as `penumbra track` writes), whose unit the caller must supply.
PENUMBRA_DATA_EXPORT std::optional<HorizonZ> horizonTextZUnit(const std::filesystem::path& path);

// A VTK XML PolyData surface (.vtp, opens in ParaView): a point per defined trace at (X, Y, −Z)
// so that time or depth points down, triangles over defined cells, and point arrays "IL", "XL",
// "Z" (survey unit) and "cell" (HorizonCell).
PENUMBRA_DATA_EXPORT void writeHorizonVtp(const std::filesystem::path& path, const Horizon& horizon,
                                          const Survey& survey);

}  // namespace penumbra
