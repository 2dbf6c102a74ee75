#include "penumbra/ui/SurveySession.h"

#include <QElapsedTimer>
#include <QLoggingCategory>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "jobs/JobRunner.h"
#include "penumbra/core/Error.h"
#include "penumbra/scene/ProjectScene.h"
#include "penumbra/scene/RenderScene.h"
#include "penumbra/store/BrickCache.h"

namespace penumbra::ui {

// Debug: how long each streamed slice took from its request to the view (off by default; on with
// QT_LOGGING_RULES="penumbra.session.debug=true").
Q_LOGGING_CATEGORY(lcSession, "penumbra.session", QtInfoMsg)

const char* axisName(SliceAxis axis) {
    switch (axis) {
        case SliceAxis::Inline:
            return "inline";
        case SliceAxis::Crossline:
            return "crossline";
        case SliceAxis::Time:
            return "time";
    }
    return "";
}

SurveySession::SurveySession(Dataset dataset, QObject* parent)
    : QObject(parent), dataset_(std::move(dataset)) {
    const VolumeShape s = shape();
    if (isStreamed(dataset_)) {
        // The brick cache's budget as `penumbra render --stream`'s (the slices are read whole,
        // outside it).
        streamed_ =
            std::make_shared<StreamedVolume>(dataset_.store, StreamedVolume::defaultBudget());
        coarsestLevel_ = static_cast<int>(dataset_.store->layout().levels.size()) - 1;
        for (std::size_t a = 0; a < sliceReads_.size(); ++a) {
            sliceReads_[a] = new JobRunner(this);
            // A read that fails (a damaged brick) ends the wait for it: the view says why instead
            // of "loading" for ever.
            connect(sliceReads_[a], &JobRunner::failed, this, [this, a](const QString& message) {
                FullSlice& f = fullSlices_[a];
                f.failedIndex = f.reading >= 0 ? f.reading : position_[a];
                f.failure = message;
                f.reading = -1;
                emit sliceFailed(message);
                emit sliceLoaded(static_cast<SliceAxis>(a));
            });
        }
    }
    if (streamed_) {
        lineReads_ = new JobRunner(this);
        connect(lineReads_, &JobRunner::failed, this, [this](const QString& message) {
            lineFailed_ = lineReading_;
            lineFailure_ = message;
            lineReading_.reset();
            emit lineSectionLoaded();
        });
        connect(lineReads_, &JobRunner::progress, this, [this](double fraction) {
            lineReadFraction_ = fraction;
            emit lineSectionProgress(fraction);
        });
    }
    position_[0] = static_cast<int>(s.inlines / 2);
    position_[1] = static_cast<int>(s.crosslines / 2);
    position_[2] = static_cast<int>(s.samples / 2);
    displayClip_ = symmetricClip(dataset_.info.statistics);
    if (dataset_.survey.epsg) {
        try {
            geo_ = std::make_unique<GeoReference>(*dataset_.survey.epsg);
        } catch (const Error& e) {
            crsProblem_ = e.what();  // shown in the readout; X/Y still work
        }
    }
    transfer_ = defaultTransferFunction(dataset_);
    verticalScale_ = defaultVerticalScale();
    view_ = streamed_ ? streamed_->view(static_cast<float>(verticalScale_))
                      : penumbra::volumeView(dataset_.volume, static_cast<float>(verticalScale_));
    camera_ = framingCamera(view_, 120.0f, 40.0f);
    params_.surfaceReveal = 0.5f;  // horizons show through the default (dense) volume
}

SurveySession::~SurveySession() {
    delete lineReads_;  // waits for a read under way; nothing more is delivered
    lineReads_ = nullptr;
    for (JobRunner*& runner : sliceReads_) {
        delete runner;  // waits for a read under way; nothing more is delivered
        runner = nullptr;
    }
}

int SurveySession::count(SliceAxis axis) const {
    const VolumeShape s = shape();
    switch (axis) {
        case SliceAxis::Inline:
            return static_cast<int>(s.inlines);
        case SliceAxis::Crossline:
            return static_cast<int>(s.crosslines);
        case SliceAxis::Time:
            return static_cast<int>(s.samples);
    }
    return 0;
}

void SurveySession::setIndex(SliceAxis axis, int index) {
    index = std::clamp(index, 0, count(axis) - 1);
    int& slot = position_[static_cast<int>(axis)];
    if (slot == index) return;
    slot = index;
    emit positionChanged(axis, index);
}

double SurveySession::clipAtPercentile(double percentile) const {
    // Asked at every layout of a slice view (its colour bar's labels): the histogram walk is
    // done once per percentile, not per call (it was 41 % of opening a project of 1000 horizons).
    if (!(clipCache_.first == percentile))
        clipCache_ = {percentile, symmetricClip(dataset_.info.statistics, percentile)};
    return clipCache_.second;
}

void SurveySession::setSectionDisplay(const SectionDisplay& display) {
    SectionDisplay d = display;
    d.clipPercentile = std::isfinite(d.clipPercentile) ? std::clamp(d.clipPercentile, 0.0, 49.0)
                                                       : sections_.clipPercentile;
    if (!(d.clipAmplitude >= 0.0) || !std::isfinite(d.clipAmplitude))
        d.clipAmplitude = sections_.clipAmplitude;
    if (d == sections_) return;
    sections_ = d;
    emit sectionDisplayChanged();
}

double SurveySession::sectionClip() const {
    return penumbra::sectionClip(sections_, clipAtPercentile(sections_.clipPercentile));
}

double SurveySession::defaultVerticalScale() const {
    return penumbra::defaultVerticalScale(shape());
}

void SurveySession::setVerticalScale(double scale) {
    scale = resolvedVerticalScale(shape(), scale);  // the scene builder's rule
    if (scale == verticalScale_) return;
    verticalScale_ = scale;
    view_ = streamed_ ? streamed_->view(static_cast<float>(scale))
                      : penumbra::volumeView(dataset_.volume, static_cast<float>(scale));
    // The camera frames the taller or flatter box from the same direction: kept where it was,
    // the volume left the view until Ctrl+0.
    camera_ = framingCamera(view_, camera_);
    emit verticalScaleChanged();
    emit cameraChanged();
}

void SurveySession::setCursor(std::optional<SurveyPoint> point, QObject* source) {
    cursor_ = point;
    emit cursorChanged(source);
}

PointReadout SurveySession::readout(const SurveyPoint& p) const {
    PointReadout r;
    const Survey& s = dataset_.survey;
    const int64_t il = std::lround(p.il), xl = std::lround(p.xl), z = std::lround(p.z);
    r.inlineNumber = std::llround(s.inlines.lineAt(static_cast<double>(il)));
    r.crosslineNumber = std::llround(s.crosslines.lineAt(static_cast<double>(xl)));
    r.z = s.z.valueAt(static_cast<double>(z));
    if (dataset_.volume.contains(il, xl, z)) r.amplitude = dataset_.volume.amplitude(il, xl, z);
    if (streamed_ && il >= 0 && xl >= 0 && z >= 0 && il < shape().inlines &&
        xl < shape().crosslines && z < shape().samples) {
        // Streamed: the amplitude where the point lies on a full-resolution slice read already
        // (a 2D view's cursor always does); a preview's coarse value would mislead.
        const int64_t at[3] = {il, xl, z};
        for (int a = 0; a < 3 && !r.amplitude; ++a) {
            const FullSlice& f = fullSlices_[static_cast<std::size_t>(a)];
            if (f.index < 0 || f.index != at[a]) continue;
            const int64_t column = a == 1 ? il : xl, row = a == 2 ? il : z;
            r.amplitude = f.slice.at(column, row);
        }
    }
    r.xy = s.transform.toXY(s.inlines.lineAt(p.il), s.crosslines.lineAt(p.xl));
    if (geo_) {
        try {
            r.latLon = geo_->toWgs84(r.xy);
            r.mgrs = toMgrs(*r.latLon);
        } catch (const Error&) {
            r.latLon.reset();
        }
    }
    return r;
}

void SurveySession::setTransferFunction(const TransferFunction& tf) {
    if (tf == transfer_) return;
    transfer_ = tf;
    ++transferRevision_;  // amplitude-coloured horizons follow the TF's colours
    emit transferFunctionChanged();
}

void SurveySession::setRenderParams(const render::RenderParams& params) {
    params_ = params;
    emit renderParamsChanged();
}

void SurveySession::setCamera(const render::Camera& camera) {
    camera_ = camera;
    emit cameraChanged();
}

ViewState SurveySession::viewState() const {
    ViewState v;
    v.sections = sections_;
    v.slices = {position_[0], position_[1], position_[2]};
    v.slicePlanesShown = slicePlanesShown_;
    v.verticalScale = verticalScale_;
    v.camera = fromCamera(camera_);
    v.render = fromRenderParams(params_);
    v.activeHorizon = activeHorizon_;
    v.activeLine = activeLine_;
    v.horizonColouring = colouring_;
    v.light = light_;
    return v;
}

render::Scene SurveySession::scene(render::Quality quality) const {
    SceneSource source;
    source.dataset = &dataset_;
    source.streamed = streamed_.get();
    source.transfer = &transfer_;
    for (const HorizonEntry& entry : horizons_)
        source.horizons.push_back({&entry.horizon, entry.visible});
    source.surface = [this](int i) { return surfaceData(horizons_[static_cast<std::size_t>(i)]); };
    if (activeLine_ >= 0) source.line = &lines_[static_cast<std::size_t>(activeLine_)];
    return buildScene(source, viewState(), params_, quality);
}

SurveySession::ShownSlice SurveySession::slice(SliceAxis axis) {
    const int a = static_cast<int>(axis);
    const int index = position_[a];
    if (!streamed_) {
        const Volume& v = dataset_.volume;
        return {axis == SliceAxis::Inline      ? v.inlineSlice(index)
                : axis == SliceAxis::Crossline ? v.crosslineSlice(index)
                                               : v.timeSlice(index),
                0};
    }
    FullSlice& full = fullSlices_[static_cast<std::size_t>(a)];
    if (full.index == index) return {full.slice, 0};
    // A position whose read failed is not read again (the view says why): its file is damaged.
    if (full.reading != index && full.failedIndex != index) {
        // A newer position replaces the reads of this one: one not begun is dropped, one under
        // way is cancelled at its next brick layer (and one that finishes first is kept, but
        // starts nothing more).
        full.reading = index;
        const auto step = intermediateSliceLevel(dataset_.store->layout(), a, slicePreviewBudget_);
        readSlice(axis, index, step.value_or(0), ++full.readNumber, true);
    }
    if (full.previewIndex == index) return {full.preview, full.previewLevel};
    return {previewSlice(streamed_->coarsestLevel(), coarsestLevel_, a, index, shape()),
            coarsestLevel_};
}

void SurveySession::readSlice(SliceAxis axis, int index, int level, uint64_t readNumber,
                              bool replace) {
    const int a = static_cast<int>(axis);
    std::shared_ptr<const VolumeStore> store = dataset_.store;
    const VolumeShape full = shape();
    QElapsedTimer requested;
    requested.start();
    JobRunner::Work work = [this, store, full, axis, a, index, level, readNumber,
                            requested](const ProgressCallback& progress) -> std::function<void()> {
        // Cancellable between brick layers: a newer position need not wait for this read. Level
        // 0's progress goes to the view, queued to the session (dropped if it is gone by then).
        const ProgressCallback layers = [this, &progress, axis, a, index, level](double fraction) {
            if (level == 0)
                QMetaObject::invokeMethod(
                    this,
                    [this, axis, a, index, fraction] {
                        if (position_[a] == index) emit sliceProgress(axis, fraction);
                    },
                    Qt::QueuedConnection);
            return progress(fraction);
        };
        auto slice =
            std::make_shared<Slice2D>(store->slice(level, a, int64_t(index) >> level, layers));
        if (level > 0) *slice = upsampledSlice(*slice, level, a, full);
        return [this, axis, a, index, level, readNumber, slice, requested] {
            qCDebug(lcSession).noquote() << "level" << level << axisName(axis) << "slice" << index
                                         << "after" << requested.elapsed() << "ms";
            FullSlice& f = fullSlices_[static_cast<std::size_t>(a)];
            const bool current = f.readNumber == readNumber;
            if (level == 0) {
                if (current) f.reading = -1;
                f.index = index;
                f.slice = std::move(*slice);
            } else {
                f.previewIndex = index;
                f.previewLevel = level;
                f.preview = std::move(*slice);
                if (current) readSlice(axis, index, 0, readNumber, false);
            }
            if (position_[a] == index) emit sliceLoaded(axis);
        };
    };
    JobRunner* runner = sliceReads_[static_cast<std::size_t>(a)];
    if (replace)
        runner->replace(std::move(work));
    else
        runner->start(std::move(work));
}

QString SurveySession::sliceFailure(SliceAxis axis) const {
    const FullSlice& f = fullSlices_[static_cast<std::size_t>(axis)];
    return f.failedIndex == index(axis) ? f.failure : QString();
}

void SurveySession::waitForSlices() {
    for (JobRunner* runner : sliceReads_)
        if (runner) runner->wait();
}

// --- Horizons ------------------------------------------------------------------------------------

std::shared_ptr<const SurveySession::SurfaceData> SurveySession::surfaceData(
    const HorizonEntry& entry) const {
    const uint64_t key =
        entry.revision * 4 + (colouring_ == HorizonColouring::Amplitude ? 1 : 0) +
        (colouring_ == HorizonColouring::Amplitude ? transferRevision_ * 1000003ull : 0);
    const auto it = surfaceCache_.find(entry.id);
    if (it != surfaceCache_.end() && it->second->key == key) return it->second;
    auto data = makeHorizonSurface(entry.horizon.grid, dataset_, streamed_ != nullptr, colouring_,
                                   transfer_, key);
    surfaceCache_[entry.id] = data;
    return data;
}

SurveySession::HorizonEntry SurveySession::newHorizonEntry(const QString& name) const {
    HorizonEntry entry;
    const int n = horizonCount();
    QString chosen = name;
    for (int k = n + 1; chosen.isEmpty(); ++k) {
        const QString candidate = QStringLiteral("Horizon %1").arg(k);
        bool taken = false;
        for (const auto& h : horizons_)
            taken = taken || QString::fromStdString(h.horizon.name) == candidate;
        if (!taken) chosen = candidate;
    }
    entry.horizon = makeHorizon(dataset_.survey, chosen.toStdString());
    entry.horizon.colour = horizonPalette(n);
    return entry;
}

int SurveySession::insertHorizon(HorizonEntry entry, int index) {
    checkGridMatchesSurvey(entry.horizon.grid, dataset_.survey,
                           "horizon '" + entry.horizon.name + "'");
    if (index < 0 || index > horizonCount()) index = horizonCount();
    if (entry.id == 0) entry.id = nextId_++;
    entry.revision = nextRevision();
    horizons_.insert(horizons_.begin() + index, std::move(entry));
    emit horizonsChanged();
    setActiveHorizon(index);
    return index;
}

SurveySession::HorizonEntry SurveySession::takeHorizon(int index) {
    HorizonEntry entry = horizons_.at(static_cast<std::size_t>(index));
    horizons_.erase(horizons_.begin() + index);
    surfaceCache_.erase(entry.id);
    if (activeHorizon_ >= horizonCount()) activeHorizon_ = horizonCount() - 1;
    emit horizonsChanged();
    emit activeHorizonChanged(activeHorizon_);
    return entry;
}

void SurveySession::setHorizon(int index, Horizon horizon) {
    HorizonEntry& entry = horizons_.at(static_cast<std::size_t>(index));
    checkGridMatchesSurvey(horizon.grid, dataset_.survey, "horizon '" + horizon.name + "'");
    const bool listChanged =
        horizon.name != entry.horizon.name || horizon.colour != entry.horizon.colour;
    entry.horizon = std::move(horizon);
    entry.revision = nextRevision();
    if (listChanged) emit horizonsChanged();
    emit horizonChanged(index);
}

void SurveySession::setHorizonVisible(int index, bool visible) {
    HorizonEntry& entry = horizons_.at(static_cast<std::size_t>(index));
    if (entry.visible == visible) return;
    entry.visible = visible;
    emit horizonsChanged();
}

void SurveySession::setHorizonTracker(int index, const TrackerParams& params) {
    horizons_.at(static_cast<std::size_t>(index)).tracker = params;
}

void SurveySession::setHorizonLine(int index, const HorizonLine& line) {
    HorizonEntry& entry = horizons_.at(static_cast<std::size_t>(index));
    HorizonLine l = line;
    l.width = std::isfinite(l.width) ? std::clamp(l.width, 0.5, 8.0) : entry.line.width;
    if (l == entry.line) return;
    entry.line = l;
    emit horizonDisplayChanged();
}

void SurveySession::setActiveHorizon(int index) {
    if (index < -1 || index >= horizonCount()) index = -1;
    if (index == activeHorizon_) return;
    activeHorizon_ = index;
    emit activeHorizonChanged(index);
}

int SurveySession::insertLine(ArbitraryLine line, int index) {
    checkLine(line, "line '" + line.name + "'");
    if (index < 0 || index > lineCount()) index = lineCount();
    lines_.insert(lines_.begin() + index, std::move(line));
    emit linesChanged();
    activeLine_ = -1;  // the indices moved: always announce the new active one
    setActiveLine(index);
    return index;
}

ArbitraryLine SurveySession::takeLine(int index) {
    ArbitraryLine line = lines_.at(static_cast<std::size_t>(index));
    lines_.erase(lines_.begin() + index);
    // The chosen line stays chosen when one before it goes.
    if (index < activeLine_) --activeLine_;
    if (activeLine_ >= lineCount()) activeLine_ = lineCount() - 1;
    emit linesChanged();
    emit activeLineChanged(activeLine_);
    return line;
}

void SurveySession::setLine(int index, ArbitraryLine line) {
    checkLine(line, "line '" + line.name + "'");
    lines_.at(static_cast<std::size_t>(index)) = std::move(line);
    emit linesChanged();
}

void SurveySession::setActiveLine(int index) {
    if (index < -1 || index >= lineCount()) index = -1;
    if (index == activeLine_) return;
    activeLine_ = index;
    emit activeLineChanged(index);
}

std::shared_ptr<const SurveySession::LineSection> SurveySession::lineSection(int index,
                                                                             QString* why) const {
    if (index < 0 || index >= lineCount()) return nullptr;
    const ArbitraryLine& line = lines_[static_cast<std::size_t>(index)];
    for (const auto& [cached, section] : lineCache_)
        if (cached == line) return section;
    LinePath path;
    try {
        path = linePath(dataset_.survey, line);
    } catch (const Error& e) {
        if (why) *why = QString::fromStdString(e.what());
        return nullptr;
    }
    if (streamed_) {
        if (lineFailed_ == line) {
            if (why) *why = tr("This line's traces could not be read: %1").arg(lineFailure_);
            return nullptr;
        }
        const auto traces = static_cast<qlonglong>(path.traces.size());
        if (lineReading_ != line)
            const_cast<SurveySession*>(this)->readLineSection(line, std::move(path));
        if (why)
            *why = tr("Reading the line's %1 traces from %2… %3 %")
                       .arg(traces)
                       .arg(QString::fromStdString(dataset_.store->path().filename().string()))
                       .arg(static_cast<int>(std::lround(100.0 * lineReadFraction_)));
        return nullptr;
    }
    auto made = std::make_shared<LineSection>();
    made->path = std::move(path);
    made->section = penumbra::lineSection(dataset_.volume, made->path);
    keepLineSection(line, made);
    return made;
}

void SurveySession::keepLineSection(const ArbitraryLine& line,
                                    std::shared_ptr<const LineSection> section) const {
    // A few lines' sections: the interpreter flips between them.
    if (lineCache_.size() >= 4) lineCache_.erase(lineCache_.begin());
    lineCache_.emplace_back(line, std::move(section));
}

void SurveySession::readLineSection(const ArbitraryLine& line, LinePath path) {
    lineReading_ = line;
    lineReadFraction_ = 0.0;
    std::shared_ptr<const VolumeStore> store = dataset_.store;
    const VolumeShape shape = this->shape();
    JobRunner::Work work = [this, store, shape, line, path = std::move(path)](
                               const ProgressCallback& progress) mutable -> std::function<void()> {
        // Neighbouring traces of the line share bricks: a cache of its own, so that each brick
        // is read once and the 3D view's cache is left as it is.
        const BrickCache bricks(store, std::size_t{256} << 20);
        auto made = std::make_shared<LineSection>();
        made->section = penumbra::lineSection(
            shape, path,
            [&](int64_t il, int64_t xl, float* out) { bricks.readTrace(0, il, xl, out); },
            progress);
        made->path = std::move(path);
        return [this, line, made] {
            keepLineSection(line, made);
            if (lineReading_ == line) lineReading_.reset();
            emit lineSectionLoaded();
        };
    };
    lineReads_->replace(std::move(work));
}

void SurveySession::setPickingEnabled(bool enabled) {
    if (picking_ == enabled) return;
    picking_ = enabled;
    emit pickingEnabledChanged(enabled);
}

void SurveySession::setLight(const ProjectLight& light) {
    if (light_ == light) return;
    light_ = light;
    emit lightChanged();
}

render::EffectiveLight SurveySession::effectiveLight(const ProjectLight& light) const {
    return render::effectiveLight(lightDirection(light, camera_, view_, survey()),
                                  params_.coneAngleDegrees);
}

void SurveySession::setHorizonColouring(HorizonColouring colouring) {
    if (colouring_ == colouring) return;
    colouring_ = colouring;
    emit horizonDisplayChanged();
}

double SurveySession::horizonSample(int index, int64_t il, int64_t xl) const {
    const HorizonGrid& g = horizon(index).grid;
    if (!g.contains(il, xl) || !g.defined(il, xl)) return std::numeric_limits<double>::quiet_NaN();
    return dataset_.survey.z.indexOf(g.at(il, xl));
}

void SurveySession::setSlicePlanesShown(bool shown) {
    if (shown == slicePlanesShown_) return;
    slicePlanesShown_ = shown;
    emit slicePlanesShownChanged(shown);
}

}  // namespace penumbra::ui
