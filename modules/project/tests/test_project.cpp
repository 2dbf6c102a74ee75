// Projects: a round trip of every piece of state, moving the folder, atomic-save bookkeeping,
// bad input (corrupt, truncated, newer, missing volume, damaged or mismatched horizon grids),
// schema migration, recovery files and a full disk.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "ProjectTestSupport.h"
#include "TestSupport.h"
#include "penumbra/core/AtomicFile.h"
#include "penumbra/core/Error.h"

namespace penumbra {
namespace {
namespace fs = std::filesystem;

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

TEST(Project, RoundTripsEveryPieceOfState) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "survey" / "f3.penumbra";
    const ProjectState state = test::richProjectState(manifest, 1);
    saveProject(manifest, state);
    const LoadedProject loaded = loadProject(manifest);
    EXPECT_TRUE(loaded.warnings.empty()) << loaded.warnings.front().message;
    EXPECT_EQ(loaded.migratedFrom, kProjectSchemaVersion);
    EXPECT_EQ(loaded.state, state);
    // Field by field for the parts a defaulted == could hide behind a mistake in the test data.
    ASSERT_EQ(loaded.state.horizons.size(), 2u);
    EXPECT_EQ(loaded.state.horizons[0].horizon.grid, state.horizons[0].horizon.grid);
    EXPECT_EQ(loaded.state.horizons[1].horizon.grid.count(HorizonCell::Interpolated),
              state.horizons[1].horizon.grid.count(HorizonCell::Interpolated));
    EXPECT_EQ(loaded.state.view.dockState, state.view.dockState);
    EXPECT_EQ(loaded.state.view.camera, state.view.camera);
    EXPECT_EQ(loaded.state.transferFunctions, state.transferFunctions);
    // The manifest is human-readable JSON with the schema version.
    const auto j = nlohmann::json::parse(readTextFile(manifest));
    EXPECT_EQ(j["schema_version"], kProjectSchemaVersion);
    EXPECT_EQ(j["volumes"][0]["path"], "volumes/seismic.pvol");  // relative inside the folder
}

TEST(Project, OpensUnchangedAfterTheFolderMoves) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "a" / "f3.penumbra";
    const ProjectState state = test::richProjectState(manifest, 2);
    saveProject(manifest, state);
    fs::create_directories(dir / "elsewhere");
    fs::copy(dir / "a", dir / "elsewhere" / "b", fs::copy_options::recursive);
    fs::remove_all(dir / "a");
    const LoadedProject moved = loadProject(dir / "elsewhere" / "b" / "f3.penumbra");
    EXPECT_EQ(moved.state, state);
    ASSERT_EQ(moved.volumeMissing.size(), 2u);
    EXPECT_FALSE(moved.volumeMissing[0]);  // inside the folder: found at the new place
    EXPECT_FALSE(moved.volumeMissing[1]);  // outside (absolute): still where it was
}

TEST(Project, SavesOnlyChangedGridsAndRemovesSupersededOnes) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    ProjectState state = test::richProjectState(manifest, 3);
    saveProject(manifest, state);
    auto grids = [&] {
        std::set<std::string> names;
        for (const auto& e : fs::directory_iterator(dir / "horizons"))
            names.insert(e.path().filename().string());
        return names;
    };
    const auto before = grids();
    EXPECT_EQ(before.size(), 2u);
    state.horizons[0].horizon.grid.set(0, 0, 123.0f, HorizonCell::Tracked);
    saveProject(manifest, state);
    const auto after = grids();
    EXPECT_EQ(after.size(), 2u);  // one new, one unchanged, the superseded one removed
    std::vector<std::string> common;
    std::set_intersection(before.begin(), before.end(), after.begin(), after.end(),
                          std::back_inserter(common));
    EXPECT_EQ(common.size(), 1u);
    EXPECT_EQ(loadProject(manifest).state, state);
    // Unrelated files in the folder are never touched.
    std::ofstream(dir / "horizons" / "notes.txt") << "mine";
    saveProject(manifest, state);
    EXPECT_TRUE(fs::exists(dir / "horizons" / "notes.txt"));
}

