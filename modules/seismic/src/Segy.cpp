#include "penumbra/seismic/Segy.h"

#include <segyio/segy.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numeric>
#include <sstream>

#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"

namespace penumbra {
namespace {

constexpr int kTextHeaderBytes = SEGY_TEXT_HEADER_SIZE;
constexpr int kHeadersBytes = SEGY_TEXT_HEADER_SIZE + SEGY_BINARY_HEADER_SIZE;

std::string segyErrorText(int code) {
    switch (code) {
        case SEGY_OK:
            return "no error";
        case SEGY_FOPEN_ERROR:
            return "cannot open file";
        case SEGY_FSEEK_ERROR:
            return "seek failed (file truncated?)";
        case SEGY_FREAD_ERROR:
            return "read failed (file truncated?)";
        case SEGY_FWRITE_ERROR:
            return "write failed (disk full?)";
        case SEGY_INVALID_FIELD:
            return "invalid header field";
        case SEGY_INVALID_SORTING:
            return "invalid sorting";
        case SEGY_MISSING_LINE_INDEX:
            return "missing line index";
        case SEGY_INVALID_OFFSETS:
            return "invalid offsets";
        case SEGY_TRACE_SIZE_MISMATCH:
            return "file size does not match the trace size";
        case SEGY_INVALID_ARGS:
            return "invalid arguments";
        case SEGY_MMAP_ERROR:
            return "memory mapping failed";
        case SEGY_MMAP_INVALID:
            return "memory mapping unavailable";
        case SEGY_READONLY:
            return "file is read-only";
        case SEGY_NOTFOUND:
            return "not found";
        default:
            return "segyio error " + std::to_string(code);
    }
}

// Owns a segyio handle.
class SegyHandle {
  public:
    // Messages name `shownAs` when given (the target of a file written aside first).
    SegyHandle(const std::filesystem::path& path, const char* mode,
               const std::filesystem::path& shownAs = {})
        : path_((shownAs.empty() ? path : shownAs).string()) {
        fp_ = segy_open(path.c_str(), mode);
        if (!fp_) {
            std::error_code ec;
            if (mode[0] == 'r' && !std::filesystem::exists(path, ec))
                throw Error(path_, "file not found");
            throw Error(path_,
                        std::string("cannot open for ") + (mode[0] == 'r' ? "reading" : "writing"));
        }
    }
    ~SegyHandle() {
        if (fp_) segy_close(fp_);
    }
    SegyHandle(const SegyHandle&) = delete;
    SegyHandle& operator=(const SegyHandle&) = delete;

    segy_file* get() const { return fp_; }
    const std::string& path() const { return path_; }
    void check(int code, const std::string& what) const {
        if (code != SEGY_OK) throw Error(path_, what + ": " + segyErrorText(code));
    }
    void close() {
        if (!fp_) return;
        const int rc = segy_close(fp_);
        fp_ = nullptr;
        check(rc, "closing");
    }

