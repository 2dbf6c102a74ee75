// libFuzzer target: the SEG-Y import path (scan, then read) on arbitrary bytes. Any crash, abort,
// sanitizer report or uncaught exception is a finding; a penumbra::Error is the expected answer
// to bad input. The first byte picks read options, so header-byte and fill paths are reached too.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "penumbra/core/Error.h"
#include "penumbra/seismic/Segy.h"

namespace {

std::filesystem::path scratchFile() {
    const char* shm = "/dev/shm";
    const std::filesystem::path dir =
        std::filesystem::exists(shm) ? shm : std::filesystem::temp_directory_path();
    return dir / ("penumbra-fuzz-" + std::to_string(::getpid()) + ".sgy");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    static const std::filesystem::path path = scratchFile();
    const uint8_t selector = data[0];
    {
        FILE* f = std::fopen(path.c_str(), "wb");
        if (!f) return 0;
        std::fwrite(data + 1, 1, size - 1, f);
        std::fclose(f);
    }
    penumbra::SegyReadOptions options;
    options.fillMissingTraces = selector & 1;
    if (selector & 2) options.endianness = penumbra::SegyEndianness::Little;
    if (selector & 4) options.headerBytes = {9, 21, 73, 77, 69};
    try {
        const penumbra::SegyInfo info = penumbra::scanSegy(path, options, (selector & 8) != 0);
        // Keep the read bounded: a tiny file may claim a huge geometry only with fill-missing.
        const int64_t voxels = int64_t(info.survey.inlines.count()) *
                               info.survey.crosslines.count() * info.survey.z.count;
        if (voxels <= (int64_t{1} << 22)) penumbra::readSegyVolume(info, options);
    } catch (const penumbra::Error&) {
        // A readable refusal: what bad input must get.
    }
    return 0;
}