TEST(Project, CorruptOrTruncatedManifestsGetAClearMessage) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    saveProject(manifest, test::richProjectState(manifest, 4));
    const std::string good = readTextFile(manifest);
    std::vector<std::pair<std::string, std::string>> cases = {
        {good.substr(0, good.size() / 2), "not valid JSON"},
        {"", "empty"},
        {"\x89PNG garbage", "not valid JSON"},
        {"[1, 2, 3]", "not a JSON object"},
        {R"({"schema_version": 2})", "'survey' is missing"},
        {R"({"schema_version": "two"})", "'schema_version' is not a number"},
        {R"({"schema_version": 0, "survey": {}})", "does not exist"},
    };
    // A display setting the reader does not know is named, with the values it does.
    auto edited = [&](const std::string& from, const std::string& to) {
        std::string text = good;
        const auto at = text.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return at == std::string::npos ? text : text.replace(at, from.size(), to);
    };
    cases.push_back({edited("\"cool-warm\"", "\"jet\""), "unknown colour map \"jet\""});
    cases.push_back({edited("\"wiggle-density\"", "\"squiggle\""),
                     "'mode' is \"squiggle\", not one of density, wiggle, wiggle-density"});
    cases.push_back({edited("\"horizon_reveal\": 0.375", "\"horizon_reveal\": 1.5"),
                     "horizon_reveal must be in [0, 1]"});
    cases.push_back(
        {edited("\"vertical_scale\": 0.75", "\"vertical_scale\": -2"), "vertical_scale must be 0"});
    cases.push_back({edited("\"dotted\"", "\"wavy\""),
                     "'line_style' is \"wavy\", not one of solid, dashed, dotted"});
    for (const auto& [text, expected] : cases) {
        writeFileAtomically(manifest, text);
        const std::string message = errorOf([&] { loadProject(manifest); });
        EXPECT_NE(message.find(manifest.string()), std::string::npos) << message;
        EXPECT_NE(message.find(expected), std::string::npos) << message;
    }
    EXPECT_NE(errorOf([&] { loadProject(dir / "absent.penumbra"); }).find("project file not found"),
              std::string::npos);
}

TEST(Project, NewerSchemaIsRefusedWithTheVersions) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    saveProject(manifest, test::richProjectState(manifest, 5));
    auto j = nlohmann::json::parse(readTextFile(manifest));
    j["schema_version"] = kProjectSchemaVersion + 1;
    writeFileAtomically(manifest, j.dump());
    const std::string message = errorOf([&] { loadProject(manifest); });
    EXPECT_NE(message.find("newer Penumbra"), std::string::npos) << message;
    EXPECT_NE(message.find(std::to_string(kProjectSchemaVersion + 1)), std::string::npos)
        << message;
}

TEST(Project, MissingVolumeIsAWarningAndTheRestLoads) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    const ProjectState state = test::richProjectState(manifest, 6);
    saveProject(manifest, state);
    fs::remove(dir / "volumes" / "seismic.pvol");
    const LoadedProject loaded = loadProject(manifest);
    EXPECT_EQ(loaded.state, state);
    ASSERT_EQ(loaded.warnings.size(), 1u);
    EXPECT_EQ(loaded.warnings[0].kind, ProjectWarning::Kind::MissingVolume);
    EXPECT_EQ(loaded.warnings[0].index, 0);
    EXPECT_NE(loaded.warnings[0].message.find("seismic.pvol"), std::string::npos);
    EXPECT_TRUE(loaded.volumeMissing[0]);
}