  private:
    std::string path_;
    segy_file* fp_ = nullptr;
};

bool isSupportedFormat(int code) {
    return code == 1 || code == 2 || code == 3 || code == 5 || code == 8;
}

int bytesPerSample(SegySampleFormat format) {
    switch (format) {
        case SegySampleFormat::Int16:
            return 2;
        case SegySampleFormat::Int8:
            return 1;
        default:
            return 4;
    }
}

struct BinaryFieldName {
    int field;
    const char* name;
};

constexpr BinaryFieldName kBinaryFields[] = {
    {SEGY_BIN_JOB_ID, "job_id"},
    {SEGY_BIN_LINE_NUMBER, "line_number"},
    {SEGY_BIN_REEL_NUMBER, "reel_number"},
    {SEGY_BIN_TRACES, "traces_per_ensemble"},
    {SEGY_BIN_AUX_TRACES, "aux_traces_per_ensemble"},
    {SEGY_BIN_INTERVAL, "sample_interval_us"},
    {SEGY_BIN_INTERVAL_ORIG, "sample_interval_original_us"},
    {SEGY_BIN_SAMPLES, "samples_per_trace"},
    {SEGY_BIN_SAMPLES_ORIG, "samples_per_trace_original"},
    {SEGY_BIN_FORMAT, "format"},
    {SEGY_BIN_ENSEMBLE_FOLD, "ensemble_fold"},
    {SEGY_BIN_SORTING_CODE, "sorting_code"},
    {SEGY_BIN_VERTICAL_SUM, "vertical_sum"},
    {SEGY_BIN_MEASUREMENT_SYSTEM, "measurement_system"},
    {SEGY_BIN_IMPULSE_POLARITY, "impulse_polarity"},
    {SEGY_BIN_SEGY_REVISION, "segy_revision"},
    {SEGY_BIN_TRACE_FLAG, "fixed_length_traces"},
    {SEGY_BIN_EXT_HEADERS, "extended_text_headers"},
};

// Reads the 3200 raw bytes of the textual header to tell ASCII from EBCDIC; segyio converts the
// EBCDIC case. ('C' is 0x43 in ASCII and 0xC3 in EBCDIC.)
std::pair<std::string, bool> readTextHeader(const SegyHandle& segy,
                                            const std::filesystem::path& path) {
    std::string raw(kTextHeaderBytes, '\0');
    {
        std::ifstream in(path, std::ios::binary);
        in.read(raw.data(), kTextHeaderBytes);
    }
    int asciiPrintable = 0, ebcdicLetters = 0;
    for (unsigned char c : raw) {
        if (c >= 0x20 && c < 0x7f) ++asciiPrintable;
        if (c == 0x40 || (c >= 0xc1 && c <= 0xe9) || (c >= 0xf0 && c <= 0xf9)) ++ebcdicLetters;
    }
    const bool ebcdic = ebcdicLetters > asciiPrintable;
    std::string text;
    if (ebcdic) {
        std::vector<char> converted(static_cast<std::size_t>(segy_textheader_size()) + 1, '\0');
        segy.check(segy_read_textheader(segy.get(), converted.data()),
                   "reading the textual header");
        text.assign(converted.data(),
                    std::min<std::size_t>(std::strlen(converted.data()), kTextHeaderBytes));
    } else {
        text = raw;
    }
    for (char& c : text)
        if (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) c = ' ';
    std::string lines;
    for (std::size_t i = 0; i < text.size(); i += 80) lines += text.substr(i, 80) + "\n";
    return {lines, ebcdic};
}

double applyScalar(int32_t value, int scalar) {
    // SEG-Y rule: a negative scalar divides, a positive one multiplies, 0 means 1.
    if (scalar < 0) return value / static_cast<double>(-scalar);
    if (scalar > 0) return value * static_cast<double>(scalar);
    return value;
}

int headerField(const SegyHandle& segy, const char* header, int byte, const char* what) {
    int value = 0;
    const int rc = segy_get_field(header, byte, &value);
    if (rc != SEGY_OK)
        throw Error(segy.path(), std::string("trace-header byte ") + std::to_string(byte) + " (" +
                                     what + ") is not the start of a standard trace-header field");
    return value;
}

// segyio opens with fopen, which blocks forever on a FIFO: anything but a regular file is refused
// before it gets there.
const std::filesystem::path& regularFile(const std::filesystem::path& path) {
    requireRegularFile(path);
    return path;
}

// SEG-Y's sample counts are unsigned 16-bit fields; segyio 1.8.3 returns them sign-extended.
int unsignedSampleCount(int value) {
    return value < 0 ? value & 0xFFFF : value;
}

// Rev 2's extended sample count (binary header bytes 3269–3272, unsigned 32-bit), which
// overrides bytes 3221–3222 when non-zero. segyio 1.8.3 has no field for it and leaves those
// bytes in the file's byte order, so they are decoded here from segyio's header buffer.
int64_t extendedSampleCount(const char* binary, SegyEndianness endianness) {
    constexpr int kOffset = 3269 - SEGY_TEXT_HEADER_SIZE - 1;
    const auto* b = reinterpret_cast<const unsigned char*>(binary + kOffset);
    return endianness == SegyEndianness::Big
               ? (int64_t(b[0]) << 24) | (b[1] << 16) | (b[2] << 8) | b[3]
               : (int64_t(b[3]) << 24) | (b[2] << 16) | (b[1] << 8) | b[0];
}

struct TraceHeaderValues {
    int il, xl;
    int32_t x, y;
    int scalar;
};

// The layout facts a scan establishes and a read reuses.
struct Layout {
    SegySampleFormat format;
    SegyEndianness endianness;
    int samples;
    long trace0;
    int traceBytes;
    int traces;
};

// Files up to this size are memory-mapped for reading (SegyReader::enableMappingIfSmall): 1.5 GiB
// keeps a streaming import of a mapped file within 2 GB of resident memory.
constexpr std::uintmax_t kMappedSegyBytes = std::uintmax_t(3) << 29;

class SegyReader {
  public:
    SegyReader(const std::filesystem::path& path, std::optional<SegyEndianness> endianness)
        : path_(path), segy_(regularFile(path), "rb") {
        std::error_code ec;
        const auto size = std::filesystem::file_size(path, ec);
        if (ec) throw Error(path.string(), "cannot read the file size: " + ec.message());
        fileBytes_ = size;
        if (size < static_cast<std::uintmax_t>(kHeadersBytes))
            throw Error(path.string(),
                        "too small to be SEG-Y: " + std::to_string(size) +
                            " bytes, the textual and binary headers alone take 3600");
        detectLayout(endianness);
    }

    const Layout& layout() const { return layout_; }
    const SegyHandle& handle() const { return segy_; }
    const char* binaryHeader() const { return binary_.data(); }

    TraceHeaderValues traceHeader(int trace, const HeaderBytes& bytes) {
        char header[SEGY_TRACE_HEADER_SIZE];
        segy_.check(
            segy_traceheader(segy_.get(), trace, header, layout_.trace0, layout_.traceBytes),
            "reading trace header " + std::to_string(trace));
        TraceHeaderValues v{};
        v.il = headerField(segy_, header, bytes.inlineNumber, "inline");
        v.xl = headerField(segy_, header, bytes.crosslineNumber, "crossline");
        v.x = headerField(segy_, header, bytes.cdpX, "CDP X");
        v.y = headerField(segy_, header, bytes.cdpY, "CDP Y");
        v.scalar = headerField(segy_, header, bytes.coordinateScalar, "coordinate scalar");
        return v;
    }

    int traceField(int trace, int byte) {
        char header[SEGY_TRACE_HEADER_SIZE];
        segy_.check(
            segy_traceheader(segy_.get(), trace, header, layout_.trace0, layout_.traceBytes),
            "reading trace header " + std::to_string(trace));
        int value = 0;
        segy_get_field(header, byte, &value);
        return value;
    }

    // Reads one trace as float amplitudes.
    void readTrace(int trace, float* out) {
        buffer_.resize(static_cast<std::size_t>(layout_.traceBytes));
        segy_.check(
            segy_readtrace(segy_.get(), trace, buffer_.data(), layout_.trace0, layout_.traceBytes),
            "reading trace " + std::to_string(trace));
        const int code = static_cast<int>(layout_.format);
        segy_.check(segy_to_native(code, layout_.samples, buffer_.data()), "converting samples");
        const int n = layout_.samples;
        // segy_to_native turns IBM into native floats; IEEE and the integers come back
        // byte-swapped to native order but still in their own type.
        switch (layout_.format) {
            case SegySampleFormat::IbmFloat:
            case SegySampleFormat::IeeeFloat:
                std::memcpy(out, buffer_.data(), sizeof(float) * n);
                break;
            case SegySampleFormat::Int32: {
                const auto* s = reinterpret_cast<const int32_t*>(buffer_.data());
                for (int i = 0; i < n; ++i) out[i] = static_cast<float>(s[i]);
                break;
            }
            case SegySampleFormat::Int16: {
                const auto* s = reinterpret_cast<const int16_t*>(buffer_.data());
                for (int i = 0; i < n; ++i) out[i] = static_cast<float>(s[i]);
                break;
            }
            case SegySampleFormat::Int8: {
                const auto* s = reinterpret_cast<const int8_t*>(buffer_.data());
                for (int i = 0; i < n; ++i) out[i] = static_cast<float>(s[i]);
                break;
            }
        }
    }

