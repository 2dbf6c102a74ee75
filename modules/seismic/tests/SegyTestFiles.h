#pragma once

// SEG-Y files for the tests: written by Penumbra's writer (through segyio), then damaged or
// patched through segyio where a test needs a broken one.
#include <segyio/segy.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>

#include "penumbra/seismic/Segy.h"
#include "penumbra/synthetic/Synthetic.h"

namespace penumbra::test {

struct SmallSurvey {
    Volume volume;
    Survey survey;
};

// A small synthetic survey (noisy, so that every sample differs) at the F3 location.
inline SmallSurvey smallSurvey(VolumeShape shape = {9, 7, 40}, uint64_t seed = 5) {
    SyntheticSpec spec;
    spec.shape = {std::max<int64_t>(shape.inlines, 8), std::max<int64_t>(shape.crosslines, 8),
                  std::max<int64_t>(shape.samples, 32)};
    spec.seed = seed;
    spec.snr = 3.0;
    SyntheticModel model(spec);
    SmallSurvey s{Volume::allocate(spec.shape, VoxelType::Float32), model.survey()};
    model.fill(s.volume);
    return s;
}

// Edits every trace header of a SEG-Y file in place through segyio.
inline void patchTraceHeaders(const std::filesystem::path& path, SegyEndianness endianness,
                              const std::function<void(int trace, char* header)>& edit) {
    segy_file* fp = segy_open(path.c_str(), "r+b");
    if (!fp) throw std::runtime_error("cannot open " + path.string());
    segy_set_format(fp, endianness == SegyEndianness::Little ? SEGY_LSB : SEGY_MSB);
    char binary[SEGY_BINARY_HEADER_SIZE];
    segy_binheader(fp, binary);
    const int format = segy_format(binary), samples = segy_samples(binary) & 0xFFFF;
    segy_set_format(fp, format | (endianness == SegyEndianness::Little ? SEGY_LSB : SEGY_MSB));
    const int traceBytes = segy_trsize(format, samples);
    const long trace0 = segy_trace0(binary);
    int traces = 0;
    segy_traces(fp, &traces, trace0, traceBytes);
    for (int t = 0; t < traces; ++t) {
        char header[SEGY_TRACE_HEADER_SIZE];
        segy_traceheader(fp, t, header, trace0, traceBytes);
        edit(t, header);
        segy_write_traceheader(fp, t, header, trace0, traceBytes);
    }
    segy_close(fp);
}

// Sets one binary-header field (big-endian files).
inline void patchBinaryField(const std::filesystem::path& path, int field, int value) {
    segy_file* fp = segy_open(path.c_str(), "r+b");
    char binary[SEGY_BINARY_HEADER_SIZE];
    segy_binheader(fp, binary);
    segy_set_bfield(binary, field, value);
    segy_write_binheader(fp, binary);
    segy_close(fp);
}

}  // namespace penumbra::test
