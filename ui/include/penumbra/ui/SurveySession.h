#pragma once

#include <QObject>

#include <cmath>

#include <array>
#include <map>
#include <memory>
#include <optional>

#include "penumbra/horizons/ArbitraryLine.h"
#include "penumbra/horizons/Horizon.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/project/Project.h"
#include "penumbra/render/Camera.h"
#include "penumbra/render/Scene.h"
#include "penumbra/scene/SceneBuilder.h"
#include "penumbra/scene/StreamedVolume.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/survey/Geodesy.h"
#include "penumbra/tf/TransferFunction.h"
#include "penumbra/ui/Export.h"

namespace penumbra::ui {

class JobRunner;

enum class SliceAxis { Inline = 0, Crossline = 1, Time = 2 };
PENUMBRA_WIDGETS_EXPORT const char* axisName(SliceAxis axis);

// A position in the survey in 0-based fractional indices (inline, crossline, sample).
struct SurveyPoint {
    double il = 0.0, xl = 0.0, z = 0.0;
};

// What the readout shows for a point: the nearest trace's line numbers and the nearest sample's
// Z and amplitude (the values of the data there), and the point's own map and geographic
// position (exact, between traces too).
struct PointReadout {
    int64_t inlineNumber = 0, crosslineNumber = 0;
    double z = 0;
    std::optional<float> amplitude;  // when the nearest sample is inside the volume
    XY xy;
    std::optional<LatLon> latLon;  // when the survey has a CRS
    std::string mgrs;
};

// The open survey and everything the views share: the current slice positions (0-based inline,
// crossline and sample indices), the point under the mouse in any view (OpendTect's mouse-cursor
// exchange), the transfer function and the render parameters. Every view observes this one object,
// so that they stay in step; every change goes through a setter that emits a signal.
///
/// Throws: no method throws penumbra::Error, the constructor and setters included, but for the
/// insertions and edits of horizons and lines, which refuse a grid of another survey or a line
/// that is not one (checkGridMatchesSurvey, checkLine). What can fail
/// later (a streamed survey's slice read, a damaged brick) is reported by a signal
/// (sliceFailed) and sliceFailure(), not thrown; out-of-range positions and indices are clamped
/// or ignored, as each comment says. Only std::bad_alloc can leave a method.
class PENUMBRA_WIDGETS_EXPORT SurveySession : public QObject {
    Q_OBJECT
  public:
    explicit SurveySession(Dataset dataset, QObject* parent = nullptr);
    ~SurveySession() override;

    const Dataset& dataset() const { return dataset_; }
    const Survey& survey() const { return dataset_.survey; }
    // The volume in memory; empty when the survey is streamed.
    const Volume& volume() const { return dataset_.volume; }
    const VolumeShape& shape() const { return dataset_.info.shape; }
    VoxelType voxelType() const { return dataset_.info.type; }

    // A survey too large for memory (or opened for streaming) is read brick by brick from its
    // store: the 3D view renders from a brick cache (StreamedVolume), the 2D views read their
    // slices from the store, showing the store's coarsest level until the full resolution has
    // been read. Horizon picking and tracking need the survey in memory.
    bool streamed() const { return streamed_ != nullptr; }
    const std::shared_ptr<StreamedVolume>& streamedVolume() const { return streamed_; }

    // The slice of `axis` at its current position, and the level of detail it shows (0: full
    // resolution). On a streamed survey a position not yet read shows the coarsest level's
    // preview (at once, from memory) while the slice is read in the background: first, where
    // level 0's slice crosses more than the preview budget of bricks, at the finest level within
    // it (intermediateSliceLevel), then at full resolution. sliceLoaded(axis) says when each has
    // arrived, sliceProgress how far the full resolution is, sliceFailed when a read failed.
    struct ShownSlice {
        Slice2D slice;
        int level = 0;
    };
    ShownSlice slice(SliceAxis axis);
    // The preview budget: kSlicePreviewBudget unless set.
    void setSlicePreviewBudget(uint64_t bytes) { slicePreviewBudget_ = bytes; }
    // Waits for the background slice reads (tests; the GUI thread then gets their results).
    void waitForSlices();
    const VolumeStatistics& statistics() const { return dataset_.info.statistics; }
    // The survey's CRS conversion, or null when it has none (X/Y only).
    const GeoReference* geoReference() const { return geo_.get(); }
    const std::string& crsProblem() const { return crsProblem_; }

    int index(SliceAxis axis) const { return position_[static_cast<int>(axis)]; }
    // Why the full resolution of the slice at the axis's current position could not be read
    // (a damaged brick of a streamed survey), or empty.
    QString sliceFailure(SliceAxis axis) const;
    int count(SliceAxis axis) const;
    void setIndex(SliceAxis axis, int index);

    // Symmetric amplitude clip for display: max(|P0.5|, |P99.5|), i.e. 0.5 % percentile clipping.
    double displayClip() const { return displayClip_; }
    double clipAtPercentile(double percentile) const;