    void enableMapping() { mapped_ = segy_mmap(segy_.get()) == SEGY_OK; }
    // Maps only a file of at most kMappedSegyBytes: the pages of a mapped file count as the
    // process's resident memory until it is unmapped, so a mapped 40 GB file makes a scan or a
    // streaming import 40 GB "resident". A larger file is read through stdio, which halves the
    // header scan's speed from the page cache (1M traces: 5.5 s mapped, 10.7 s not) but keeps
    // the import's memory bounded.
    void enableMappingIfSmall() {
        if (fileBytes_ <= kMappedSegyBytes) enableMapping();
    }

  private:
    void detectLayout(std::optional<SegyEndianness> requested) {
        const std::string path = path_.string();
        char big[SEGY_BINARY_HEADER_SIZE], little[SEGY_BINARY_HEADER_SIZE];
        segy_.check(segy_binheader(segy_.get(), big), "reading the binary header");
        segy_.check(segy_set_format(segy_.get(), SEGY_LSB), "setting byte order");
        segy_.check(segy_binheader(segy_.get(), little), "reading the binary header");
        const int bigFormat = segy_format(big), littleFormat = segy_format(little);
        SegyEndianness endianness;
        if (requested)
            endianness = *requested;
        else if (isSupportedFormat(bigFormat) || !isSupportedFormat(littleFormat))
            endianness = SegyEndianness::Big;
        else
            endianness = SegyEndianness::Little;
        const char* binary = endianness == SegyEndianness::Big ? big : little;
        std::memcpy(binary_.data(), binary, SEGY_BINARY_HEADER_SIZE);
        const int formatCode = segy_format(binary);
        layout_.format = sampleFormatFromCode(formatCode, path);
        layout_.endianness = endianness;
        const int lsbFlag = endianness == SegyEndianness::Little
                                ? SEGY_LSB
                                : SEGY_MSB;  // MSB must be explicit: it clears an earlier LSB
        segy_.check(segy_set_format(segy_.get(), formatCode | lsbFlag),
                    "setting the sample format");

        layout_.trace0 = segy_trace0(binary);
        if (layout_.trace0 < kHeadersBytes ||
            static_cast<std::uintmax_t>(layout_.trace0) > fileBytes_)
            throw Error(path,
                        "the binary header announces " +
                            std::to_string((layout_.trace0 - kHeadersBytes) / kTextHeaderBytes) +
                            " extended textual headers, more than the file holds");
        if (static_cast<std::uintmax_t>(layout_.trace0) == fileBytes_)
            throw Error(path, "no traces after the headers (the file is truncated)");
        int64_t samples = unsignedSampleCount(segy_samples(binary));
        int revision = 0;
        segy_get_bfield(binary, SEGY_BIN_SEGY_REVISION, &revision);
        if ((revision & 0xFFFF) >> 8 >= 2) {
            const int64_t extended = extendedSampleCount(binary, endianness);
            if (extended > 0) samples = extended;
        }
        if (samples <= 0) {
            // Fall back on the first trace header's sample count (bytes 115–116).
            char header[SEGY_TRACE_HEADER_SIZE];
            int fromTrace = 0;
            if (fileBytes_ >=
                    static_cast<std::uintmax_t>(layout_.trace0 + SEGY_TRACE_HEADER_SIZE) &&
                segy_traceheader(segy_.get(), 0, header, layout_.trace0, 0) == SEGY_OK)
                segy_get_field(header, SEGY_TR_SAMPLE_COUNT, &fromTrace);
            samples = unsignedSampleCount(fromTrace);
        }
        if (samples <= 0)
            throw Error(path,
                        "zero samples per trace in the binary header (bytes 3221–3222, and "
                        "3269–3272 in rev 2) and the first trace header");
        const int sampleBytes = bytesPerSample(layout_.format);
        // segyio sizes traces in int; a count beyond that is a damaged header, not a trace.
        if (samples > (std::numeric_limits<int>::max() - SEGY_TRACE_HEADER_SIZE) / sampleBytes)
            throw Error(path, std::to_string(samples) +
                                  " samples per trace in the binary header: more than any "
                                  "file can hold (damaged header?)");
        layout_.samples = static_cast<int>(samples);
        layout_.traceBytes = segy_trsize(formatCode, layout_.samples);
        const auto perTrace =
            static_cast<std::uintmax_t>(layout_.traceBytes) + SEGY_TRACE_HEADER_SIZE;
        const auto traceArea = fileBytes_ - static_cast<std::uintmax_t>(layout_.trace0);
        if (perTrace > traceArea)
            throw Error(path, std::to_string(layout_.samples) + " samples per trace in " +
                                  describe(layout_.format) + " need " + std::to_string(perTrace) +
                                  " bytes per trace, more than the file holds: " +
                                  "wrong sample count or format, or the file is truncated");
        if (traceArea % perTrace != 0)
            throw Error(
                path, "file size " + std::to_string(fileBytes_) +
                          " is not the headers plus a whole number of " + std::to_string(perTrace) +
                          "-byte traces (" + std::to_string(layout_.samples) + " samples of " +
                          describe(layout_.format) +
                          "): the file is truncated, or its sample count or format is wrong");
        // segyio asserts (and aborts) on a count beyond int: refuse it here first.
        if (traceArea / perTrace > static_cast<std::uintmax_t>(std::numeric_limits<int>::max()))
            throw Error(path, "the file size (" + std::to_string(fileBytes_) + " bytes) means " +
                                  std::to_string(traceArea / perTrace) +
                                  " traces, more than the 2147483647 Penumbra and segyio read: "
                                  "a damaged sample count, or a file too large to import");
        int traces = 0;
        segy_.check(segy_traces(segy_.get(), &traces, layout_.trace0, layout_.traceBytes),
                    "counting traces");
        layout_.traces = traces;
    }

