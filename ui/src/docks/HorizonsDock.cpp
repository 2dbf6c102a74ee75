#include "docks/HorizonsDock.h"

#include <QAction>
#include <QCheckBox>
#include <QColorDialog>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLabel>
#include <QLineEdit>
#include <QListView>
#include <QMessageBox>
#include <QProgressBar>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <chrono>

#include "commands/Commands.h"
#include "docks/DockBody.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/Gridding.h"

namespace penumbra::ui {

// --- Dock ----------------------------------------------------------------------------------------

HorizonsDock::HorizonsDock(QUndoStack* undo, QAction* pickAction, QWidget* parent)
    : SessionDock(tr("Horizons"), parent),
      undo_(undo),
      pickAction_(pickAction),
      tracking_(new HorizonTracking(undo, this)) {
    setObjectName(QStringLiteral("horizonsDock"));
}

void HorizonsDock::setSession(SurveySession* session) {
    // A track of the old session's horizon neither finishes into the new one nor outlives it.
    tracking_->setSession(session);
    QObject::disconnect(tracking_, nullptr, this, nullptr);
    clearSessionBody(this, session_, session);
    delete model_;  // the model is the dock's, not the body's
    model_ = nullptr;
    list_ = nullptr;
    if (!session_) return;
    QAction* pickAction = pickAction_;
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    layout->setContentsMargins(4, 4, 4, 4);

    model_ = new HorizonListModel(session_, this);
    model_->rename = [this](int row, const QString& name) {
        Horizon h = session_->horizon(row);
        h.name = name.toStdString();
        edit(row, h, tr("Rename horizon"));
    };
    list_ = new QListView(body);
    list_->setObjectName(QStringLiteral("horizonList"));
    list_->setModel(model_);
    list_->setEditTriggers(QAbstractItemView::DoubleClicked | QAbstractItemView::EditKeyPressed);
    list_->setMinimumHeight(90);
    layout->addWidget(list_, 1);

    auto* buttons = new QHBoxLayout;
    auto button = [&](const char* name, const QString& text, const QString& tip, auto&& slot) {
        auto* b = new QPushButton(text, body);
        b->setObjectName(QString::fromLatin1(name));
        b->setToolTip(tip);
        connect(b, &QPushButton::clicked, this, slot);
        buttons->addWidget(b);
        return b;
    };
    button("newHorizon", tr("New"), tr("A new, empty horizon"), [this] { newHorizon(); });
    button("deleteHorizon", tr("Delete"), tr("Delete the selected horizon (undoable)"),
           [this] { deleteHorizon(); });
    button("horizonColour", tr("Colour…"), tr("The horizon's colour in the slices"), [this] {
        const int index = session_->activeHorizon();
        if (index < 0) return;
        Horizon h = session_->horizon(index);
        const QColor chosen = QColorDialog::getColor(QColor(h.colour.r, h.colour.g, h.colour.b),
                                                     this, tr("Horizon Colour"));
        if (!chosen.isValid()) return;
        h.colour = {static_cast<uint8_t>(chosen.red()), static_cast<uint8_t>(chosen.green()),
                    static_cast<uint8_t>(chosen.blue())};
        edit(index, h, tr("Recolour horizon"));
    });
    button("importHorizon", tr("Import…"), tr("Read a horizon from an ASCII file"),
           [this] { importDialog(); });
    button("exportHorizon", tr("Export…"),
           tr("Write the horizon as ASCII or as a VTK .vtp surface"), [this] { exportDialog(); });
    layout->addLayout(buttons);

    // Picking.
    auto* picking = new QGroupBox(tr("Picking"), body);
    auto* pickForm = new QFormLayout(picking);
    auto* pick = new QToolButton(picking);
    pick->setObjectName(QStringLiteral("pickButton"));
    pick->setDefaultAction(pickAction);
    pick->setToolButtonStyle(Qt::ToolButtonTextOnly);
    event_ = new QComboBox(picking);
    event_->setObjectName(QStringLiteral("horizonEvent"));
    event_->addItems({HorizonTracking::eventTitle(HorizonEvent::Peak),
                      HorizonTracking::eventTitle(HorizonEvent::Trough),
                      HorizonTracking::eventTitle(HorizonEvent::ZeroCrossingUp),
                      HorizonTracking::eventTitle(HorizonEvent::ZeroCrossingDown)});
    pickForm->addRow(pick, new QLabel(tr("click: seed, Ctrl+click: remove, drag: paint"), picking));
    pickForm->addRow(tr("Event"), event_);
    layout->addWidget(picking);

    // Tracking.
    auto* tracking = new QGroupBox(tr("Auto-tracking"), body);
    auto* form = new QFormLayout(tracking);
    auto spin = [&](const char* name, int lo, int hi, const QString& suffix, const QString& tip) {
        auto* s = new QSpinBox(tracking);
        s->setObjectName(QString::fromLatin1(name));
        s->setRange(lo, hi);
        s->setSuffix(suffix);
        s->setToolTip(tip);
        return s;
    };
    auto dspin = [&](const char* name, double lo, double hi, double step, const QString& tip) {
        auto* s = new QDoubleSpinBox(tracking);
        s->setObjectName(QString::fromLatin1(name));
        s->setRange(lo, hi);
        s->setSingleStep(step);
        s->setDecimals(2);
        s->setToolTip(tip);
        return s;
    };
    searchWindow_ = spin("searchWindow", 1, 64, tr(" samples"),
                         tr("The event is searched ±N samples around the neighbour's time"));
    correlationWindow_ = spin("correlationWindow", 1, 64, tr(" samples"),
                              tr("Waveforms are compared over ±W samples"));
    minCorrelation_ = dspin("minCorrelation", -1.0, 1.0, 0.01,
                            tr("A neighbour is accepted only above this waveform correlation"));
    maxAmplitudeChange_ = dspin("maxAmplitudeChange", 0.0, 10.0, 0.05,
                                tr("…and within this relative change of the seed's amplitude"));
    stages_ = spin("trackStages", 1, 10, QString(),
                   tr("Grow where confident first: stages from strict to the thresholds above"));
    diagonal_ = new QCheckBox(tr("Diagonal neighbours"), tracking);
    diagonal_->setObjectName(QStringLiteral("diagonalNeighbours"));
    form->addRow(tr("Search window ±"), searchWindow_);
    form->addRow(tr("Correlation window ±"), correlationWindow_);
    form->addRow(tr("Min. correlation"), minCorrelation_);
    form->addRow(tr("Max. amplitude change"), maxAmplitudeChange_);
    form->addRow(tr("Stages"), stages_);
    form->addRow(diagonal_);
    auto* trackRow = new QHBoxLayout;
    track_ = new QPushButton(tr("Track"), tracking);
    track_->setObjectName(QStringLiteral("trackButton"));
    cancel_ = new QPushButton(tr("Cancel"), tracking);
    cancel_->setObjectName(QStringLiteral("cancelTrack"));
    cancel_->setEnabled(false);
    progress_ = new QProgressBar(tracking);
    progress_->setObjectName(QStringLiteral("trackProgress"));
    progress_->setRange(0, 100);
    progress_->setValue(0);
    trackRow->addWidget(track_);
    trackRow->addWidget(cancel_);
    trackRow->addWidget(progress_, 1);
    form->addRow(trackRow);
    status_ = new QLabel(tracking);
    status_->setObjectName(QStringLiteral("trackStatus"));
    status_->setWordWrap(true);
    form->addRow(status_);
    if (session_->streamed()) {
        // Snapping picks and tracking read traces anywhere in the volume; horizons are still
        // shown, imported and exported.
        const QString why =
            tr("This survey is streamed from its store (too large for memory): "
               "picking and tracking need it in memory.");
        picking->setEnabled(false);
        picking->setToolTip(why);
        status_->setText(why);
    }
    auto* fillRow = new QHBoxLayout;
    fillDistance_ = new QDoubleSpinBox(tracking);
    fillDistance_->setObjectName(QStringLiteral("fillDistance"));
    fillDistance_->setRange(1.0, 100000.0);
    fillDistance_->setValue(100.0);
    fillDistance_->setSuffix(tr(" m"));
    fillDistance_->setToolTip(tr("Holes are filled only within this distance of tracked traces"));
    auto* fill = new QPushButton(tr("Fill holes"), tracking);
    fill->setObjectName(QStringLiteral("fillHoles"));
    auto* clear = new QPushButton(tr("Clear tracked"), tracking);
    clear->setObjectName(QStringLiteral("clearTracked"));
    clear->setToolTip(tr("Remove tracked and interpolated traces, keep the seeds"));
    fillRow->addWidget(fillDistance_);
    fillRow->addWidget(fill);
    fillRow->addWidget(clear);
    form->addRow(fillRow);
    layout->addWidget(tracking);

    auto* display = new QGroupBox(tr("Display"), body);
    auto* displayForm = new QFormLayout(display);
    colouring_ = new QComboBox(display);
    colouring_->setObjectName(QStringLiteral("horizonColouring"));
    // Its Z: "Time" on a time survey, "Depth" on a depth one.
    colouring_->addItems({session_->survey().z.domain == ZDomain::Time ? tr("Time") : tr("Depth"),
                          tr("Amplitude along it")});
    // As the session has it (a project restores it), and as it changes.
    const auto showColouring = [this] {
        const QSignalBlocker block(colouring_);
        colouring_->setCurrentIndex(
            session_->horizonColouring() == SurveySession::HorizonColouring::Amplitude ? 1 : 0);
    };
    showColouring();
    connect(session_, &SurveySession::horizonDisplayChanged, colouring_, showColouring);
    displayForm->addRow(tr("3D and map colour by"), colouring_);
    // The active horizon's line on the inline and crossline views.
    lineWidth_ = new QDoubleSpinBox(display);
    lineWidth_->setObjectName(QStringLiteral("horizonLineWidth"));
    lineWidth_->setRange(0.5, 8.0);
    lineWidth_->setSingleStep(0.5);
    lineWidth_->setDecimals(1);
    lineWidth_->setSuffix(tr(" px"));
    lineStyle_ = new QComboBox(display);
    lineStyle_->setObjectName(QStringLiteral("horizonLineStyle"));
    lineStyle_->addItems({tr("Solid"), tr("Dashed"), tr("Dotted")});
    auto* lineRow = new QHBoxLayout;
    lineRow->addWidget(lineWidth_);
    lineRow->addWidget(lineStyle_, 1);
    displayForm->addRow(tr("Line on sections"), lineRow);
    layout->addWidget(display);
    layout->addStretch();
    setScrollingBody(this, body);

    connect(track_, &QPushButton::clicked, this, &HorizonsDock::track);
    connect(cancel_, &QPushButton::clicked, this, &HorizonsDock::cancelTracking);
    connect(fill, &QPushButton::clicked, this, &HorizonsDock::fillHoles);
    connect(clear, &QPushButton::clicked, this, &HorizonsDock::clearTracked);
    connect(colouring_, &QComboBox::currentIndexChanged, this, [this](int i) {
        session_->setHorizonColouring(i == 0 ? SurveySession::HorizonColouring::ZValue
                                             : SurveySession::HorizonColouring::Amplitude);
    });
    auto storeLine = [this] {
        const int index = session_->activeHorizon();
        if (syncing_ || index < 0) return;
        session_->setHorizonLine(
            index, {lineWidth_->value(), static_cast<LineStyle>(lineStyle_->currentIndex())});
    };
    connect(lineWidth_, &QDoubleSpinBox::valueChanged, this, storeLine);
    connect(lineStyle_, &QComboBox::currentIndexChanged, this, storeLine);
    connect(event_, &QComboBox::currentIndexChanged, this, [this](int i) {
        const int index = session_->activeHorizon();
        if (syncing_ || index < 0) return;
        Horizon h = session_->horizon(index);
        const HorizonEvent chosen = static_cast<HorizonEvent>(i);
        if (h.event == chosen) return;
        h.event = chosen;
        edit(index, h, tr("Change horizon event"));
    });
    for (QSpinBox* s : {searchWindow_, correlationWindow_, stages_})
        connect(s, &QSpinBox::valueChanged, this, &HorizonsDock::storeTrackerParams);
    for (QDoubleSpinBox* s : {minCorrelation_, maxAmplitudeChange_})
        connect(s, &QDoubleSpinBox::valueChanged, this, &HorizonsDock::storeTrackerParams);
    connect(diagonal_, &QCheckBox::toggled, this, &HorizonsDock::storeTrackerParams);
    connect(list_->selectionModel(), &QItemSelectionModel::currentChanged, this,
            [this](const QModelIndex& current) {
                if (current.isValid()) session_->setActiveHorizon(current.row());
            });
    auto selectActive = [this] {
        const int index = session_->activeHorizon();
        if (index >= 0 && list_->currentIndex().row() != index)
            list_->setCurrentIndex(model_->index(index));
        syncFromActive();
    };
    connect(session_, &SurveySession::activeHorizonChanged, this, selectActive);
    connect(session_, &SurveySession::horizonsChanged, this, selectActive);
    connect(session_, &SurveySession::horizonChanged, this, [this](int index) {
        if (index == session_->activeHorizon()) syncFromActive();
    });
    connect(tracking_, &HorizonTracking::progress, this,
            [this](double f) { progress_->setValue(static_cast<int>(f * 100)); });
    const auto ended = [this] {
        syncFromActive();
        track_->setEnabled(true);
        cancel_->setEnabled(false);
    };
    connect(tracking_, &HorizonTracking::stopped, this, [this, ended](const QString& why) {
        ended();
        progress_->setValue(0);
        status_->setText(tr("Tracking stopped: %1").arg(why));
        emit message(status_->text());
        emit trackingFinished(false);
    });
    connect(tracking_, &HorizonTracking::finished, this, [this, ended](const QString& summary) {
        ended();
        progress_->setValue(100);
        status_->setText(summary);
        emit message(summary);
        emit trackingFinished(true);
    });
    selectActive();
}

HorizonsDock::~HorizonsDock() = default;

void HorizonsDock::syncFromActive() {
    syncing_ = true;
    const int index = session_->activeHorizon();
    const bool any = index >= 0;
    for (QWidget* w :
         std::initializer_list<QWidget*>{event_, searchWindow_, correlationWindow_, minCorrelation_,
                                         maxAmplitudeChange_, stages_, diagonal_, track_})
        w->setEnabled(any && !tracking_->running() && !session_->streamed());
    lineWidth_->setEnabled(any);
    lineStyle_->setEnabled(any);
    const HorizonLine line = any ? session_->horizonEntry(index).line : HorizonLine{};
    lineWidth_->setValue(line.width);
    lineStyle_->setCurrentIndex(static_cast<int>(line.style));
    const TrackerParams p = any ? session_->horizonEntry(index).tracker : TrackerParams{};
    searchWindow_->setValue(p.searchWindow);
    correlationWindow_->setValue(p.correlationWindow);
    minCorrelation_->setValue(p.minCorrelation);
    maxAmplitudeChange_->setValue(p.maxAmplitudeChange);
    stages_->setValue(p.stages);
    diagonal_->setChecked(p.diagonalNeighbours);
    if (any) event_->setCurrentIndex(static_cast<int>(session_->horizon(index).event));
    syncing_ = false;
}

void HorizonsDock::storeTrackerParams() {
    const int index = session_->activeHorizon();
    if (syncing_ || index < 0) return;
    TrackerParams p = session_->horizonEntry(index).tracker;
    p.searchWindow = searchWindow_->value();
    p.correlationWindow = correlationWindow_->value();
    p.minCorrelation = minCorrelation_->value();
    p.maxAmplitudeChange = maxAmplitudeChange_->value();
    p.stages = stages_->value();
    p.diagonalNeighbours = diagonal_->isChecked();
    session_->setHorizonTracker(index, p);
}

void HorizonsDock::edit(int index, Horizon after, const QString& text) {
    undo_->push(
        new EditHorizonCommand(session_, index, session_->horizon(index), std::move(after), text));
}

void HorizonsDock::newHorizon() {
    auto entry = session_->newHorizonEntry();
    undo_->push(new AddHorizonCommand(session_, std::move(entry), -1, tr("New horizon")));
}

void HorizonsDock::deleteHorizon() {
    const int index = session_->activeHorizon();
    if (index < 0 || tracking_->running()) return;
    undo_->push(new AddHorizonCommand(session_, session_->horizonEntry(index), index,
                                      tr("Delete horizon"), true));
}

void HorizonsDock::track() {
    const int index = session_->activeHorizon();
    if (tracking_->running()) return;
    storeTrackerParams();
    QString why;
    if (!tracking_->start(index, &why)) {
        status_->setText(why);
        emit message(why);
        return;
    }
    // The parameters are locked while tracking and free again the moment it ends.
    syncFromActive();
    track_->setEnabled(false);
    cancel_->setEnabled(true);
    progress_->setValue(0);
    status_->setText(tr("Tracking %1…").arg(QString::fromStdString(session_->horizon(index).name)));
}

void HorizonsDock::setPicking(bool on) {
    if (!session_) return;
    session_->setPickingEnabled(on);
    if (on && session_->activeHorizon() < 0) newHorizon();
}

void HorizonsDock::cancelTracking() {
    tracking_->cancel();
}

void HorizonsDock::fillHoles() {
    const int index = session_->activeHorizon();
    if (index < 0) return;
    Horizon h = session_->horizon(index);
    GriddingParams g;
    g.maxDistance = fillDistance_->value();
    g.binSize = session_->survey().binSize();
    const int64_t filled = penumbra::fillHoles(h.grid, g);
    status_->setText(tr("Filled %1 traces within %2 m").arg(filled).arg(g.maxDistance));
    emit message(status_->text());
    edit(index, h, tr("Fill horizon holes"));
}

void HorizonsDock::clearTracked() {
    const int index = session_->activeHorizon();
    if (index < 0) return;
    Horizon h = session_->horizon(index);
    for (std::size_t t = 0; t < h.grid.cells.size(); ++t)
        if (h.grid.cells[t] == HorizonCell::Tracked ||
            h.grid.cells[t] == HorizonCell::Interpolated) {
            h.grid.cells[t] = HorizonCell::Undefined;
            h.grid.z[t] = std::numeric_limits<float>::quiet_NaN();
        }
    edit(index, h, tr("Clear tracked traces"));
}

bool HorizonsDock::importText(const QString& path, HorizonZ zOfHeaderless) {
    try {
        HorizonImportReport report;
        HorizonTextOptions options;
        options.zAs = zOfHeaderless;
        Horizon h = readHorizonText(path.toStdString(), session_->survey(), options, &report);
        SurveySession::HorizonEntry entry =
            session_->newHorizonEntry(QString::fromStdString(h.name));
        entry.horizon.grid = std::move(h.grid);
        entry.horizon.event = h.event;
        undo_->push(new AddHorizonCommand(session_, std::move(entry), -1, tr("Import horizon")));
        emit message(tr("Imported %1: %2 points, %3 outside the survey, %4 undefined")
                         .arg(QFileInfo(path).fileName())
                         .arg(report.points)
                         .arg(report.outsideSurvey)
                         .arg(report.undefined));
        return true;
    } catch (const Error& e) {
        QMessageBox::warning(this, tr("Cannot import horizon"), QString::fromStdString(e.what()));
        return false;
    }
}

bool HorizonsDock::exportFile(const QString& path, int index, const HorizonTextOptions& options) {
    if (index < 0 || index >= session_->horizonCount()) return false;
    try {
        if (QFileInfo(path).suffix().toLower() == QLatin1String("vtp"))
            writeHorizonVtp(path.toStdString(), session_->horizon(index), session_->survey());
        else
            writeHorizonText(path.toStdString(), session_->horizon(index), session_->survey(),
                             options);
        emit message(tr("Wrote %1").arg(path));
        return true;
    } catch (const Error& e) {
        QMessageBox::warning(this, tr("Cannot export horizon"), QString::fromStdString(e.what()));
        return false;
    }
}

void HorizonsDock::importDialog() {
    const QString path =
        QFileDialog::getOpenFileName(this, tr("Import Horizon"), QString(),
                                     tr("Horizon ASCII (*.txt *.dat *.xyz);;All files (*)"));
    if (path.isEmpty()) return;
    // Files written by Penumbra say their Z unit in a "# z:" line; plain "IL XL Z" files (as
    // `penumbra track` and `penumbra synth` write, or another tool's export) do not, so ask.
    std::optional<HorizonZ> stated;
    try {
        stated = horizonTextZUnit(path.toStdString());
    } catch (const Error& e) {
        QMessageBox::warning(this, tr("Cannot import horizon"), QString::fromStdString(e.what()));
        return;
    }
    HorizonZ z = stated.value_or(HorizonZ::Samples);
    if (!stated) {
        const QString unit = QString::fromLatin1(toString(session_->survey().z.unit));
        const QStringList choices{tr("Samples of the volume"), tr("Survey units (%1)").arg(unit)};
        bool ok = false;
        const QString choice = QInputDialog::getItem(
            this, tr("Import Horizon"),
            tr("%1 has no header. Its Z column is in:").arg(QFileInfo(path).fileName()), choices, 0,
            false, &ok);
        if (!ok) return;
        z = choice == choices[0] ? HorizonZ::Samples : HorizonZ::SurveyUnit;
    }
    importText(path, z);
}

void HorizonsDock::exportDialog() {
    const int index = session_->activeHorizon();
    if (index < 0) return;
    const QString name = QString::fromStdString(session_->horizon(index).name);
    QString filter;
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export Horizon"), name + QStringLiteral(".txt"),
        tr("ASCII (*.txt *.dat);;VTK surface for ParaView (*.vtp)"), &filter);
    if (path.isEmpty()) return;
    HorizonTextOptions options;
    if (QFileInfo(path).suffix().toLower() != QLatin1String("vtp")) {
        // Columns and the undefined value.
        QDialog dialog(this);
        dialog.setWindowTitle(tr("ASCII Columns"));
        auto* form = new QFormLayout(&dialog);
        QCheckBox* boxes[5];
        const char* names[5] = {"IL", "XL", "X", "Y", "Z"};
        auto* row = new QHBoxLayout;
        for (int c = 0; c < 5; ++c) {
            boxes[c] = new QCheckBox(QString::fromLatin1(names[c]), &dialog);
            boxes[c]->setChecked(c != 2 && c != 3);
            row->addWidget(boxes[c]);
        }
        form->addRow(tr("Columns"), row);
        auto* zUnit = new QComboBox(&dialog);
        zUnit->addItems({QString::fromLatin1(toString(session_->survey().z.unit)), tr("samples")});
        form->addRow(tr("Z in"), zUnit);
        auto* undefined = new QLineEdit(&dialog);
        undefined->setPlaceholderText(tr("leave empty to omit undefined traces"));
        form->addRow(tr("Undefined value"), undefined);
        auto* ok = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
        connect(ok, &QDialogButtonBox::accepted, &dialog, &QDialog::accept);
        connect(ok, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
        form->addRow(ok);
        if (dialog.exec() != QDialog::Accepted) return;
        options.columns.clear();
        const HorizonColumn kinds[5] = {HorizonColumn::Inline, HorizonColumn::Crossline,
                                        HorizonColumn::X, HorizonColumn::Y, HorizonColumn::Z};
        for (int c = 0; c < 5; ++c)
            if (boxes[c]->isChecked()) options.columns.push_back(kinds[c]);
        options.zAs = zUnit->currentIndex() == 0 ? HorizonZ::SurveyUnit : HorizonZ::Samples;
        bool number = false;
        const double value = undefined->text().toDouble(&number);
        if (number) options.undefinedValue = value;
    }
    exportFile(path, index, options);
}

}  // namespace penumbra::ui
