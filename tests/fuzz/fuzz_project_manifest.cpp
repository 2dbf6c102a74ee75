// libFuzzer target: the project loader. The first byte picks what the input is:
//   even: manifest text, parsed against a real project folder (so that the grid files, volume
//         paths and migrations it names are reached);
//   odd:  the bytes of a horizon grid file that a valid manifest references.
// A penumbra::Error (or a load with warnings) is the expected answer; any crash, sanitizer report
// or other exception is a finding. Set PENUMBRA_FUZZ_WRITE_CORPUS=DIR to write the seed inputs.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "../../modules/project/tests/ProjectTestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

namespace fs = std::filesystem;
using namespace penumbra;

namespace {

struct Fixture {
    fs::path folder, manifest, grid;
    std::string manifestText;

    Fixture() {
        const fs::path base =
            fs::exists("/dev/shm") ? fs::path("/dev/shm") : fs::temp_directory_path();
        folder = base / ("penumbra-fuzz-project-" + std::to_string(::getpid()));
        fs::remove_all(folder);
        manifest = folder / "fuzz.penumbra";
        saveProject(manifest, test::richProjectState(manifest, 1, 12));
        manifestText = readTextFile(manifest);
        grid =
            folder /
            nlohmann::json::parse(manifestText)["horizons"][0]["grid"]["file"].get<std::string>();
        if (const char* out = std::getenv("PENUMBRA_FUZZ_WRITE_CORPUS")) writeCorpus(out);
    }

    void writeCorpus(const fs::path& dir) const {
        fs::create_directories(dir);
        auto write = [&](const char* name, char selector, const std::string& body) {
            std::ofstream(dir / name, std::ios::binary) << selector << body;
        };
        write("manifest-v2", 0, manifestText);
        write("manifest-v1", 0,
              readTextFile(fs::path(PENUMBRA_SOURCE_DIR) /
                           "modules/project/tests/data/schema1.penumbra"));
        write("grid", 1, readTextFile(grid));
    }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size < 1) return 0;
    static const Fixture fixture;
    const std::string body(reinterpret_cast<const char*>(data) + 1, size - 1);
    try {
        if (data[0] % 2 == 0) {
            parseProject(body, fixture.manifest);
        } else {
            std::ofstream(fixture.grid, std::ios::binary | std::ios::trunc) << body;
            parseProject(fixture.manifestText, fixture.manifest);
        }
    } catch (const Error&) {
        // the expected answer to bad input
    }
    return 0;
}