    std::filesystem::path path_;
    SegyHandle segy_;
    std::uintmax_t fileBytes_ = 0;
    std::array<char, SEGY_BINARY_HEADER_SIZE> binary_{};
    Layout layout_{};
    std::vector<char> buffer_;
    bool mapped_ = false;
};

// Why fitted CDP X/Y cannot georeference the survey, or "" when they can: all on one line (an
// affine map of rank 1, which nothing can invert), or too far from any regular grid.
std::string degenerateCoordinates(const AffineFit& fit, int64_t inlineStep, int64_t crosslineStep) {
    const AffineTransform& t = fit.transform;
    // |det| = |u||v|·sin(angle between the inline and crossline directions): below 0.06° apart,
    // the grid has collapsed onto a line.
    const double u = std::hypot(t.xPerInline, t.yPerInline);
    const double v = std::hypot(t.xPerCrossline, t.yPerCrossline);
    if (!(std::abs(t.determinant()) > 1e-3 * u * v))
        return "the CDP X/Y of all traces lie on one line";
    // Traces farther from the fitted grid than half a bin, on average, have no place on it: the
    // coordinates are not the bins' (random, swapped, or in other header bytes).
    const double bin =
        std::min(u * double(std::abs(inlineStep)), v * double(std::abs(crosslineStep)));
    if (!(fit.rmsResidual <= 0.5 * bin)) {
        std::ostringstream text;
        text.precision(3);
        text << "the CDP X/Y do not fit a regular grid: their RMS misfit of " << fit.rmsResidual
             << " is more than half the fitted bin of " << bin;
        return text.str();
    }
    return {};
}

}  // namespace

const char* toString(SegyEndianness e) {
    return e == SegyEndianness::Big ? "big" : "little";
}
const char* toString(SegySorting s) {
    return s == SegySorting::Inline ? "inline" : "crossline";
}

std::string describe(SegySampleFormat format) {
    switch (format) {
        case SegySampleFormat::IbmFloat:
            return "format 1 (4-byte IBM float)";
        case SegySampleFormat::Int32:
            return "format 2 (4-byte integer)";
        case SegySampleFormat::Int16:
            return "format 3 (2-byte integer)";
        case SegySampleFormat::IeeeFloat:
            return "format 5 (4-byte IEEE float)";
        case SegySampleFormat::Int8:
            return "format 8 (1-byte integer)";
    }
    return "unknown format";
}

SegySampleFormat sampleFormatFromCode(int code, const std::string& path) {
    if (isSupportedFormat(code)) return static_cast<SegySampleFormat>(code);
    std::string known;
    switch (code) {
        case 4:
            known = " (4-byte fixed point with gain)";
            break;
        case 6:
            known = " (8-byte IEEE float)";
            break;
        case 9:
            known = " (8-byte integer)";
            break;
        case 10:
        case 11:
        case 12:
        case 15:
        case 16:
            known = " (unsigned integer)";
            break;
        default:
            break;
    }
    throw Error(
        path,
        "unsupported sample format code " + std::to_string(code) + known +
            " in the binary header (bytes 3225–3226); Penumbra reads 1 (IBM float), 2 (int32), "
            "3 (int16), 5 (IEEE float) and 8 (int8), big- or little-endian");
}

SegyHeaders readSegyHeaders(const std::filesystem::path& path) {
    SegyHandle segy(regularFile(path), "rb");
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) throw Error(path.string(), "cannot read the file size: " + ec.message());
    if (size < static_cast<std::uintmax_t>(kHeadersBytes))
        throw Error(path.string(), "too small to be SEG-Y: " + std::to_string(size) +
                                       " bytes, the textual and binary headers alone take 3600");
    SegyHeaders h;
    std::tie(h.textHeader, h.textHeaderEbcdic) = readTextHeader(segy, path);
    char big[SEGY_BINARY_HEADER_SIZE], little[SEGY_BINARY_HEADER_SIZE];
    segy.check(segy_binheader(segy.get(), big), "reading the binary header");
    segy.check(segy_set_format(segy.get(), SEGY_LSB), "setting byte order");
    segy.check(segy_binheader(segy.get(), little), "reading the binary header");
    const bool littleEndian =
        !isSupportedFormat(segy_format(big)) && isSupportedFormat(segy_format(little));
    h.endianness = littleEndian ? SegyEndianness::Little : SegyEndianness::Big;
    const char* binary = littleEndian ? little : big;
    for (const auto& f : kBinaryFields) {
        int value = 0;
        if (segy_get_bfield(binary, f.field, &value) == SEGY_OK && value != 0)
            h.binaryHeader.emplace_back(f.name, value);
    }
    return h;
}

void checkSegyTraces(const std::filesystem::path& path, std::optional<SegyEndianness> endianness) {
    SegyReader reader(path, endianness);  // its constructor checks the trace layout
}