TEST(Project, DamagedOrMismatchedHorizonGridIsKeptAsideNotLost) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    const ProjectState state = test::richProjectState(manifest, 7);
    saveProject(manifest, state);
    const auto j = nlohmann::json::parse(readTextFile(manifest));
    const fs::path damaged = dir / j["horizons"][0]["grid"]["file"].get<std::string>();
    {
        std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
        f.seekp(100);
        f.put('\x7f');
    }
    LoadedProject loaded = loadProject(manifest);
    ASSERT_EQ(loaded.warnings.size(), 1u);
    EXPECT_EQ(loaded.warnings[0].kind, ProjectWarning::Kind::BadHorizon);
    EXPECT_NE(loaded.warnings[0].message.find("checksum"), std::string::npos)
        << loaded.warnings[0].message;
    EXPECT_EQ(loaded.state.horizons.size(), 1u);
    EXPECT_EQ(loaded.state.horizons[0], state.horizons[1]);
    EXPECT_EQ(loaded.state.unloadedHorizons.size(), 1u);
    // Saving keeps the entry and its file: a damaged grid may still be recovered by hand.
    saveProject(manifest, loaded.state);
    EXPECT_TRUE(fs::exists(damaged));
    EXPECT_EQ(nlohmann::json::parse(readTextFile(manifest))["horizons"].size(), 2u);

    // A grid that does not match the survey (another survey's horizon copied in).
    auto changed = nlohmann::json::parse(readTextFile(manifest));
    changed["survey"]["inlines"]["last"] = changed["survey"]["inlines"]["last"].get<int>() + 5;
    writeFileAtomically(manifest, changed.dump(2));
    loaded = loadProject(manifest);
    EXPECT_TRUE(loaded.state.horizons.empty());
    ASSERT_EQ(loaded.warnings.size(), 2u);
    const bool mismatchNamed =
        std::any_of(loaded.warnings.begin(), loaded.warnings.end(), [](const ProjectWarning& w) {
            return w.kind == ProjectWarning::Kind::BadHorizon &&
                   w.message.find("survey has") != std::string::npos;
        });
    EXPECT_TRUE(mismatchNamed) << loaded.warnings[0].message << " / " << loaded.warnings[1].message;
}

TEST(Project, MigratesSchema1) {
    const fs::path dir = test::scratchDir();
    fs::copy_file(fs::path(PENUMBRA_PROJECT_FIXTURES) / "schema1.penumbra", dir / "old.penumbra");
    const LoadedProject loaded = loadProject(dir / "old.penumbra");
    EXPECT_EQ(loaded.migratedFrom, 1);
    const ProjectState& s = loaded.state;
    EXPECT_EQ(s.name, "F3 block (schema 1)");
    EXPECT_EQ(s.survey.inlines, (LineRange{111, 133, 1}));
    EXPECT_EQ(s.survey.epsg, 23031);
    ASSERT_EQ(s.volumes.size(), 1u);
    EXPECT_EQ(s.volumes[0].path, fs::path("volumes/f3.pvol"));
    EXPECT_EQ(s.volumes[0].sourceSegy, "/data/f3.sgy");
    ASSERT_EQ(loaded.warnings.size(), 1u);  // the volume is not there
    ASSERT_EQ(s.transferFunctions.size(), 1u);
    EXPECT_EQ(s.transferFunctions[0].name, "gray");
    EXPECT_DOUBLE_EQ(s.transferFunctions[0].valueMax, 5000.0);
    EXPECT_TRUE(s.horizons.empty());
    EXPECT_EQ(s.view.slices, (std::array<int, 3>{11, 9, 40}));
    EXPECT_DOUBLE_EQ(s.view.camera.azimuthDegrees, 45.0);
    EXPECT_DOUBLE_EQ(s.view.camera.target[2], 0.3);
    EXPECT_EQ(s.view.render.shading, "ea");
    EXPECT_EQ(s.view.render.occlusionInterval, 2);
    // Saved again, it is schema 2 and loads to the same state.
    saveProject(dir / "old.penumbra", s);
    const LoadedProject again = loadProject(dir / "old.penumbra");
    EXPECT_EQ(again.migratedFrom, kProjectSchemaVersion);
    EXPECT_EQ(again.state, s);
}

