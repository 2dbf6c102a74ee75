// The workspace's models on their own, without a window: the horizon list and the transfer
// function's opacity points, each watched by QAbstractItemModelTester (which fails the test on any
// broken model invariant) while the session they show changes under them; and the undo commands.
#include <QAbstractItemModelTester>
#include <QColor>
#include <QSignalSpy>
#include <QUndoStack>
#include <QtTest>

#include "QtTestSupport.h"
#include "commands/Commands.h"
#include "models/HorizonListModel.h"
#include "models/HorizonPicking.h"
#include "models/HorizonTracking.h"
#include "models/OpacityPointsModel.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/render/CpuRenderer.h"
#include "penumbra/seismic/Dataset.h"
#include "penumbra/store/Hdf5Store.h"

#include <algorithm>
#include <condition_variable>
#include <cstring>
#include <map>
#include <mutex>

using namespace penumbra;
using namespace penumbra::ui;

namespace {

// A store that is another's, but for what a test changes of its reads.
class ForwardingStore : public VolumeStore {
  public:
    explicit ForwardingStore(std::shared_ptr<const VolumeStore> inner) : inner_(std::move(inner)) {}
    const std::filesystem::path& path() const override { return inner_->path(); }
    const StoreLayout& layout() const override { return inner_->layout(); }
    const VolumeStatistics& statistics() const override { return inner_->statistics(); }
    const Survey& survey() const override { return inner_->survey(); }
    void read(int level, const VoxelBox& box, std::byte* out) const override {
        inner_->read(level, box, out);
    }

  protected:
    std::shared_ptr<const VolumeStore> inner_;
};

// A store whose level-0 time-slice reads wait, a brick layer each, until opened, and count the
// layers asked for per sample: a slice read under way, held where a test wants it.
class GatedStore final : public ForwardingStore {
  public:
    using ForwardingStore::ForwardingStore;
    void read(int level, const VoxelBox& box, std::byte* out) const override {
        if (level == 0 && box.size[2] == 1) {
            std::unique_lock lock(mutex_);
            ++layers_[box.begin[2]];
            changed_.notify_all();
            changed_.wait(lock, [this] { return open_; });
        }
        inner_->read(level, box, out);
    }
    void waitForLayer(int64_t sample) const {
        std::unique_lock lock(mutex_);
        changed_.wait(lock, [&] { return layers_.count(sample) > 0; });
    }
    void open() const {
        std::lock_guard lock(mutex_);
        open_ = true;
        changed_.notify_all();
    }
    int layers(int64_t sample) const {
        std::lock_guard lock(mutex_);
        const auto it = layers_.find(sample);
        return it == layers_.end() ? 0 : it->second;
    }

  private:
    mutable std::mutex mutex_;
    mutable std::condition_variable changed_;
    mutable std::map<int64_t, int> layers_;
    mutable bool open_ = false;
};

// A store whose level-0 reads fail, as a damaged file's do (its coarser levels read).
class DamagedStore final : public ForwardingStore {
  public:
    using ForwardingStore::ForwardingStore;
    void read(int level, const VoxelBox& box, std::byte* out) const override {
        if (level == 0) throw Error(path().string(), "brick (0, 0, 0) is damaged");
        inner_->read(level, box, out);
    }
};

// A synthetic survey written as a store of 16³ bricks, for the streamed sessions below.
std::filesystem::path syntheticStore(const char* name, VolumeShape shape, uint64_t seed) {
    const auto folder = test::qtScratchDir(name) / "store";
    SyntheticSpec spec;
    spec.shape = shape;
    spec.seed = seed;
    SyntheticOutput output;
    output.store = true;
    output.storeOptions.brickSize = 16;
    writeSyntheticDataset(SyntheticModel(spec), folder, output);
    return folder;
}

}  // namespace

class ModelsTest : public QObject {
    Q_OBJECT
  private slots:
    void initTestCase() {
        dataset_ = test::makeSyntheticDataset(test::qtScratchDir("models") / "synth", 24, 20, 40);
    }