SegyInfo scanSegy(const std::filesystem::path& path, const SegyReadOptions& options,
                  bool readAmplitudes, const ProgressCallback& progress) {
    SegyReader reader(path, options.endianness);
    reader.enableMappingIfSmall();
    const Layout& layout = reader.layout();
    const std::string name = path.string();
    SegyInfo info;
    info.path = name;
    info.format = layout.format;
    info.endianness = layout.endianness;
    info.samples = layout.samples;
    info.traceCount = layout.traces;
    std::tie(info.textHeader, info.textHeaderEbcdic) = readTextHeader(reader.handle(), path);
    for (const auto& f : kBinaryFields) {
        int value = 0;
        if (segy_get_bfield(reader.binaryHeader(), f.field, &value) == SEGY_OK && value != 0)
            info.binaryHeader.emplace_back(f.name, value);
    }
    float interval = 0.0f;
    segy_sample_interval(reader.handle().get(), 0.0f, &interval);
    if (!(interval > 0.0f))
        throw Error(name,
                    "zero sample interval in the binary header (bytes 3217–3218) and the first "
                    "trace header");
    info.sampleIntervalUs = static_cast<int>(std::lround(interval));
    info.firstSampleMs = reader.traceField(0, SEGY_TR_DELAY_REC_TIME);

    // Two passes over the trace headers, none of them kept: memory in proportion to the grid's
    // bins (one bit each), not to the traces (a survey of 10⁸ traces). The first finds the line
    // ranges and steps and the coordinate fit's sums; the second, which bin each trace fills and
    // how far each lies from the fitted grid.
    const double headerShare = readAmplitudes ? 0.3 : 1.0;
    struct LineNumbers {
        int first = 0, lo = 0, hi = 0;
        int64_t step = 0;  // greatest common divisor of the differences to the first
        void add(int v, bool isFirst) {
            if (isFirst) first = lo = hi = v;
            lo = std::min(lo, v), hi = std::max(hi, v);
            step = std::gcd(step, std::abs(int64_t(v) - int64_t(first)));
        }
    } inlineNumbers, crosslineNumbers;
    TraceHeaderValues firstHeader{}, secondHeader{}, lastHeader{};
    const auto controlPoint = [](const TraceHeaderValues& h) {
        return ControlPoint{double(h.il), double(h.xl), applyScalar(h.x, h.scalar),
                            applyScalar(h.y, h.scalar)};
    };
    AffineFitter fitter;
    ControlPoint firstPoint;
    bool samePoint = true;
    info.hasCoordinates = false;
    for (int t = 0; t < layout.traces; ++t) {
        const TraceHeaderValues h = reader.traceHeader(t, options.headerBytes);
        inlineNumbers.add(h.il, t == 0);
        crosslineNumbers.add(h.xl, t == 0);
        if (t == 0) firstHeader = h;
        if (t == 1) secondHeader = h;
        lastHeader = h;
        if (h.x != 0 || h.y != 0) info.hasCoordinates = true;
        const ControlPoint p = controlPoint(h);
        if (t == 0) firstPoint = p;
        samePoint = samePoint && p.x == firstPoint.x && p.y == firstPoint.y;
        fitter.add(p);
        if (t % 4096 == 0 && !reportProgress(progress, 0.5 * headerShare * t / layout.traces))
            throw Cancelled();
    }
    const bool oneInline = inlineNumbers.lo == inlineNumbers.hi;
    const bool oneCrossline = crosslineNumbers.lo == crosslineNumbers.hi;
    if (oneInline && oneCrossline)
        throw Error(name, "all " + std::to_string(layout.traces) +
                              " traces lie in one bin (inline " + std::to_string(inlineNumbers.lo) +
                              ", crossline " + std::to_string(crosslineNumbers.lo) +
                              "): this is a prestack gather (or wrong inline/crossline header "
                              "bytes " +
                              std::to_string(options.headerBytes.inlineNumber) + "/" +
                              std::to_string(options.headerBytes.crosslineNumber) +
                              "); Penumbra imports post-stack 3D only");
    if (oneInline || oneCrossline)
        throw Error(name, "all " + std::to_string(layout.traces) + " traces lie on " +
                              (oneInline ? "inline " + std::to_string(inlineNumbers.lo)
                                         : "crossline " + std::to_string(crosslineNumbers.lo)) +
                              ": this is a 2D line (or wrong inline/crossline header bytes " +
                              std::to_string(options.headerBytes.inlineNumber) + "/" +
                              std::to_string(options.headerBytes.crosslineNumber) +
                              "); Penumbra imports post-stack 3D only");
    const int64_t ilStep = std::max<int64_t>(inlineNumbers.step, 1);
    const int64_t xlStep = std::max<int64_t>(crosslineNumbers.step, 1);
    const int64_t ilCount = (int64_t(inlineNumbers.hi) - inlineNumbers.lo) / ilStep + 1;
    const int64_t xlCount = (int64_t(crosslineNumbers.hi) - crosslineNumbers.lo) / xlStep + 1;
    constexpr int64_t kMaxBins = int64_t{1} << 31;
    if (ilCount > kMaxBins || xlCount > kMaxBins || ilCount * xlCount > kMaxBins ||
        ilStep > std::numeric_limits<int>::max() || xlStep > std::numeric_limits<int>::max())
        throw Error(name, "inline/crossline numbers span " + std::to_string(inlineNumbers.lo) +
                              "–" + std::to_string(inlineNumbers.hi) + " × " +
                              std::to_string(crosslineNumbers.lo) + "–" +
                              std::to_string(crosslineNumbers.hi) +
                              ": wrong inline/crossline header bytes?");
    const LineRange ilRange{inlineNumbers.lo, inlineNumbers.hi, static_cast<int>(ilStep)};
    const LineRange xlRange{crosslineNumbers.lo, crosslineNumbers.hi, static_cast<int>(xlStep)};
    const int64_t bins = ilCount * xlCount;
    const auto binOf = [&](const TraceHeaderValues& h) {
        return int64_t(ilRange.indexOf(h.il)) * xlRange.count() + int64_t(xlRange.indexOf(h.xl));
    };
    const auto binName = [&](int64_t bin) {
        return "inline " + std::to_string(int(ilRange.lineAt(double(bin / xlRange.count())))) +
               " crossline " + std::to_string(int(xlRange.lineAt(double(bin % xlRange.count()))));
    };
    const bool fitCoordinates = info.hasCoordinates && !samePoint;
    if (fitCoordinates) {
        try {
            fitter.solve();
        } catch (const Error& e) {
            throw Error(name,
                        std::string("CDP coordinates cannot georeference the survey: ") + e.what());
        }
    }
    // At most 2³¹ bits (256 MiB), whatever the trace count.
    std::vector<uint64_t> filled(static_cast<std::size_t>((bins + 63) / 64), 0);
    for (int t = 0; t < layout.traces; ++t) {
        const TraceHeaderValues h = reader.traceHeader(t, options.headerBytes);
        const int64_t bin = binOf(h);
        uint64_t& word = filled[static_cast<std::size_t>(bin / 64)];
        const uint64_t bit = uint64_t{1} << (bin % 64);
        if (word & bit) {
            // Only on this error: how many traces the bin holds.
            int64_t sameBin = 0;
            for (int u = 0; u < layout.traces; ++u)
                sameBin += binOf(reader.traceHeader(u, options.headerBytes)) == bin;
            throw Error(name, binName(bin) + " holds " + std::to_string(sameBin) +
                                  " traces: prestack data (or wrong header bytes); "
                                  "Penumbra imports post-stack 3D only");
        }
        word |= bit;
        if (fitCoordinates) fitter.measure(controlPoint(h));
        if (t % 4096 == 0 &&
            !reportProgress(progress, headerShare * (0.5 + 0.5 * t / layout.traces)))
            throw Cancelled();
    }
    info.missingTraces = static_cast<int>(bins - layout.traces);
    if (info.missingTraces > 0) {
        int64_t firstMissing = 0;
        while (filled[static_cast<std::size_t>(firstMissing / 64)] &
               (uint64_t{1} << (firstMissing % 64)))
            ++firstMissing;
        const std::string where = " (first: " + binName(firstMissing) + ")";
        if (!options.fillMissingTraces)
            throw Error(name, "irregular geometry: " + std::to_string(info.missingTraces) + " of " +
                                  std::to_string(bins) + " inline/crossline bins have no trace" +
                                  where +
                                  "; import with the fill-missing option to fill them with zeros");
        if (bins > 4 * int64_t(layout.traces))
            throw Error(name, "only " + std::to_string(layout.traces) + " traces for " +
                                  std::to_string(bins) +
                                  " inline/crossline bins: too sparse to fill (wrong "
                                  "inline/crossline header bytes?)");
    }
    filled = {};
    if (layout.traces >= 2)
        info.sorting =
            firstHeader.il == secondHeader.il ? SegySorting::Inline : SegySorting::Crossline;
    info.inlinesDecreasing = firstHeader.il > lastHeader.il;
    info.crosslinesDecreasing = firstHeader.xl > lastHeader.xl;

    Survey& survey = info.survey;
    survey.name = path.stem().string();
    survey.inlines = ilRange;
    survey.crosslines = xlRange;
    survey.z = {ZDomain::Time, ZUnit::Milliseconds, info.firstSampleMs,
                info.sampleIntervalUs / 1000.0, layout.samples};
    survey.headerBytes = options.headerBytes;
    if (!info.hasCoordinates) {
        info.coordinateProblem = "every trace's CDP X/Y is zero";
    } else if (samePoint) {
        std::ostringstream text;
        text << "every trace has the same CDP X/Y (" << firstPoint.x << ", " << firstPoint.y << ")";
        info.coordinateProblem = text.str();
        info.hasCoordinates = false;
    } else {
        info.fit = fitter.fit();
        info.coordinateProblem = degenerateCoordinates(info.fit, ilRange.step, xlRange.step);
        info.hasCoordinates = info.coordinateProblem.empty();
    }
    if (!info.hasCoordinates) {
        // No usable coordinates: X = crossline, Y = inline number (unit bins).
        info.fit = AffineFit{};
        info.fit.transform = {0.0, 0.0, 1.0, 0.0, 1.0, 0.0};
        info.fit.points = static_cast<std::size_t>(layout.traces);
    }
    survey.transform = info.fit.transform;
    survey.fitRms = info.fit.rmsResidual;

    if (readAmplitudes) {
        std::vector<float> trace(static_cast<std::size_t>(layout.samples));
        float lo = std::numeric_limits<float>::infinity(), hi = -lo;
        for (int t = 0; t < layout.traces; ++t) {
            reader.readTrace(t, trace.data());
            for (float v : trace)
                if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
            if (t % 1024 == 0 && !reportProgress(progress, 0.3 + 0.7 * t / layout.traces))
                throw Cancelled();
        }
        if (info.missingTraces > 0) lo = std::min(lo, 0.0f), hi = std::max(hi, 0.0f);
        if (std::isfinite(lo)) info.amplitudeRange = std::make_pair(lo, hi);
    }
    reportProgress(progress, 1.0);
    return info;
}