// Schema 2 (as Penumbra 0.2 before the light wrote it): the view gains the headlight, and the
// rest of the view is as it was.
TEST(Project, MigratesSchema2) {
    const fs::path dir = test::scratchDir();
    fs::copy_file(fs::path(PENUMBRA_PROJECT_FIXTURES) / "schema2.penumbra", dir / "old.penumbra");
    const LoadedProject loaded = loadProject(dir / "old.penumbra");
    EXPECT_EQ(loaded.migratedFrom, 2);
    const ProjectState& s = loaded.state;
    EXPECT_EQ(s.name, "Synthetic survey (schema 2)");
    EXPECT_TRUE(s.view.light.headlight());
    EXPECT_EQ(s.view.light, ProjectLight{});
    EXPECT_DOUBLE_EQ(s.view.camera.azimuthDegrees, 120.0);
    EXPECT_EQ(s.view.render.shading, "do");
    EXPECT_TRUE(s.lines.empty());
    EXPECT_EQ(s.view.activeLine, -1);
    // Saved again, it is the current schema with its light, and loads to the same state.
    saveProject(dir / "old.penumbra", s);
    const auto j = nlohmann::json::parse(readTextFile(dir / "old.penumbra"));
    EXPECT_EQ(j["schema_version"], kProjectSchemaVersion);
    EXPECT_EQ(j["view"]["light"]["frame"], "view");
    const LoadedProject again = loadProject(dir / "old.penumbra");
    EXPECT_EQ(again.migratedFrom, kProjectSchemaVersion);
    EXPECT_EQ(again.state, s);
}

// Schema 3 (before arbitrary lines): no lines, the light and the rest as they were.
TEST(Project, MigratesSchema3) {
    const fs::path dir = test::scratchDir();
    fs::copy_file(fs::path(PENUMBRA_PROJECT_FIXTURES) / "schema3.penumbra", dir / "old.penumbra");
    const LoadedProject loaded = loadProject(dir / "old.penumbra");
    EXPECT_EQ(loaded.migratedFrom, 3);
    const ProjectState& s = loaded.state;
    EXPECT_EQ(s.name, "Synthetic survey (schema 3)");
    EXPECT_TRUE(s.lines.empty());
    EXPECT_EQ(s.view.activeLine, -1);
    EXPECT_EQ(s.view.light, (ProjectLight{LightFrame::Survey, 315.0, 40.0}));
    saveProject(dir / "old.penumbra", s);
    const auto j = nlohmann::json::parse(readTextFile(dir / "old.penumbra"));
    EXPECT_EQ(j["schema_version"], kProjectSchemaVersion);
    EXPECT_TRUE(j["lines"].is_array());
    const LoadedProject again = loadProject(dir / "old.penumbra");
    EXPECT_EQ(again.state, s);
}

// A line that is not one (a node of one number, a single node) is refused, naming the line.
TEST(Project, RefusesABadLine) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    saveProject(manifest, test::richProjectState(manifest, 4));
    auto j = nlohmann::json::parse(readTextFile(manifest));
    auto problem = [&](const nlohmann::json& lines) {
        auto k = j;
        k["lines"] = lines;
        writeFileAtomically(manifest, k.dump(2));
        try {
            loadProject(manifest);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("accepted");
    };
    const std::string oneNumber =
        problem(nlohmann::json::parse(R"([{"name": "L", "nodes": [[100, 300], [101]]}])"));
    EXPECT_NE(oneNumber.find("line 'L'"), std::string::npos) << oneNumber;
    EXPECT_NE(oneNumber.find("p.penumbra"), std::string::npos) << oneNumber;
    const std::string single =
        problem(nlohmann::json::parse(R"([{"name": "S", "nodes": [[100, 300]]}])"));
    EXPECT_NE(single.find("at least 2 nodes"), std::string::npos) << single;
}

// A light that is not a direction is refused with the field named; none is the headlight.
TEST(Project, RefusesABadLight) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    saveProject(manifest, test::richProjectState(manifest, 3));
    const auto j = nlohmann::json::parse(readTextFile(manifest));
    struct Bad {
        const char* field;
        nlohmann::json value;
        const char* says;
    };
    for (const Bad& bad :
         {Bad{"frame", "sun", "light frame"}, Bad{"azimuth_deg", 360.0, "azimuth_deg"},
          Bad{"azimuth_deg", "NaN", "azimuth_deg"}, Bad{"elevation_deg", 91.0, "elevation_deg"}}) {
        auto changed = j;
        changed["view"]["light"][bad.field] = bad.value;
        writeFileAtomically(manifest, changed.dump(2));
        const std::string message = errorOf([&] { loadProject(manifest); });
        EXPECT_NE(message.find(bad.says), std::string::npos) << bad.field << ": " << message;
        EXPECT_NE(message.find("p.penumbra"), std::string::npos) << message;
    }
    auto none = j;
    none["view"].erase("light");
    writeFileAtomically(manifest, none.dump(2));
    EXPECT_TRUE(loadProject(manifest).state.view.light.headlight());
}

