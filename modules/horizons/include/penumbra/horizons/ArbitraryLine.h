#pragma once

// Arbitrary lines (OpendTect's random lines, Petrel's arbitrary lines): a polyline across the
// survey and the vertical section along it, its traces interpolated bilinearly between the
// survey's (docs/lines.md). Plain data and functions: no Qt.
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "penumbra/core/Progress.h"
#include "penumbra/data/Export.h"
#include "penumbra/survey/Survey.h"
#include "penumbra/volume/Volume.h"

namespace penumbra {

// A node: a map position as survey line numbers (fractional between lines).
struct PENUMBRA_DATA_EXPORT LineNode {
    double inlineNumber = 0.0, crosslineNumber = 0.0;
    bool operator==(const LineNode&) const = default;
};

struct PENUMBRA_DATA_EXPORT ArbitraryLine {
    std::string name;
    std::vector<LineNode> nodes;  // at least 2, each finite
    bool operator==(const ArbitraryLine&) const = default;
};

// One trace of the section: where it lies (0-based fractional inline and crossline indices) and
// how far along the line it is (CRS units: metres or feet, like X/Y).
struct PENUMBRA_DATA_EXPORT LineTrace {
    double il = 0.0, xl = 0.0;
    double distance = 0.0;
};

struct PENUMBRA_DATA_EXPORT LinePath {
    std::vector<LineTrace> traces;
    std::vector<int> nodeTraces;  // the trace at each node (repeated nodes share one)
    double length = 0.0;          // CRS units
};

// At most this many traces along one line (a line 100 times the survey's diagonal at one trace
// a bin is far beyond it).
inline constexpr int kMaxLineTraces = 200000;

// Throws penumbra::Error("<what>: <problem>") unless the line has at least 2 nodes, all finite
// and within ±10^9 (line numbers are 32-bit), and not all at one place.
PENUMBRA_DATA_EXPORT void checkLine(const ArbitraryLine& line, const std::string& what);

// The section's traces: each segment divided evenly into one step per inline or crossline it
// crosses, whichever is more, every node a trace of its own (repeated nodes are one trace). Throws
// penumbra::Error for a line checkLine refuses or one of over kMaxLineTraces traces.
PENUMBRA_DATA_EXPORT LinePath linePath(const Survey& survey, const ArbitraryLine& line);

// The section along `path`: width = its traces, height = the volume's samples (amplitudes, uint8
// codes mapped back). Each trace is the bilinear mix of the four survey traces around it; where it
// lies on a survey trace, that trace exactly. No data (NaN) where it lies outside the survey's
// traces or a trace with a weight has no data there.
PENUMBRA_DATA_EXPORT Slice2D lineSection(const Volume& volume, const LinePath& path);
// The same from any source of the survey's traces (a streamed survey's store): readTrace(il, xl,
// out) fills one trace's `shape.samples` amplitudes, and may throw. `progress` sees the fraction
// of the section's traces done; once it returns false the section stops (penumbra::Cancelled).
using TraceReader = std::function<void(int64_t il, int64_t xl, float* out)>;
PENUMBRA_DATA_EXPORT Slice2D lineSection(const VolumeShape& shape, const LinePath& path,
                                         const TraceReader& readTrace,
                                         const ProgressCallback& progress = {});

// Z of a horizon grid (cells per inline × crossline index, NaN undefined) along the path, bilinear
// like the traces; NaN where a cell with a weight is undefined or the trace lies outside.
PENUMBRA_DATA_EXPORT std::vector<double> gridAlongLine(const std::vector<float>& cells,
                                                       int64_t inlines, int64_t crosslines,
                                                       const LinePath& path);

// ASCII exchange: one node per row, two numbers (whitespace or comma between), rows starting with
// '#' and blank rows ignored.
enum class LineColumns { InlineCrossline, XY };
PENUMBRA_DATA_EXPORT const char* toString(LineColumns columns);  // "il-xl", "x-y"

// The nodes typed or pasted as such rows; errors name `what` (the file, or the dialog) and the row.
PENUMBRA_DATA_EXPORT ArbitraryLine parseLineText(const std::string& text, const std::string& what,
                                                 const Survey& survey, LineColumns columns,
                                                 const std::string& name);
// Throws penumbra::Error naming the file and the row for anything else (a word, NaN, one number),
// a file that is not a regular one, or fewer than 2 nodes. The line's name: `name`, or the file's
// stem.
PENUMBRA_DATA_EXPORT ArbitraryLine readLineText(const std::filesystem::path& path,
                                                const Survey& survey, LineColumns columns,
                                                const std::string& name = {});
// Written atomically: the old file stays whole when the disk is full.
PENUMBRA_DATA_EXPORT void writeLineText(const std::filesystem::path& path,
                                        const ArbitraryLine& line, const Survey& survey,
                                        LineColumns columns);

}  // namespace penumbra