namespace detail {

void readSegyInto(const SegyInfo& info, const SegyReadOptions& options, Volume& volume,
                  const ProgressCallback& progress) {
    SegyReadOptions readOptions = options;
    readOptions.endianness = info.endianness;
    SegyReader reader(info.path, readOptions.endianness);
    reader.enableMapping();
    const Layout& layout = reader.layout();
    const Survey& s = info.survey;
    if (layout.samples != s.z.count || layout.traces != info.traceCount)
        throw Error(info.path, "file changed since it was scanned");
    float* voxels = volume.mutableF32();
    for (int t = 0; t < layout.traces; ++t) {
        const TraceHeaderValues h = reader.traceHeader(t, options.headerBytes);
        if (!s.inlines.contains(h.il) || !s.crosslines.contains(h.xl))
            throw Error(info.path, "trace " + std::to_string(t) +
                                       " has inline/crossline outside the scanned geometry");
        const auto il = static_cast<int64_t>(s.inlines.indexOf(h.il));
        const auto xl = static_cast<int64_t>(s.crosslines.indexOf(h.xl));
        reader.readTrace(t, voxels + volume.index(il, xl, 0));
        if (t % 1024 == 0 && !reportProgress(progress, double(t) / layout.traces))
            throw Cancelled();
    }
    reportProgress(progress, 1.0);
}

void readSegyByInline(const SegyInfo& info, const SegyReadOptions& options,
                      const std::function<void(const float*)>& deliver,
                      const ProgressCallback& progress) {
    SegyReader reader(info.path, info.endianness);
    reader.enableMappingIfSmall();
    const Layout& layout = reader.layout();
    const Survey& s = info.survey;
    if (layout.samples != s.z.count || layout.traces != info.traceCount)
        throw Error(info.path, "file changed since it was scanned");
    const int64_t crosslines = s.crosslines.count(), samples = s.z.count;
    // Which trace fills each bin (-1: none; a later trace for the same bin wins, as in
    // readSegyInto): 4 bytes per bin, so the traces can be visited inline by inline whatever the
    // file's sorting.
    std::vector<int32_t> traceOfBin(static_cast<std::size_t>(s.inlines.count() * crosslines), -1);
    for (int t = 0; t < layout.traces; ++t) {
        const TraceHeaderValues h = reader.traceHeader(t, options.headerBytes);
        if (!s.inlines.contains(h.il) || !s.crosslines.contains(h.xl))
            throw Error(info.path, "trace " + std::to_string(t) +
                                       " has inline/crossline outside the scanned geometry");
        const auto il = static_cast<int64_t>(s.inlines.indexOf(h.il));
        const auto xl = static_cast<int64_t>(s.crosslines.indexOf(h.xl));
        traceOfBin[static_cast<std::size_t>(il * crosslines + xl)] = t;
        if (t % 4096 == 0 && !reportProgress(progress, 0.1 * t / layout.traces)) throw Cancelled();
    }
    std::vector<float> line(static_cast<std::size_t>(crosslines * samples));
    for (int64_t il = 0; il < s.inlines.count(); ++il) {
        for (int64_t xl = 0; xl < crosslines; ++xl) {
            float* trace = line.data() + xl * samples;
            const int32_t t = traceOfBin[static_cast<std::size_t>(il * crosslines + xl)];
            if (t >= 0)
                reader.readTrace(t, trace);
            else
                std::fill(trace, trace + samples, 0.0f);  // a missing trace, as readSegyInto
        }
        deliver(line.data());
        if (!reportProgress(progress, 0.1 + 0.9 * double(il + 1) / double(s.inlines.count())))
            throw Cancelled();
    }
}

}  // namespace detail