TEST(Project, RecoveryFileHoldsUnsavedWork) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    const ProjectState saved = test::richProjectState(manifest, 8);
    saveProject(manifest, saved);
    EXPECT_FALSE(hasRecovery(manifest));
    ProjectState unsaved = saved;
    unsaved.horizons[0].horizon.grid.set(1, 1, 77.0f, HorizonCell::Seed);
    unsaved.view.slices[0] = 3;
    saveRecovery(manifest, unsaved);
    EXPECT_TRUE(hasRecovery(manifest));
    // Saving the project meanwhile must not delete the grid the recovery file needs.
    saveProject(manifest, saved);
    EXPECT_EQ(loadRecovery(manifest).state, unsaved);
    EXPECT_EQ(loadProject(manifest).state, saved);
    removeRecovery(manifest);
    EXPECT_FALSE(hasRecovery(manifest));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir / "horizons"), fs::directory_iterator()), 2);
}

TEST(Project, StaleTemporariesOfKilledSavesAreCleanedUp) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    const ProjectState state = test::richProjectState(manifest, 9);
    saveProject(manifest, state);
    // A dead process's half-written file (PIDs are below 2^22 on Linux) and a live one's.
    std::ofstream(dir / ".p.penumbra.tmp-99999999-abc") << "half";
    const std::string live = ".p.penumbra.tmp-" + std::to_string(::getpid()) + "-def";
    std::ofstream(dir / live) << "in progress";
    saveProject(manifest, state);
    EXPECT_FALSE(fs::exists(dir / ".p.penumbra.tmp-99999999-abc"));
    EXPECT_TRUE(fs::exists(dir / live));
}