    // How the 2D views and the 3D slice planes show amplitudes (kept with the project's view).
    const SectionDisplay& sectionDisplay() const { return sections_; }
    void setSectionDisplay(const SectionDisplay& display);
    // The ±amplitude that the colour map spans: the clip percentile's amplitude, or the amplitude
    // chosen in Amplitude mode.
    double sectionClip() const;

    // The point under the mouse, in whichever view it is; none when the mouse is elsewhere.
    const std::optional<SurveyPoint>& cursor() const { return cursor_; }
    void setCursor(std::optional<SurveyPoint> point, QObject* source);
    PointReadout readout(const SurveyPoint& point) const;

    const TransferFunction& transferFunction() const { return transfer_; }
    void setTransferFunction(const TransferFunction& tf);

    const render::RenderParams& renderParams() const { return params_; }
    void setRenderParams(const render::RenderParams& params);
    // Where the 3D view's light comes from (ProjectLight: fixed to the survey, or following the
    // view; the headlight unless set), and the direction a frame uses for it now: the allowed
    // direction nearest to it (effectiveLight), with its tilt and whether it had to be moved.
    const ProjectLight& light() const { return light_; }
    void setLight(const ProjectLight& light);  // emits lightChanged
    render::EffectiveLight effectiveLight() const { return effectiveLight(light_); }
    // The same for another light, from the current view (the dial's allowed suns).
    render::EffectiveLight effectiveLight(const ProjectLight& light) const;

    const render::Camera& camera() const { return camera_; }
    void setCamera(const render::Camera& camera);

    // The scene the 3D view renders: volume, transfer table, camera, parameters and (when
    // shown) the three slice planes at the current positions.
    // The session's view as the scene builder takes it (buildScene), and the scene it makes.
    ViewState viewState() const;
    render::Scene scene(render::Quality quality = render::Quality::Final) const;
    bool slicePlanesShown() const { return slicePlanesShown_; }
    void setSlicePlanesShown(bool shown);
    const render::VolumeView& volumeView() const { return view_; }
    // The 3D view's Z scale (vertical exaggeration): world units per sample, one per trace across.
    // The render step shrinks with it below 1, so that a squeezed volume is not undersampled.
    double verticalScale() const { return verticalScale_; }
    double defaultVerticalScale() const;
    void setVerticalScale(double scale);  // not finite or ≤ 0: the default; else [0.01, 100]

    // --- Horizons -----------------------------------------------------------------------------
    // Every horizon of the survey with how it is shown and tracked. Index order is the list order
    // of the horizons dock.
    struct HorizonEntry {
        Horizon horizon;
        bool visible = true;
        TrackerParams tracker;
        HorizonLine line;       // on the inline and crossline views
        uint64_t id = 0;        // stable identity across insertions and removals
        uint64_t revision = 0;  // bumped on every change of the horizon's grid or colour
    };
    using HorizonColouring = penumbra::HorizonColouring;  // ZValue: time or depth, by the survey

    int horizonCount() const { return static_cast<int>(horizons_.size()); }
    const HorizonEntry& horizonEntry(int index) const {
        return horizons_.at(static_cast<std::size_t>(index));
    }
    const Horizon& horizon(int index) const { return horizonEntry(index).horizon; }
    // Inserts at `index` (−1: at the end) and returns where it went; it becomes the active one.
    int insertHorizon(HorizonEntry entry, int index = -1);
    HorizonEntry takeHorizon(int index);
    void setHorizon(int index, Horizon horizon);  // grid, seeds, name, colour, event
    void setHorizonVisible(int index, bool visible);
    void setHorizonTracker(int index, const TrackerParams& params);
    void setHorizonLine(int index, const HorizonLine& line);  // emits horizonDisplayChanged
    int activeHorizon() const { return activeHorizon_; }
    void setActiveHorizon(int index);
    // A new, empty horizon named and coloured as the next in the list.
    HorizonEntry newHorizonEntry(const QString& name = {}) const;

    bool pickingEnabled() const { return picking_; }
    void setPickingEnabled(bool enabled);
    HorizonColouring horizonColouring() const { return colouring_; }
    void setHorizonColouring(HorizonColouring colouring);
    // One horizon as the 3D view and the base map colour it: heights in samples and a colour per
    // cell (RGB), by the colouring in effect (a streamed survey colours by Z). Cached: the same
    // object until the horizon, the colouring or (for amplitudes) the transfer function changes.
    using SurfaceData = HorizonSurface;
    std::shared_ptr<const SurfaceData> surfaceData(const HorizonEntry& entry) const;
    // Z of a horizon cell in samples (NaN where undefined).
    double horizonSample(int index, int64_t il, int64_t xl) const;