Volume readSegyVolume(const SegyInfo& info, const SegyReadOptions& options,
                      const ProgressCallback& progress) {
    const Survey& s = info.survey;
    Volume volume =
        Volume::allocate({s.inlines.count(), s.crosslines.count(), s.z.count}, VoxelType::Float32);
    detail::readSegyInto(info, options, volume, progress);
    return volume;
}

double writeSegy(const std::filesystem::path& path, const Volume& volume, const Survey& survey,
                 const SegyWriteOptions& options, const ProgressCallback& progress) {
    return writeSegy(
        path, volume.shape(),
        [&](int64_t il, int64_t xl, float* out) { volume.readTrace(il, xl, out); }, survey, options,
        progress);
}

double writeSegy(const std::filesystem::path& path, const VolumeShape& shape,
                 const SegyTraceSource& traces, const Survey& survey,
                 const SegyWriteOptions& options, const ProgressCallback& progress) {
    const std::string name = path.string();
    if (shape.inlines != survey.inlines.count() || shape.crosslines != survey.crosslines.count() ||
        shape.samples != survey.z.count)
        throw Error(name, "volume shape does not match the survey geometry");
    if (shape.samples > 65535) throw Error(name, "SEG-Y traces hold at most 65535 samples");
    const int formatCode = static_cast<int>(options.format);
    double gain = 1.0;
    const bool integer = options.format == SegySampleFormat::Int16 ||
                         options.format == SegySampleFormat::Int32 ||
                         options.format == SegySampleFormat::Int8;
    if (integer) {
        gain = options.integerGain;
        if (gain <= 0.0) {  // a first pass over the traces for the largest |amplitude|
            double peak = 0.0;
            std::vector<float> trace(static_cast<std::size_t>(shape.samples));
            for (int64_t il = 0; il < shape.inlines; ++il)
                for (int64_t xl = 0; xl < shape.crosslines; ++xl) {
                    traces(il, xl, trace.data());
                    for (const float v : trace)
                        if (std::isfinite(v)) peak = std::max(peak, std::abs(double(v)));
                }
            const double range = options.format == SegySampleFormat::Int16  ? 32767.0
                                 : options.format == SegySampleFormat::Int8 ? 127.0
                                                                            : 2147483647.0;
            gain = peak > 0.0 ? 0.9 * range / peak : 1.0;
        }
    }

    // segyio writes a temporary file beside the target, which replaces it only when complete: a
    // full disk, a cancel or a kill leaves the old file (if any) as it was.
    const std::filesystem::path temporary = temporaryPathFor(path, "tmp");
    struct RemoveUnlessKept {
        const std::filesystem::path& file;
        bool keep = false;
        ~RemoveUnlessKept() {
            std::error_code ignored;
            if (!keep) std::filesystem::remove(file, ignored);
        }
    } removeTemporary{temporary};
    SegyHandle segy(temporary, "w+b", path);
    const int lsbFlag = options.endianness == SegyEndianness::Little
                            ? SEGY_LSB
                            : SEGY_MSB;  // MSB must be explicit: it clears an earlier LSB
    segy.check(segy_set_format(segy.get(), formatCode | lsbFlag), "setting the sample format");

    std::string text = options.textHeader;
    if (text.empty()) {
        std::ostringstream lines;
        lines << "C 1 SYNTHETIC POST-STACK 3D SURVEY WRITTEN BY PENUMBRA";
        text = lines.str();
        auto line = [&](int n, const std::string& content) {
            std::string l =
                "C" + std::string(n < 10 ? " " : "") + std::to_string(n) + " " + content;
            l.resize(80, ' ');
            return l;
        };
        text = line(1, "SYNTHETIC POST-STACK 3D SURVEY WRITTEN BY PENUMBRA");
        text += line(2, "INLINES " + std::to_string(survey.inlines.first) + "-" +
                            std::to_string(survey.inlines.last) + " CROSSLINES " +
                            std::to_string(survey.crosslines.first) + "-" +
                            std::to_string(survey.crosslines.last));
        text += line(3, "SAMPLES " + std::to_string(shape.samples) + " INTERVAL " +
                            std::to_string(survey.z.step) + " MS");
        text += line(4, "CRS " + (survey.epsg ? "EPSG:" + std::to_string(*survey.epsg)
                                              : std::string("NONE")));
        text +=
            line(5, "INLINE BYTE " + std::to_string(options.headerBytes.inlineNumber) +
                        " CROSSLINE BYTE " + std::to_string(options.headerBytes.crosslineNumber));
        for (int n = 6; n <= 39; ++n) text += line(n, "");
        text += line(40, "END TEXTUAL HEADER");
    }
    text.resize(kTextHeaderBytes, ' ');
    std::vector<char> textBuffer(text.begin(), text.end());
    textBuffer.push_back('\0');
    segy.check(segy_write_textheader(segy.get(), 0, textBuffer.data()),
               "writing the textual header");

    char binary[SEGY_BINARY_HEADER_SIZE] = {};
    const int intervalUs = static_cast<int>(std::lround(survey.z.step * 1000.0));
    segy_set_bfield(binary, SEGY_BIN_TRACES,
                    static_cast<int>(options.sorting == SegySorting::Inline ? shape.crosslines
                                                                            : shape.inlines));
    segy_set_bfield(binary, SEGY_BIN_INTERVAL, intervalUs);
    segy_set_bfield(binary, SEGY_BIN_SAMPLES, static_cast<int>(shape.samples));
    segy_set_bfield(binary, SEGY_BIN_FORMAT, formatCode);
    segy_set_bfield(binary, SEGY_BIN_SORTING_CODE, 4);        // post-stack, CDP ensembles
    segy_set_bfield(binary, SEGY_BIN_MEASUREMENT_SYSTEM, 1);  // metres
    segy_set_bfield(binary, SEGY_BIN_SEGY_REVISION, 0x0100);  // rev 1
    segy_set_bfield(binary, SEGY_BIN_TRACE_FLAG, 1);          // fixed-length traces
    segy.check(segy_write_binheader(segy.get(), binary), "writing the binary header");

    const long trace0 = kHeadersBytes;
    const int traceBytes = segy_trsize(formatCode, static_cast<int>(shape.samples));
    const int bytes = bytesPerSample(options.format);
    std::vector<char> buffer(static_cast<std::size_t>(traceBytes));
    std::vector<float> amplitudes(static_cast<std::size_t>(shape.samples));
    const double scalarDivisor = options.coordinateScalar < 0
                                     ? -options.coordinateScalar
                                     : 1.0 / std::max(options.coordinateScalar, 1);
    const int64_t outer = options.sorting == SegySorting::Inline ? shape.inlines : shape.crosslines;
    const int64_t inner = options.sorting == SegySorting::Inline ? shape.crosslines : shape.inlines;
    int traceNumber = 0;
    for (int64_t o = 0; o < outer; ++o) {
        for (int64_t i = 0; i < inner; ++i) {
            int64_t il = options.sorting == SegySorting::Inline ? o : i;
            int64_t xl = options.sorting == SegySorting::Inline ? i : o;
            if (options.decreasingInlines) il = shape.inlines - 1 - il;
            if (options.decreasingCrosslines) xl = shape.crosslines - 1 - xl;
            const int ilNumber = static_cast<int>(survey.inlines.lineAt(double(il)));
            const int xlNumber = static_cast<int>(survey.crosslines.lineAt(double(xl)));
            const XY xy = survey.transform.toXY(ilNumber, xlNumber);
            char header[SEGY_TRACE_HEADER_SIZE] = {};
            auto set = [&](int byte, int64_t value, const char* what) {
                if (segy_set_field(header, byte, static_cast<int>(value)) != SEGY_OK)
                    throw Error(name, std::string("cannot write ") + what +
                                          " at trace-header byte " + std::to_string(byte));
            };
            set(SEGY_TR_SEQ_LINE, traceNumber + 1, "trace sequence number");
            set(SEGY_TR_SEQ_FILE, traceNumber + 1, "trace sequence number");
            set(SEGY_TR_TRACE_ID, 1, "trace identification code");
            set(SEGY_TR_SAMPLE_COUNT, shape.samples, "sample count");
            set(SEGY_TR_SAMPLE_INTER, intervalUs, "sample interval");
            set(SEGY_TR_DELAY_REC_TIME, std::lround(survey.z.start), "delay recording time");
            set(options.headerBytes.coordinateScalar, options.coordinateScalar,
                "coordinate scalar");
            set(options.headerBytes.cdpX, std::llround(xy.x * scalarDivisor), "CDP X");
            set(options.headerBytes.cdpY, std::llround(xy.y * scalarDivisor), "CDP Y");
            set(options.headerBytes.inlineNumber, ilNumber, "inline number");
            set(options.headerBytes.crosslineNumber, xlNumber, "crossline number");
            segy.check(segy_write_traceheader(segy.get(), traceNumber, header, trace0, traceBytes),
                       "writing a trace header");

            traces(il, xl, amplitudes.data());
            for (int64_t k = 0; k < shape.samples; ++k) {
                const double v = amplitudes[static_cast<std::size_t>(k)];
                char* slot = buffer.data() + k * bytes;
                switch (options.format) {
                    case SegySampleFormat::IbmFloat:
                    case SegySampleFormat::IeeeFloat: {
                        const float f = static_cast<float>(v);
                        std::memcpy(slot, &f, 4);
                        break;
                    }
                    case SegySampleFormat::Int32: {
                        const auto q = static_cast<int32_t>(
                            std::clamp(std::llround(v * gain), -2147483647ll, 2147483647ll));
                        std::memcpy(slot, &q, 4);
                        break;
                    }
                    case SegySampleFormat::Int16: {
                        const auto q = static_cast<int16_t>(
                            std::clamp<long long>(std::llround(v * gain), -32767, 32767));
                        std::memcpy(slot, &q, 2);
                        break;
                    }
                    case SegySampleFormat::Int8: {
                        const auto q = static_cast<int8_t>(
                            std::clamp<long long>(std::llround(v * gain), -127, 127));
                        std::memcpy(slot, &q, 1);
                        break;
                    }
                }
            }
            segy.check(
                segy_from_native(formatCode, static_cast<long long>(shape.samples), buffer.data()),
                "converting samples");
            segy.check(segy_writetrace(segy.get(), traceNumber, buffer.data(), trace0, traceBytes),
                       "writing a trace");
            ++traceNumber;
        }
        if (!reportProgress(progress, double(o + 1) / outer)) throw Cancelled();
    }
    segy.close();
    replaceFileWith(temporary, path);
    removeTemporary.keep = true;
    return gain;
}

}  // namespace penumbra