TEST(Project, FullDiskGivesAClearErrorAndKeepsTheOldProject) {
    // A size-limited file system, as a process limit: writes past RLIMIT_FSIZE fail with EFBIG
    // exactly as a full disk fails with ENOSPC, at whatever point of the save they happen.
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    const ProjectState old = test::richProjectState(manifest, 10);
    saveProject(manifest, old);
    ProjectState bigger =
        test::richProjectState(manifest, 11, 400);  // 400 × 400 grids: 800 kB each
    int pipeFds[2];
    ASSERT_EQ(::pipe(pipeFds), 0);
    const pid_t child = ::fork();
    if (child == 0) {
        ::close(pipeFds[0]);
        ::signal(SIGXFSZ, SIG_IGN);
        rlimit limit{256 * 1024, 256 * 1024};
        ::setrlimit(RLIMIT_FSIZE, &limit);
        std::string message = "no error";
        try {
            saveProject(manifest, bigger);
        } catch (const Error& e) {
            message = e.what();
        }
        (void)!::write(pipeFds[1], message.data(), message.size());
        ::_exit(0);
    }
    ::close(pipeFds[1]);
    std::string message;
    char buffer[512];
    for (ssize_t n; (n = ::read(pipeFds[0], buffer, sizeof buffer)) > 0;)
        message.append(buffer, static_cast<std::size_t>(n));
    ::close(pipeFds[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_NE(message.find("File too large"), std::string::npos) << message;
    EXPECT_NE(message.find(dir.string()), std::string::npos) << message;  // names the file
    const LoadedProject loaded = loadProject(manifest);
    EXPECT_TRUE(loaded.warnings.empty());
    EXPECT_EQ(loaded.state, old);
}

// Issue "Daily-use defects" 3.2: the grid files a manifest names stay inside the project's
// horizons folder. Each way out is refused before the file is opened, with the same words
// whether the target exists or not, and the horizon's entry is kept aside (not loaded, not lost).
TEST(Project, GridPathsOutsideTheProjectFolderAreRefused) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p" / "p.penumbra";
    saveProject(manifest, test::richProjectState(manifest, 3));
    const auto original = nlohmann::json::parse(readTextFile(manifest));
    const std::string good = original["horizons"][0]["grid"]["file"].get<std::string>();
    // A real grid outside the project, and a link to it inside the horizons folder.
    fs::create_directories(dir / "x");
    fs::copy_file(manifest.parent_path() / good, dir / "x" / "secret.phz");
    fs::create_symlink(dir / "x" / "secret.phz", manifest.parent_path() / "horizons" / "link.phz");
    struct Case {
        std::string file, message;
    };
    const Case cases[] = {
        {"../x/secret.phz", "leaves its folder"},
        {"horizons/../../x/secret.phz", "leaves its folder"},
        {"horizons/../" + good, "leaves its folder"},
        {"horizons/sub/../../../x/secret.phz", "leaves its folder"},
        {"p.penumbra", "is not a file in the horizons folder"},
        {"horizons/sub/" + fs::path(good).filename().string(),
         "is not a file in the horizons folder"},
        {fs::absolute(dir / "x" / "secret.phz").string(), "is an absolute path"},
        {"/etc/passwd", "is an absolute path"},
        {"/etc/no-such-file", "is an absolute path"},
        {"horizons/link.phz", "is reached through a symbolic link"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.file);
        auto j = original;
        j["horizons"][0]["grid"]["file"] = c.file;
        writeFileAtomically(manifest, j.dump(2));
        const LoadedProject loaded = loadProject(manifest);
        ASSERT_EQ(loaded.warnings.size(), 1u);
        EXPECT_EQ(loaded.warnings[0].kind, ProjectWarning::Kind::BadHorizon);
        EXPECT_NE(loaded.warnings[0].message.find(c.message), std::string::npos)
            << loaded.warnings[0].message;
        EXPECT_EQ(loaded.state.horizons.size(), 1u);  // the other horizon loads
        EXPECT_EQ(loaded.state.unloadedHorizons.size(), 1u);
    }
    // A grid folder that is itself a link out of the project.
    auto j = original;
    writeFileAtomically(manifest, j.dump(2));
    fs::rename(manifest.parent_path() / "horizons", dir / "x" / "horizons");
    fs::create_directory_symlink(dir / "x" / "horizons", manifest.parent_path() / "horizons");
    const LoadedProject linked = loadProject(manifest);
    ASSERT_EQ(linked.warnings.size(), 2u);
    EXPECT_NE(linked.warnings[0].message.find("symbolic link"), std::string::npos)
        << linked.warnings[0].message;
}

// Issue "Daily-use defects" 3.6: sizes are checked before reading. A sparse 10 GB grid file, and
// a manifest padded with gigabytes of NUL bytes, are refused at once, without reading them.
TEST(Project, HugeGridsAndPaddedManifestsAreRefusedBeforeReading) {
    const fs::path dir = test::scratchDir();
    const fs::path manifest = dir / "p.penumbra";
    saveProject(manifest, test::richProjectState(manifest, 4));
    const auto j = nlohmann::json::parse(readTextFile(manifest));
    const fs::path grid = dir / j["horizons"][0]["grid"]["file"].get<std::string>();
    fs::resize_file(grid, uintmax_t(10) << 30);  // sparse: no disk, no time
    const LoadedProject loaded = loadProject(manifest);
    ASSERT_EQ(loaded.warnings.size(), 1u);
    EXPECT_NE(loaded.warnings[0].message.find("larger than the"), std::string::npos)
        << loaded.warnings[0].message;

    const fs::path padded = dir / "padded.penumbra";
    fs::copy_file(manifest, padded);
    fs::resize_file(padded, fs::file_size(padded) + 4096);
    EXPECT_NE(errorOf([&] { loadProject(padded); }).find("holds NUL bytes: not a text file"),
              std::string::npos);
    fs::resize_file(padded, uintmax_t(10) << 30);
    EXPECT_NE(errorOf([&] { loadProject(padded); }).find("larger than the 67108864 bytes"),
              std::string::npos);
}

}  // namespace
}  // namespace penumbra