    // --- Arbitrary lines ------------------------------------------------------------------------
    // The survey's arbitrary lines (docs/lines.md), in the order of the line dock's list.
    int lineCount() const { return static_cast<int>(lines_.size()); }
    const ArbitraryLine& line(int index) const {
        return lines_.at(static_cast<std::size_t>(index));
    }
    // Inserts at `index` (−1: at the end) and returns where it went; it becomes the active one.
    // Throws penumbra::Error for a line checkLine refuses.
    int insertLine(ArbitraryLine line, int index = -1);
    ArbitraryLine takeLine(int index);
    void setLine(int index, ArbitraryLine line);  // nodes or name; throws like insertLine
    int activeLine() const { return activeLine_; }
    void setActiveLine(int index);  // −1: none
    // The section along a line: its traces and amplitudes (lineSection), cached until the line
    // changes. Null, with the reason in `why`, for a line outside the survey. On a streamed
    // survey the traces are read from the store on a job thread: null ("Reading …") until they
    // are, then lineSectionLoaded; a read that fails leaves the reason for that line.
    struct LineSection {
        LinePath path;
        Slice2D section;
    };
    std::shared_ptr<const LineSection> lineSection(int index, QString* why = nullptr) const;

  signals:
    void linesChanged();  // added, removed, renamed or moved
    void activeLineChanged(int index);
    void horizonsChanged();          // added, removed, renamed, recoloured or shown/hidden
    void horizonChanged(int index);  // its grid or seeds changed
    void activeHorizonChanged(int index);
    void pickingEnabledChanged(bool enabled);
    void horizonDisplayChanged();
    void positionChanged(penumbra::ui::SliceAxis axis, int index);
    void cursorChanged(QObject* source);
    void transferFunctionChanged();
    void renderParamsChanged();
    void lightChanged();
    void cameraChanged();
    void slicePlanesShownChanged(bool shown);
    void sectionDisplayChanged();
    void verticalScaleChanged();
    void sliceLoaded(penumbra::ui::SliceAxis axis);
    // How much of the full-resolution slice at the axis's current position has been read.
    void sliceProgress(penumbra::ui::SliceAxis axis, double fraction);
    void sliceFailed(const QString& message);
    // A streamed survey's line section was read (or failed), or its read moved on.
    void lineSectionLoaded();
    void lineSectionProgress(double fraction);

  private:
    Dataset dataset_;
    std::shared_ptr<StreamedVolume> streamed_;
    int coarsestLevel_ = 0;  // a streamed survey's, for the slice previews
    struct FullSlice {
        int index = -1;           // the position `slice` holds; −1: none
        int reading = -1;         // the position being read; −1: none
        uint64_t readNumber = 0;  // counts the reads begun, so that a stale one starts nothing
        Slice2D slice;
        int previewIndex = -1;  // the position `preview` holds (at `previewLevel`); −1: none
        int previewLevel = 0;
        Slice2D preview;
        int failedIndex = -1;  // the position whose full-resolution read failed, and why
        QString failure;
    };
    void readSlice(SliceAxis axis, int index, int level, uint64_t readNumber, bool replace);
    uint64_t slicePreviewBudget_ = kSlicePreviewBudget;
    std::array<FullSlice, 3> fullSlices_;
    std::array<JobRunner*, 3> sliceReads_{};  // children, one per axis
    std::unique_ptr<GeoReference> geo_;
    std::string crsProblem_;
    int position_[3] = {0, 0, 0};
    double displayClip_ = 1.0;
    mutable std::pair<double, double> clipCache_{std::nan(""), 1.0};  // percentile, its clip
    std::optional<SurveyPoint> cursor_;
    TransferFunction transfer_;
    render::RenderParams params_;
    render::Camera camera_;
    render::VolumeView view_;
    double verticalScale_ = 1.0;
    bool slicePlanesShown_ = true;
    SectionDisplay sections_;

    uint64_t nextRevision() { return ++revisionCounter_; }

    std::vector<HorizonEntry> horizons_;
    int activeHorizon_ = -1;
    bool picking_ = false;
    HorizonColouring colouring_ = HorizonColouring::ZValue;
    ProjectLight light_;
    uint64_t revisionCounter_ = 0;
    uint64_t nextId_ = 1;
    uint64_t transferRevision_ = 1;
    mutable std::map<uint64_t, std::shared_ptr<const SurfaceData>> surfaceCache_;
    std::vector<ArbitraryLine> lines_;
    int activeLine_ = -1;
    // Sections by line, with the line they were made for (a changed line makes a new one).
    mutable std::vector<std::pair<ArbitraryLine, std::shared_ptr<const LineSection>>> lineCache_;
    // A streamed survey's line reads: one at a time, the newest line's replacing the rest.
    void readLineSection(const ArbitraryLine& line, LinePath path);
    void keepLineSection(const ArbitraryLine& line,
                         std::shared_ptr<const LineSection> section) const;
    JobRunner* lineReads_ = nullptr;  // a child
    std::optional<ArbitraryLine> lineReading_, lineFailed_;
    QString lineFailure_;
    double lineReadFraction_ = 0.0;
};

}  // namespace penumbra::ui
