#pragma once

#include "penumbra/data/Export.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "penumbra/horizons/ArbitraryLine.h"
#include "penumbra/horizons/Horizon.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/survey/Survey.h"
#include "penumbra/tf/Colormaps.h"
#include "penumbra/tf/TransferFunction.h"

namespace penumbra {

// The manifest's schema. Version 1 is the first project format (one volume, one transfer
// function, no horizons, no layout); 2 has lists of volumes, transfer functions and horizons and
// the layout; 3 adds the light; 4 the arbitrary lines. Loading migrates step by step to the
// current version.
inline constexpr int kProjectSchemaVersion = 4;
inline constexpr const char* kProjectExtension = ".penumbra";

// A volume of the project. The path is stored relative to the project folder when the file lies
// inside it (so that the folder can be moved or copied), absolute otherwise.
struct PENUMBRA_DATA_EXPORT ProjectVolume {
    std::string name;
    std::filesystem::path path;  // as written in the manifest
    std::string sourceSegy;      // the SEG-Y it was imported from, for the record
    bool operator==(const ProjectVolume&) const = default;
};

// How a horizon's line is drawn on the inline and crossline views.
enum class LineStyle { Solid, Dashed, Dotted };
PENUMBRA_DATA_EXPORT const char* toString(LineStyle style);
struct PENUMBRA_DATA_EXPORT HorizonLine {
    double width = 2.0;  // pixels, [0.5, 8]; the active horizon's is 1 pixel wider
    LineStyle style = LineStyle::Solid;
    bool operator==(const HorizonLine&) const = default;
};

struct PENUMBRA_DATA_EXPORT ProjectHorizon {
    Horizon horizon;
    bool visible = true;
    TrackerParams tracker;  // what it was last tracked with
    HorizonLine line;
    bool operator==(const ProjectHorizon&) const = default;
};

// The 3D view's camera and the directional-occlusion parameters, in the renderer's terms but
// without depending on it (modules do not see the renderer).
struct PENUMBRA_DATA_EXPORT ProjectCamera {
    std::array<double, 3> target{0.0, 0.0, 0.0};
    double azimuthDegrees = 30.0, elevationDegrees = 25.0, distance = 3.0,
           fieldOfViewDegrees = 35.0;
    bool orthographic = false;
    double orthographicHeight = 2.0;
    bool operator==(const ProjectCamera&) const = default;
};

struct PENUMBRA_DATA_EXPORT ProjectRender {
    std::string shading = "do";  // "do" (directional occlusion) or "ea" (emission-absorption)
    double step = 1.0;
    int occlusionInterval = 1;
    double coneAngleDegrees = 30.0, absorption = 1.0, ambient = 1.0;
    bool earlyTermination = true;
    double horizonReveal = 0.5;  // how much of a horizon shows through the volume, [0, 1]
    bool operator==(const ProjectRender&) const = default;
};

// How the inline, crossline and time-slice views, and the 3D view's slice planes, show the
// amplitudes: one setting for the volume (a colour table belongs to the volume, as in Petrel
// and OpendTect), so that the same plane looks the same in 2D and in 3D.
enum class ClipMode { Percentile, Amplitude };
enum class SectionMode { Density, Wiggle, WiggleDensity };  // inline and crossline views
enum class TimeSliceOrientation { Map, Lines };  // north up like the base map, or IL down
PENUMBRA_DATA_EXPORT const char* toString(ClipMode mode);
PENUMBRA_DATA_EXPORT const char* toString(SectionMode mode);
PENUMBRA_DATA_EXPORT const char* toString(TimeSliceOrientation orientation);

struct PENUMBRA_DATA_EXPORT SectionDisplay {
    SeismicColormap colormap = SeismicColormap::RedWhiteBlue;
    ClipMode clipMode = ClipMode::Percentile;
    double clipPercentile = 0.5;  // symmetric clip at this percentile (and 100 − it), in [0, 49]
    double clipAmplitude = 0.0;   // ±this amplitude in Amplitude mode (> 0 once chosen)
    bool polarityReversed = false;
    SectionMode mode = SectionMode::Density;
    TimeSliceOrientation timeSliceOrientation = TimeSliceOrientation::Map;
    bool grid = false;  // line-number and Z grid over the views
    // Sections at a fixed scale (traces per cm across, Z units per cm down, at the screen's
    // resolution) instead of stretched to fill the view; the zoom multiplies either.
    bool fixedScale = false;
    double tracesPerCm = 10.0;
    double zPerCm = 100.0;
    bool operator==(const SectionDisplay&) const = default;
};

// How horizons are coloured in the 3D view and on the base map: by their Z (time or depth), or
// by the amplitude along them through the transfer function.
enum class HorizonColouring { ZValue, Amplitude };
PENUMBRA_DATA_EXPORT const char* toString(HorizonColouring colouring);

// Where the 3D view's light comes from (docs/renderer.md, "Light direction"). Fixed to the
// survey, as on a hill-shaded map: azimuth in degrees clockwise from grid north, elevation in
// degrees above the horizontal. Or following the view: azimuth to the right of and elevation
// above the viewer's direction, (0, 0) being the headlight.
enum class LightFrame { View, Survey };
PENUMBRA_DATA_EXPORT const char* toString(LightFrame frame);
struct PENUMBRA_DATA_EXPORT ProjectLight {
    LightFrame frame = LightFrame::View;
    double azimuthDegrees = 0.0;    // survey: [0, 360); view: [−180, 180]
    double elevationDegrees = 0.0;  // [−90, 90]
    bool headlight() const {
        return frame == LightFrame::View && azimuthDegrees == 0.0 && elevationDegrees == 0.0;
    }
    bool operator==(const ProjectLight&) const = default;
};

// How the survey is looked at, as the scene builder (modules/scene, buildScene) turns it into a
// frame: the workspace's 3D view, `penumbra render --project` and a host's DoView alike. Plain
// data, no Qt; the project file stores it under "view".
struct PENUMBRA_DATA_EXPORT ViewState {
    SectionDisplay sections;
    std::array<int, 3> slices{0, 0, 0};  // 0-based inline, crossline and sample indices
    bool slicePlanesShown = true;
    double verticalScale =
        0.0;  // 3D view Z scale (world units per sample); 0: the survey's default
    ProjectCamera camera;
    ProjectRender render;
    int activeTransferFunction = 0;
    int activeHorizon = -1;
    int activeLine = -1;  // the arbitrary line its dock shows; −1: none
    HorizonColouring horizonColouring = HorizonColouring::ZValue;
    ProjectLight light;  // the headlight unless set
    bool operator==(const ViewState&) const = default;
};

// The view state and the host window's layout around it.
struct PENUMBRA_DATA_EXPORT ProjectView : ViewState {
    std::string windowGeometry;  // QMainWindow::saveGeometry, base64
    std::string dockState;       // QMainWindow::saveState, base64
    bool operator==(const ProjectView&) const = default;
};

struct PENUMBRA_DATA_EXPORT ProjectState {
    std::string name;
    Survey survey;
    std::vector<ProjectVolume> volumes;
    int activeVolume = 0;
    std::vector<TransferFunction> transferFunctions;
    std::vector<ProjectHorizon> horizons;
    std::vector<ArbitraryLine> lines;
    ProjectView view;
    // Horizon entries that could not be loaded (damaged or mismatched grid files), kept verbatim
    // and written back on save so that their files are never deleted.
    std::vector<std::string> unloadedHorizons;
    bool operator==(const ProjectState&) const = default;
};

// Where the files of a project live: <folder>/<name>.penumbra with volumes/ and horizons/ beside.
PENUMBRA_DATA_EXPORT std::filesystem::path projectFolder(const std::filesystem::path& manifest);
PENUMBRA_DATA_EXPORT std::filesystem::path recoveryPath(
    const std::filesystem::path& manifest);  // <folder>/.<name>.penumbra.recovery
PENUMBRA_DATA_EXPORT std::filesystem::path lockPath(
    const std::filesystem::path& manifest);  // <folder>/.<name>.penumbra.lock

// The absolute location of a project volume.
PENUMBRA_DATA_EXPORT std::filesystem::path resolveVolumePath(const std::filesystem::path& manifest,
                                                             const ProjectVolume& volume);
// The manifest form of a path: relative to the project folder when inside it.
PENUMBRA_DATA_EXPORT std::filesystem::path manifestVolumePath(const std::filesystem::path& manifest,
                                                              const std::filesystem::path& file);

// Steps of a save, reported to an optional observer (the crash-safety test kills saves at each).
enum class SavePhase { HorizonData, Manifest, Cleanup, Done };
using SaveObserver = std::function<void(SavePhase)>;

// Saves atomically: new horizon grids go to content-addressed files first (fsynced), then the
// manifest is replaced in one rename, then files no longer referenced (by the manifest or a
// recovery file) are removed. A save interrupted anywhere leaves the old project or the new one.
// Throws penumbra::Error naming the file (e.g. "No space left on device"); the old project is
// then intact.
PENUMBRA_DATA_EXPORT void saveProject(const std::filesystem::path& manifest,
                                      const ProjectState& state, const SaveObserver& observer = {});

// Writes the recovery file (same format as the manifest, horizon data beside it).
PENUMBRA_DATA_EXPORT void saveRecovery(const std::filesystem::path& manifest,
                                       const ProjectState& state);
PENUMBRA_DATA_EXPORT void removeRecovery(const std::filesystem::path& manifest);
// A recovery file newer than the manifest: the work of a session that did not end cleanly.
PENUMBRA_DATA_EXPORT bool hasRecovery(const std::filesystem::path& manifest);

// Problems that do not stop a project from loading.
struct PENUMBRA_DATA_EXPORT ProjectWarning {
    enum class Kind { MissingVolume, BadHorizon, BadTransferFunction, Other };
    Kind kind = Kind::Other;
    std::string message;  // names the file and the problem
    int index = -1;       // the volume, horizon or TF concerned
};

struct PENUMBRA_DATA_EXPORT LoadedProject {
    ProjectState state;
    std::vector<ProjectWarning> warnings;
    int migratedFrom = kProjectSchemaVersion;  // the schema version found on disk
    std::vector<bool> volumeMissing;           // per volume
};

// Loads a manifest (or a recovery file: `from`, with paths resolved against `manifest`). Throws
// penumbra::Error naming the file for a missing, corrupt or truncated manifest, or one of a newer
// schema. A missing volume, a damaged horizon grid or one that does not match the survey is a
// warning: the rest loads.
PENUMBRA_DATA_EXPORT LoadedProject loadProject(const std::filesystem::path& manifest);
PENUMBRA_DATA_EXPORT LoadedProject loadRecovery(const std::filesystem::path& manifest);

// Parses manifest text (for tests and the fuzzer); files it references are looked up beside
// `manifest`.
PENUMBRA_DATA_EXPORT LoadedProject parseProject(const std::string& text,
                                                const std::filesystem::path& manifest);

}  // namespace penumbra