    void horizonListFollowsTheSession() {
        SurveySession session(openDataset(dataset_));
        HorizonListModel model(&session);
        QAbstractItemModelTester tester(&model,
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        QCOMPARE(model.rowCount(), 0);
        for (int k = 0; k < 3; ++k) {
            SurveySession::HorizonEntry entry;
            entry.horizon =
                makeHorizon(session.survey(), "H" + std::to_string(k), HorizonEvent::Peak);
            entry.horizon.colour = {10, 20, static_cast<uint8_t>(30 + k)};
            session.insertHorizon(std::move(entry));
        }
        QCOMPARE(model.rowCount(), 3);
        QCOMPARE(model.data(model.index(1), Qt::DisplayRole).toString(), QStringLiteral("H1"));
        QCOMPARE(model.data(model.index(2), Qt::DecorationRole).value<QColor>(),
                 QColor(10, 20, 32));
        // Unchecking hides it in the session; renaming goes to the rename hook (an undo command in
        // the workspace), and an empty name is refused.
        QVERIFY(model.setData(model.index(0), Qt::Unchecked, Qt::CheckStateRole));
        QVERIFY(!session.horizonEntry(0).visible);
        QCOMPARE(model.data(model.index(0), Qt::CheckStateRole).toInt(), int(Qt::Unchecked));
        QString renamed;
        int renamedRow = -1;
        model.rename = [&](int row, const QString& name) { renamedRow = row, renamed = name; };
        QVERIFY(model.setData(model.index(2), QStringLiteral("  Top chalk "), Qt::EditRole));
        QCOMPARE(renamedRow, 2);
        QCOMPARE(renamed, QStringLiteral("Top chalk"));
        QVERIFY(!model.setData(model.index(2), QStringLiteral("   "), Qt::EditRole));
        // The tooltip names the coverage.
        QVERIFY(model.data(model.index(1), Qt::ToolTipRole)
                    .toString()
                    .contains(QStringLiteral("of 480 traces")));
        session.takeHorizon(1);
        QCOMPARE(model.rowCount(), 2);
        QCOMPARE(model.data(model.index(1), Qt::DisplayRole).toString(), QStringLiteral("H2"));
    }

    // The session's arbitrary lines: an insertion chooses the new line, a removal before the
    // chosen one keeps it chosen, a line that is not one is refused and changes nothing.
    void linesKeepTheChosenOneAcrossRemovals() {
        SurveySession session(openDataset(dataset_));
        const Survey& s = session.survey();
        auto line = [&](const char* name, double il) {
            return ArbitraryLine{name,
                                 {{s.inlines.lineAt(il), s.crosslines.lineAt(0)},
                                  {s.inlines.lineAt(il), s.crosslines.lineAt(5)}}};
        };
        QSignalSpy chosen(&session, &SurveySession::activeLineChanged);
        session.insertLine(line("A", 1));
        session.insertLine(line("B", 2));
        session.insertLine(line("C", 3));
        QCOMPARE(session.activeLine(), 2);
        QCOMPARE(chosen.count(), 3);
        session.setActiveLine(1);
        session.takeLine(0);
        QCOMPARE(session.activeLine(), 0);
        QCOMPARE(session.line(session.activeLine()).name, std::string("B"));
        session.takeLine(0);  // the chosen one itself: the next one is chosen
        QCOMPARE(session.activeLine(), 0);
        QCOMPARE(session.line(0).name, std::string("C"));
        QVERIFY_THROWS_EXCEPTION(Error,
                                 session.insertLine(ArbitraryLine{"one node", {{1.0, 2.0}}}));
        QCOMPARE(session.lineCount(), 1);
    }

    // The pick rules, without a view: a pick snaps to the horizon's event on the nearest trace,
    // a trace keeps one seed, a point off the survey or without an event nearby picks nothing,
    // and removal takes the nearest seed on the slice within the radius.
    void picksSnapKeepOneSeedPerTraceAndRemoveTheNearest() {
        SurveySession session(openDataset(dataset_));
        const Volume& v = session.volume();
        Horizon h = makeHorizon(session.survey(), "picked", HorizonEvent::Peak);
        // A peak within ±3 samples of sample 20 on trace (5, 7): where the snap must land.
        const auto event = snapToEvent(v, 5, 7, 20.0, HorizonEvent::Peak, 3);
        QVERIFY(event);
        QCOMPARE(pickSeed(session, h, {5.2, 6.8, 20.0}, 3), PickOutcome::Picked);
        QCOMPARE(h.seeds.size(), std::size_t(1));
        QCOMPARE(h.seeds[0].z, session.survey().z.valueAt(event->z));
        QCOMPARE(h.grid.cells[h.grid.index(5, 7)], HorizonCell::Seed);
        // The same trace again (another sample): still one seed, the new one.
        QCOMPARE(pickSeed(session, h, {4.9, 7.1, 30.0}, 3), PickOutcome::Picked);
        QCOMPARE(h.seeds.size(), std::size_t(1));
        QCOMPARE(pickSeed(session, h, {5.0, 8.0, 20.0}, 3), PickOutcome::Picked);
        QCOMPARE(h.seeds.size(), std::size_t(2));
        // Off the survey, in Z or across.
        QCOMPARE(pickSeed(session, h, {5.0, 7.0, -1.0}, 3), PickOutcome::Outside);
        QCOMPARE(pickSeed(session, h, {5.0, 7.0, 40.0}, 3), PickOutcome::Outside);
        QCOMPARE(pickSeed(session, h, {24.0, 7.0, 20.0}, 3), PickOutcome::Outside);
        QCOMPARE(pickSeed(session, h, {5.0, 7.0, std::nan("")}, 3), PickOutcome::Outside);
        QCOMPARE(h.seeds.size(), std::size_t(2));
        // Where no peak lies within a window of 0 samples (off the event), nothing is picked.
        double offPeak = -1;
        for (int k = 1; k < 39 && offPeak < 0; ++k)
            if (!snapToEvent(v, 3, 3, k, HorizonEvent::Peak, 0)) offPeak = k;
        QVERIFY(offPeak > 0);
        QCOMPARE(pickSeed(session, h, {3.0, 3.0, offPeak}, 0), PickOutcome::NoEvent);
        QCOMPARE(h.seeds.size(), std::size_t(2));
        // Removal on inline 5, the view's pixels 10 per crossline and sample.
        const auto toWidget = [](double column, double row) {
            return QPointF(10.0 * column, 10.0 * row);
        };
        const double seedRow = session.survey().z.indexOf(h.seeds[1].z);
        QVERIFY(!removeSeedNear(session, h, SliceAxis::Inline, 5, QPointF(80.0, 10.0 * seedRow + 9),
                                toWidget));  // 9 px away: outside the 8 px radius
        QVERIFY(!removeSeedNear(session, h, SliceAxis::Inline, 6, QPointF(80.0, 10.0 * seedRow),
                                toWidget));  // another inline
        QVERIFY(removeSeedNear(session, h, SliceAxis::Inline, 5, QPointF(81.0, 10.0 * seedRow + 2),
                               toWidget));
        QCOMPARE(h.seeds.size(), std::size_t(1));
        QCOMPARE(h.grid.cells[h.grid.index(5, 8)], HorizonCell::Undefined);
        QCOMPARE(h.grid.cells[h.grid.index(5, 7)], HorizonCell::Seed);
    }

    // The pick gesture, with a view of inline 5 at 10 pixels per crossline and sample: a press
    // and a drag across crosslines 6 to 10 are one edit naming the picks it made, from the
    // horizon before the press; a plain click is "Pick"; Ctrl+click removes the seed nearest
    // the mouse, or says there is none; a press off the view's traces does nothing.
    void pickGestureIsOneEditPerPressAndDrag() {
        SurveySession session(openDataset(dataset_));
        SurveySession::HorizonEntry entry;
        entry.horizon = makeHorizon(session.survey(), "painted", HorizonEvent::Peak);
        session.insertHorizon(std::move(entry));
        const int window = session.horizonEntry(0).tracker.searchWindow;
        auto at = [](double xl, double z) { return QPointF(10.0 * xl, 10.0 * z); };
        PickGesture::View view{
            [&](QPointF p) -> std::optional<SurveyPoint> {
                if (p.x() < 0 || p.x() > 10.0 * (session.count(SliceAxis::Crossline) - 1))
                    return std::nullopt;
                return SurveyPoint{5.0, p.x() / 10.0, p.y() / 10.0};
            },
            [](QPointF p) { return p.x() / 10.0; },
            [&](Horizon& h, QPointF p) {
                return removeSeedNear(session, h, SliceAxis::Inline, 5, p,
                                      [&](double column, double row) { return at(column, row); });
            }};
        PickGesture gesture(session, view, QStringLiteral("Pick"),
                            QStringLiteral("Paint %1 picks"));
        // What the rules alone pick on crosslines 6 … 10 at sample 20.
        Horizon expected = session.horizon(0);
        int picks = 0;
        for (int xl = 6; xl <= 10; ++xl)
            picks +=
                pickSeed(session, expected, {5.0, double(xl), 20.0}, window) == PickOutcome::Picked;
        QVERIFY(picks >= 2);
        const PickFeedback pressed = gesture.press(at(6, 20), false);
        QVERIFY(gesture.painting());
        QVERIFY(!pressed.edit);
        gesture.move(at(8, 20));
        gesture.move(at(10, 20));
        const auto painted = gesture.release();
        QVERIFY(!gesture.painting());
        QVERIFY(painted);
        QCOMPARE(painted->horizon, 0);
        QCOMPARE(painted->text, QStringLiteral("Paint %1 picks").arg(picks));
        QVERIFY(painted->before.seeds.empty());
        QCOMPARE(session.horizon(0).seeds.size(), expected.seeds.size());
        QVERIFY(session.horizon(0).grid.cells == expected.grid.cells);
        // A plain click on a trace already picked: one pick, replacing the seed there.
        const std::size_t seeds = session.horizon(0).seeds.size();
        gesture.press(at(6, 20), false);
        const auto clicked = gesture.release();
        QVERIFY(clicked);
        QCOMPARE(clicked->text, QStringLiteral("Pick"));
        QCOMPARE(session.horizon(0).seeds.size(), seeds);
        // Ctrl+click: the nearest seed goes, as one edit; nowhere near one, a message.
        const HorizonPick first = session.horizon(0).seeds.front();
        const double row = session.survey().z.indexOf(first.z);
        const double column = session.survey().crosslines.indexOf(first.xl);
        const PickFeedback removed = gesture.press(at(column, row) + QPointF(2, 2), true);
        QVERIFY(removed.edit);
        QCOMPARE(removed.edit->text, QStringLiteral("Remove pick"));
        QCOMPARE(session.horizon(0).seeds.size(), seeds - 1);
        QVERIFY(!gesture.painting());
        const PickFeedback none = gesture.press(at(column, row) + QPointF(0, 300), true);
        QVERIFY(!none.edit);
        QVERIFY2(none.message.contains(QStringLiteral("No pick")), qPrintable(none.message));
        // Off the view's traces: nothing starts, nothing changes.
        QVERIFY(!gesture.press(QPointF(-50, 200), false).edit);
        QVERIFY(!gesture.painting());
        QVERIFY(!gesture.release());
        QCOMPARE(session.horizon(0).seeds.size(), seeds - 1);
    }

    // Tracking without a dock: it refuses to start without seeds or while running, reports a
    // summary, leaves one undo entry (undone: the seeds alone again), and a cancelled track
    // changes nothing.
    void trackingRulesAndOneUndoEntryPerTrack() {
        SurveySession session(openDataset(dataset_));
        QUndoStack undo;
        HorizonTracking tracking(&undo);
        tracking.setSession(&session);
        QString why;
        QVERIFY(!tracking.start(0, &why));
        QVERIFY2(why.contains(QStringLiteral("No horizon")), qPrintable(why));
        SurveySession::HorizonEntry entry;
        entry.horizon = makeHorizon(session.survey(), "tracked", HorizonEvent::Peak);
        session.insertHorizon(std::move(entry));
        QVERIFY(!tracking.start(0, &why));
        QVERIFY2(why.contains(QStringLiteral("seed")), qPrintable(why));
        Horizon seeded = session.horizon(0);
        QCOMPARE(pickSeed(session, seeded, {12.0, 10.0, 20.0}, 10), PickOutcome::Picked);
        session.setHorizon(0, seeded);
        const int64_t seedsOnly = session.horizon(0).grid.definedCount();

        QSignalSpy finished(&tracking, &HorizonTracking::finished);
        QSignalSpy stopped(&tracking, &HorizonTracking::stopped);
        QVERIFY(tracking.start(0, &why));
        QVERIFY(tracking.running());
        QCOMPARE(tracking.trackedIndex(), 0);
        QVERIFY(!tracking.start(0, &why));  // one track at a time
        QVERIFY(finished.wait(30000) || finished.count() == 1);
        QCOMPARE(stopped.count(), 0);
        QVERIFY(!tracking.running());
        const QString summary = finished.at(0).at(0).toString();
        QVERIFY2(summary.startsWith(QStringLiteral("Tracked ")), qPrintable(summary));
        const int64_t tracked = session.horizon(0).grid.definedCount();
        QVERIFY2(tracked > seedsOnly * 10, qPrintable(summary));
        QCOMPARE(undo.count(), 1);
        QCOMPARE(undo.text(0), QStringLiteral("Track horizon"));
        undo.undo();
        QCOMPARE(session.horizon(0).grid.definedCount(), seedsOnly);
        undo.redo();
        QCOMPARE(session.horizon(0).grid.definedCount(), tracked);

        // Cancelled at once: stopped, the horizon as it was, nothing on the stack.
        undo.clear();
        session.setHorizon(0, seeded);
        QVERIFY(tracking.start(0, &why));
        tracking.cancel();
        QVERIFY(QTest::qWaitFor([&] { return !tracking.running(); }, 30000));
        if (stopped.count() == 1) {
            QCOMPARE(stopped.at(0).at(0).toString(), QStringLiteral("cancelled"));
            QCOMPARE(session.horizon(0).grid.definedCount(), seedsOnly);
            QCOMPARE(undo.count(), 0);
        } else {
            QCOMPARE(finished.count(), 2);  // it finished before the cancel reached it
        }
    }

    void opacityPointsFollowTheTransferFunction() {
        SurveySession session(openDataset(dataset_));
        OpacityPointsModel model(&session);
        QAbstractItemModelTester tester(&model,
                                        QAbstractItemModelTester::FailureReportingMode::QtTest);
        const TransferFunction& tf = session.transferFunction();
        QCOMPARE(model.rowCount(), static_cast<int>(tf.opacity.size()));
        QCOMPARE(model.columnCount(), 2);
        const double lo = tf.valueMin, hi = tf.valueMax;
        QCOMPARE(model.data(model.index(0, 0), Qt::DisplayRole).toDouble(),
                 lo + tf.opacity[0].position * (hi - lo));
        // An edit goes to the edit hook as a whole new transfer function, clamped and sorted.
        TransferFunction edited;
        model.edit = [&](const TransferFunction& t, const QString&) { edited = t; };
        QVERIFY(model.setData(model.index(0, 1), 7.0, Qt::EditRole));  // opacity above 1
        QCOMPARE(edited.opacity[0].opacity, 1.0f);
        QVERIFY(!model.setData(model.index(0, 1), QStringLiteral("abc"), Qt::EditRole));
        // A transfer function with another number of points resets the rows.
        TransferFunction more = tf;
        more.opacity.push_back({0.99, 0.5f});
        more.sortPoints();
        session.setTransferFunction(more);
        QCOMPARE(model.rowCount(), static_cast<int>(more.opacity.size()));
    }

    // Render-parameter edits merge by gesture alone: the same control in one gesture is one undo
    // step however long it takes; another gesture, or another parameter, is a step of its own.
    void renderParamEditsMergeByGestureOnly() {
        SurveySession session(openDataset(dataset_));
        QUndoStack stack;
        auto edit = [&](float cone, int field, int gesture) {
            render::RenderParams after = session.renderParams();
            after.coneAngleDegrees = cone;
            stack.push(new EditRenderParamsCommand(&session, session.renderParams(), after,
                                                   QStringLiteral("cone"), field, gesture));
        };
        const float start = session.renderParams().coneAngleDegrees;
        edit(31.0f, 4, 7);
        edit(32.0f, 4, 7);
        edit(33.0f, 4, 7);
        QCOMPARE(stack.count(), 1);
        edit(34.0f, 4, 8);  // a new gesture of the same control
        edit(35.0f, 5, 8);  // another parameter in it
        edit(36.0f, 4, 0);  // no gesture: never merges
        edit(37.0f, 4, 0);
        QCOMPARE(stack.count(), 5);
        stack.undo(), stack.undo(), stack.undo(), stack.undo();
        QCOMPARE(session.renderParams().coneAngleDegrees, 33.0f);
        stack.undo();
        QCOMPARE(session.renderParams().coneAngleDegrees, start);
    }

    // An arbitrary line on a streamed survey: its traces are read from the store on a job
    // thread, the line view being told meanwhile, and the section is the in-memory survey's bit
    // for bit; a store whose bricks cannot be read gives that line the reason, and no section.
    void streamedSurveyReadsLineSections() {
        // Two levels (160 → 80 inlines): the session holds level 1 whole, and reads level 0.
        const auto folder = syntheticStore("models-streamed-line", {160, 40, 48}, 5);
        SurveySession resident(openDataset(folder));
        SurveySession session(openDataset(folder, StoreAccess::Streamed));
        QVERIFY(session.streamed());
        const Survey& s = session.survey();
        const ArbitraryLine line{"L",
                                 {{s.inlines.lineAt(2.5), s.crosslines.lineAt(1.0)},
                                  {s.inlines.lineAt(130.0), s.crosslines.lineAt(33.2)},
                                  {s.inlines.lineAt(7.0), s.crosslines.lineAt(20.0)}}};
        session.insertLine(line);
        resident.insertLine(line);
        QSignalSpy loaded(&session, &SurveySession::lineSectionLoaded);
        QString why;
        QVERIFY(!session.lineSection(0, &why));
        QVERIFY2(why.startsWith(QStringLiteral("Reading the line's")), qPrintable(why));
        QTRY_VERIFY(session.lineSection(0) != nullptr);
        QCOMPARE(loaded.count(), 1);
        const auto streamed = session.lineSection(0), inMemory = resident.lineSection(0);
        QVERIFY(inMemory);
        QCOMPARE(streamed->section.width, inMemory->section.width);
        QCOMPARE(streamed->section.height, inMemory->section.height);
        QVERIFY(streamed->section.width > 40);
        QVERIFY(std::memcmp(streamed->section.values.data(), inMemory->section.values.data(),
                            inMemory->section.values.size() * sizeof(float)) == 0);
        QCOMPARE(streamed->path.traces.size(), inMemory->path.traces.size());

        Dataset damaged = openDataset(folder, StoreAccess::Streamed);
        damaged.store = std::make_shared<DamagedStore>(damaged.store);
        SurveySession broken(std::move(damaged));
        broken.insertLine(line);
        QSignalSpy brokenLoaded(&broken, &SurveySession::lineSectionLoaded);
        QVERIFY(!broken.lineSection(0));
        QTRY_COMPARE(brokenLoaded.count(), 1);
        QString reason;
        QVERIFY(!broken.lineSection(0, &reason));
        QVERIFY2(reason.contains(QStringLiteral("could not be read")) &&
                     reason.contains(QStringLiteral("damaged")),
                 qPrintable(reason));
        QCOMPARE(brokenLoaded.count(), 1);  // no second read of the same line
    }

    // A survey streamed from its store: each slice shows the coarsest level's preview at once,
    // then the full resolution once read (and only the newest position of a quick browse); the
    // readout gives amplitudes only from full-resolution slices; horizons cannot be tracked;
    // the 3D scene samples bricks, and converges on the in-memory survey's image.
    void streamedSurveyPreviewsThenReadsFullSlices() {
        const auto folder =
            syntheticStore("models-streamed", {160, 40, 48}, 11);  // levels: 160 → 80 inlines
        const Dataset inMemory = openDataset(folder);
        QVERIFY(!isStreamed(inMemory));
        SurveySession session(openDataset(folder, StoreAccess::Streamed));
        QVERIFY(session.streamed());
        QVERIFY(session.volume().empty());
        QCOMPARE(session.count(SliceAxis::Inline), 160);
        QCOMPARE(session.count(SliceAxis::Time), 48);
        std::vector<SliceAxis> loaded;
        connect(&session, &SurveySession::sliceLoaded, this,
                [&](SliceAxis axis) { loaded.push_back(axis); });

        session.setIndex(SliceAxis::Inline, 37);
        const Volume coarse = inMemory.store->readLevel(1);
        const auto preview = session.slice(SliceAxis::Inline);
        QCOMPARE(preview.level, 1);
        QVERIFY(preview.slice.values == previewSlice(coarse, 1, 0, 37, inMemory.info.shape).values);
        QVERIFY(!session.readout({37, 5, 10}).amplitude);  // not from a preview
        session.waitForSlices();
        QTRY_COMPARE(loaded.size(), std::size_t(1));
        QCOMPARE(loaded.front(), SliceAxis::Inline);
        const auto full = session.slice(SliceAxis::Inline);
        QCOMPARE(full.level, 0);
        QVERIFY(full.slice.values == inMemory.volume.inlineSlice(37).values);
        QCOMPARE(*session.readout({37, 5, 10}).amplitude, inMemory.volume.amplitude(37, 5, 10));
        QVERIFY(!session.readout({36, 5, 10}).amplitude);  // another inline: not read

        // Browsing past a position before its read arrives: the newest is the one shown.
        loaded.clear();
        for (int z : {3, 9, 20}) {
            session.setIndex(SliceAxis::Time, z);
            QCOMPARE(session.slice(SliceAxis::Time).level, 1);
        }
        session.waitForSlices();
        QTRY_VERIFY(!loaded.empty());
        QCOMPARE(loaded.back(), SliceAxis::Time);
        QCOMPARE(session.slice(SliceAxis::Time).level, 0);
        QVERIFY(session.slice(SliceAxis::Time).slice.values ==
                inMemory.volume.timeSlice(20).values);

        // The 3D scene: bricks, no voxels; rendered to convergence it is the in-memory image.
        SurveySession resident(openDataset(folder));
        resident.setIndex(SliceAxis::Inline, 37);  // the same slice planes
        resident.setIndex(SliceAxis::Time, 20);
        render::Scene scene = session.scene();
        QVERIFY(scene.bricks && !scene.volume.voxels);
        render::CpuRenderer renderer;
        render::Image streamedImage, residentImage;
        streamedImage.resize(96, 80);
        residentImage.resize(96, 80);
        renderStreamed(renderer, scene, *session.streamedVolume(), streamedImage, false);
        renderer.render(resident.scene(), residentImage);
        QVERIFY(streamedImage.pixels == residentImage.pixels);
    }

    // Where level 0's slice crosses more bricks than the preview budget, a streamed slice steps
    // through the finest level within it: the coarsest preview at once, then that level, then
    // level 0. 320 × 64 × 48 float32 in 16³ bricks (16 KiB): levels 320 → 160 → 80 inlines; a
    // time slice crosses 20 × 4 bricks at level 0 (1.25 MiB), 10 × 2 at level 1 (320 KiB).
    void streamedSlicesStepThroughAnIntermediateLevel() {
        const auto folder = syntheticStore("models-intermediate", {320, 64, 48}, 5);
        const Dataset inMemory = openDataset(folder);
        QCOMPARE(inMemory.store->layout().levels.size(), std::size_t(3));
        SurveySession session(openDataset(folder, StoreAccess::Streamed));
        session.setSlicePreviewBudget(512 << 10);
        std::vector<SurveySession::ShownSlice> shown;  // the time slice at each sliceLoaded
        connect(&session, &SurveySession::sliceLoaded, this, [&](SliceAxis axis) {
            if (axis == SliceAxis::Time) shown.push_back(session.slice(axis));
        });
        std::vector<double> read;  // sliceProgress of the time slice: level 0's layers only
        connect(&session, &SurveySession::sliceProgress, this, [&](SliceAxis axis, double f) {
            if (axis == SliceAxis::Time) read.push_back(f);
        });
        session.setIndex(SliceAxis::Time, 31);
        QCOMPARE(session.slice(SliceAxis::Time).level, 2);
        QTRY_COMPARE(shown.size(), std::size_t(2));
        QCOMPARE(read.size(), std::size_t(20));  // 320 inlines in layers of 16; level 1's 10 not
        QVERIFY(std::is_sorted(read.begin(), read.end()));
        QCOMPARE(read.back(), 1.0);
        QCOMPARE(shown[0].level, 1);
        QVERIFY(shown[0].slice.values ==
                previewSlice(inMemory.store->readLevel(1), 1, 2, 31, inMemory.info.shape).values);
        QCOMPARE(shown[1].level, 0);
        QVERIFY(shown[1].slice.values == inMemory.volume.timeSlice(31).values);
        // Browsing on before the reads arrive: the newest position steps through the same two.
        shown.clear();
        for (int z : {7, 12, 40}) {
            session.setIndex(SliceAxis::Time, z);
            QCOMPARE(session.slice(SliceAxis::Time).level, 2);
        }
        QTRY_VERIFY(!shown.empty() && shown.back().level == 0);
        QVERIFY(shown.back().slice.values == inMemory.volume.timeSlice(40).values);
        // An inline crosses 4 × 3 bricks at level 0 (192 KiB): read at full resolution at once.
        int inlineLoads = 0;
        connect(&session, &SurveySession::sliceLoaded, this, [&](SliceAxis axis) {
            if (axis == SliceAxis::Inline) ++inlineLoads;
        });
        session.setIndex(SliceAxis::Inline, 100);
        QCOMPARE(session.slice(SliceAxis::Inline).level, 2);
        QTRY_COMPARE(session.slice(SliceAxis::Inline).level, 0);
        QCOMPARE(inlineLoads, 1);
        QVERIFY(session.slice(SliceAxis::Inline).slice.values ==
                inMemory.volume.inlineSlice(100).values);
    }

    // A newer position cancels the slice read under way at its next brick layer: the read of
    // sample 10 (20 layers of 16 inlines) stops after the one it was in, and sample 20 follows.
    void aNewerPositionCancelsTheSliceReadUnderWay() {
        const auto folder = syntheticStore("models-cancel", {320, 64, 48}, 9);
        const Dataset inMemory = openDataset(folder);
        Dataset streamed = openDataset(folder, StoreAccess::Streamed);
        auto gated = std::make_shared<GatedStore>(streamed.store);
        streamed.store = gated;
        SurveySession session(std::move(streamed));  // level 0 within the preview budget
        session.setIndex(SliceAxis::Time, 10);
        QCOMPARE(session.slice(SliceAxis::Time).level, 2);
        gated->waitForLayer(10);  // the read of sample 10 is in its first layer
        session.setIndex(SliceAxis::Time, 20);
        QCOMPARE(session.slice(SliceAxis::Time).level, 2);
        gated->open();
        QTRY_COMPARE(session.slice(SliceAxis::Time).level, 0);
        QVERIFY(session.slice(SliceAxis::Time).slice.values ==
                inMemory.volume.timeSlice(20).values);
        QCOMPARE(gated->layers(10), 1);
        QCOMPARE(gated->layers(20), 20);
    }

  private:
    std::filesystem::path dataset_;
};

QTEST_GUILESS_MAIN(ModelsTest)
#include "test_models.moc"
