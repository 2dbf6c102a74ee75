#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "penumbra/core/Progress.h"
#include "penumbra/survey/Survey.h"
#include "penumbra/volume/Statistics.h"
#include "penumbra/volume/Volume.h"

namespace penumbra {

// Every SEG-Y byte goes through segyio 1.8.3; nothing here parses SEG-Y by hand.

enum class SegyEndianness { Big, Little };
enum class SegySorting { Inline, Crossline };

// The sample formats Penumbra reads and writes (SEG-Y binary header, bytes 3225–3226).
enum class SegySampleFormat : int { IbmFloat = 1, Int32 = 2, Int16 = 3, IeeeFloat = 5, Int8 = 8 };

PENUMBRA_DATA_EXPORT const char* toString(SegyEndianness endianness);
PENUMBRA_DATA_EXPORT const char* toString(SegySorting sorting);
PENUMBRA_DATA_EXPORT std::string describe(SegySampleFormat format);
// Throws penumbra::Error for any code not in the list above.
PENUMBRA_DATA_EXPORT SegySampleFormat sampleFormatFromCode(int code, const std::string& path = {});

struct PENUMBRA_DATA_EXPORT SegyReadOptions {
    HeaderBytes headerBytes;                   // where inline, crossline, CDP X/Y, scalar live
    std::optional<SegyEndianness> endianness;  // none: detect from the binary header
    bool fillMissingTraces = false;            // irregular geometry: fill empty bins with zeros
};

// What a scan of a SEG-Y file finds: headers, geometry and (optionally) the amplitude range.
struct PENUMBRA_DATA_EXPORT SegyInfo {
    std::string path;
    std::string textHeader;  // 40 lines of 80 characters, as ASCII
    bool textHeaderEbcdic = true;
    std::vector<std::pair<std::string, int>> binaryHeader;  // standard fields that are set
    SegySampleFormat format = SegySampleFormat::IbmFloat;
    SegyEndianness endianness = SegyEndianness::Big;
    int samples = 0;
    int sampleIntervalUs = 0;
    double firstSampleMs = 0.0;  // delay recording time of the first trace
    int traceCount = 0;
    SegySorting sorting = SegySorting::Inline;
    bool inlinesDecreasing = false;  // line numbers decrease in file order
    bool crosslinesDecreasing = false;
    int missingTraces = 0;  // bins of the IL/XL grid without a trace
    // False when the CDP X/Y cannot georeference the survey: all zero, all the same point, or all
    // on one line. The survey then has line-number geometry (X = crossline, Y = inline).
    bool hasCoordinates = true;
    std::string coordinateProblem;  // why not, for the user
    AffineFit fit;                  // least squares over every trace's CDP X/Y
    Survey survey;                  // geometry ready for import (lines increasing)
    std::optional<std::pair<float, float>> amplitudeRange;  // min, max (when samples were read)
};

// The file's textual and binary headers alone, which a file whose traces are damaged or
// truncated still shows: what an import dialog displays before (and whatever) the scan finds.
// Throws penumbra::Error naming the file when it is not a regular file or too small for them.
struct PENUMBRA_DATA_EXPORT SegyHeaders {
    std::string textHeader;
    bool textHeaderEbcdic = true;
    std::vector<std::pair<std::string, int>> binaryHeader;  // standard fields that are set
    SegyEndianness endianness = SegyEndianness::Big;  // the byte order its format code reads in
};
PENUMBRA_DATA_EXPORT SegyHeaders readSegyHeaders(const std::filesystem::path& path);

// Whether the file's traces can be read at all, whatever header bytes hold the geometry: a
// supported sample format, a sample count, and a size of the headers plus whole traces. Throws
// penumbra::Error naming the file and the problem (truncated, not SEG-Y, ...). Reads the binary
// header only.
PENUMBRA_DATA_EXPORT void checkSegyTraces(const std::filesystem::path& path,
                                          std::optional<SegyEndianness> endianness = std::nullopt);

// Reads the headers of every trace and works out the geometry. Throws penumbra::Error with the
// path and the problem for anything Penumbra cannot import (prestack, 2D, irregular without
// fillMissingTraces, bad format code, truncated file, ...). With readAmplitudes, also reads every
// sample for the amplitude range.
PENUMBRA_DATA_EXPORT SegyInfo scanSegy(const std::filesystem::path& path,
                                       const SegyReadOptions& options = {},
                                       bool readAmplitudes = false,
                                       const ProgressCallback& progress = {});

// Reads all traces into a float32 volume in survey order (inline, crossline, sample; lines
// increasing), using a scan's geometry.
PENUMBRA_DATA_EXPORT Volume readSegyVolume(const SegyInfo& info,
                                           const SegyReadOptions& options = {},
                                           const ProgressCallback& progress = {});

struct PENUMBRA_DATA_EXPORT SegyWriteOptions {
    SegySampleFormat format = SegySampleFormat::IeeeFloat;
    SegyEndianness endianness = SegyEndianness::Big;
    SegySorting sorting = SegySorting::Inline;
    bool decreasingInlines = false;  // write inline numbers from last to first
    bool decreasingCrosslines = false;
    HeaderBytes headerBytes;
    int coordinateScalar = -100;  // CDP X/Y stored in centimetres
    // Integer formats store round(amplitude · gain). 0 picks the gain that maps the largest
    // |amplitude| to 90 % of the format's range; the gain used is returned by writeSegy.
    double integerGain = 0.0;
    std::string textHeader;  // ASCII; written as EBCDIC. Empty: a Penumbra header.
};

// Writes a post-stack 3D SEG-Y of the volume's amplitudes with the survey's geometry.
// Returns the integer gain used (1 for float formats).
PENUMBRA_DATA_EXPORT double writeSegy(const std::filesystem::path& path, const Volume& volume,
                                      const Survey& survey, const SegyWriteOptions& options = {},
                                      const ProgressCallback& progress = {});

// The same from a source of traces, which never needs the cube in memory: `traces(il, xl, out)`
// fills out[0..samples) with the trace at 0-based (il, xl). An integer format without a gain
// asks for every trace twice (a first pass finds the largest |amplitude|).
using SegyTraceSource = std::function<void(int64_t il, int64_t xl, float* out)>;
PENUMBRA_DATA_EXPORT double writeSegy(const std::filesystem::path& path, const VolumeShape& shape,
                                      const SegyTraceSource& traces, const Survey& survey,
                                      const SegyWriteOptions& options = {},
                                      const ProgressCallback& progress = {});

}  // namespace penumbra
