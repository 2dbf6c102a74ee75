#include "docks/Docks.h"

#include "penumbra/scene/RenderScene.h"

#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFontMetricsF>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPainter>
#include <QPushButton>
#include <QSignalBlocker>
#include <QSpinBox>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>

#include "commands/Commands.h"
#include "docks/DockBody.h"
#include "docks/LightDial.h"
#include "penumbra/core/Error.h"
#include "penumbra/horizons/MapGrid.h"

namespace penumbra::ui {

// --- Render parameters ------------------------------------------------------------------------

RenderParamsDock::RenderParamsDock(QUndoStack* undo, QWidget* parent)
    : SessionDock(tr("Render parameters"), parent), undo_(undo) {
    setObjectName(QStringLiteral("renderParamsDock"));
}

void RenderParamsDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    shading_ = nullptr;
    if (!session_) return;
    gestureField_ = 0;
    finalStepFactor_ = 1;
    auto* body = new QWidget(this);
    auto* form = new QFormLayout(body);
    shading_ = new QComboBox(body);
    shading_->setObjectName(QStringLiteral("shading"));
    shading_->addItems({tr("Directional occlusion"), tr("Emission-absorption")});
    step_ = new QDoubleSpinBox(body);
    step_->setObjectName(QStringLiteral("step"));
    step_->setRange(0.1, 8.0);
    step_->setSingleStep(0.1);
    step_->setDecimals(2);
    step_->setSuffix(tr(" voxel"));
    samples_ = new QLabel(body);
    interval_ = new QSpinBox(body);
    interval_->setObjectName(QStringLiteral("occlusionInterval"));
    interval_->setRange(1, 64);
    cone_ = new QDoubleSpinBox(body);
    cone_->setObjectName(QStringLiteral("coneAngle"));
    cone_->setRange(0.0, 80.0);
    cone_->setSingleStep(2.5);
    cone_->setSuffix(QStringLiteral("°"));
    absorption_ = new QDoubleSpinBox(body);
    absorption_->setObjectName(QStringLiteral("absorption"));
    absorption_->setRange(0.0, 20.0);
    absorption_->setSingleStep(0.1);
    ambient_ = new QDoubleSpinBox(body);
    ambient_->setObjectName(QStringLiteral("ambient"));
    ambient_->setRange(0.0, 8.0);
    ambient_->setSingleStep(0.1);
    reveal_ = new QDoubleSpinBox(body);
    reveal_->setObjectName(QStringLiteral("horizonReveal"));
    reveal_->setRange(0.0, 100.0);
    reveal_->setSingleStep(10.0);
    reveal_->setDecimals(0);
    reveal_->setSuffix(QStringLiteral(" %"));
    reveal_->setToolTip(
        tr("How much of a horizon shows through the volume in front of it (0 %: hidden by it)"));
    zScale_ = new QDoubleSpinBox(body);
    zScale_->setObjectName(QStringLiteral("verticalScale"));
    zScale_->setRange(0.01, 100.0);
    zScale_->setDecimals(2);
    zScale_->setSingleStep(0.1);
    zScale_->setSuffix(QStringLiteral(" ×"));
    zScale_->setToolTip(tr("Vertical exaggeration of the 3D view: the height of one sample "
                           "against the spacing of one trace (default %1)")
                            .arg(session_->defaultVerticalScale(), 0, 'f', 2));
    planes_ = new QCheckBox(tr("Slice planes in the volume"), body);
    planes_->setObjectName(QStringLiteral("slicePlanes"));
    timing_ = new QLabel(body);
    timing_->setObjectName(QStringLiteral("frameTimes"));
    timing_->setWordWrap(true);
    form->addRow(tr("Shading"), shading_);
    form->addRow(tr("Step Δt"), step_);
    form->addRow(tr("Samples per ray"), samples_);
    form->addRow(tr("Occlusion interval Δb"), interval_);
    form->addRow(tr("Cone angle θ"), cone_);
    form->addRow(tr("Absorption"), absorption_);
    form->addRow(tr("Ambient light"), ambient_);
    form->addRow(tr("Horizons through volume"), reveal_);
    form->addRow(tr("Z scale"), zScale_);
    form->addRow(planes_);

    // The light (docs/renderer.md, "Light direction").
    lightFrame_ = new QComboBox(body);
    lightFrame_->setObjectName(QStringLiteral("lightFrame"));
    lightFrame_->addItems({tr("Follows the view"), tr("Fixed to the survey")});
    lightFrame_->setToolTip(
        tr("Follows the view: the light keeps its place relative to the viewer (the centre is "
           "the headlight). Fixed to the survey: a sun at a map azimuth and elevation, as on a "
           "hill-shaded map, that stays put as the view turns."));
    lightAzimuth_ = new QDoubleSpinBox(body);
    lightAzimuth_->setObjectName(QStringLiteral("lightAzimuth"));
    lightAzimuth_->setDecimals(1);
    lightAzimuth_->setSuffix(QStringLiteral("°"));
    lightAzimuth_->setWrapping(true);
    lightElevation_ = new QDoubleSpinBox(body);
    lightElevation_->setObjectName(QStringLiteral("lightElevation"));
    lightElevation_->setDecimals(1);
    lightElevation_->setRange(-90.0, 90.0);
    lightElevation_->setSuffix(QStringLiteral("°"));
    lightDial_ = new LightDial(body);
    lightDial_->setAllowed(
        [this](const ProjectLight& light) { return !session_->effectiveLight(light).limited; });
    headlight_ = new QPushButton(tr("Headlight"), body);
    headlight_->setObjectName(QStringLiteral("headlight"));
    headlight_->setToolTip(tr("The light from the viewer, as the seed renders it"));
    lightNote_ = new QLabel(body);
    lightNote_->setObjectName(QStringLiteral("lightNote"));
    lightNote_->setWordWrap(true);
    auto* angles = new QHBoxLayout;
    angles->addWidget(lightAzimuth_);
    angles->addWidget(lightElevation_);
    auto* dialRow = new QHBoxLayout;
    dialRow->addWidget(lightDial_, 1);
    dialRow->addWidget(headlight_, 0, Qt::AlignBottom);
    form->addRow(tr("Light"), lightFrame_);
    form->addRow(tr("Azimuth, elevation"), angles);
    form->addRow(dialRow);
    form->addRow(lightNote_);
    form->addRow(tr("Frame time"), timing_);
    setScrollingBody(this, body);
    for (QAbstractSpinBox* box : std::initializer_list<QAbstractSpinBox*>{
             step_, interval_, cone_, absorption_, ambient_, reveal_, zScale_}) {
        box->setKeyboardTracking(false);
        connect(box, &QAbstractSpinBox::editingFinished, this, [this] { gestureField_ = 0; });
    }
    for (QDoubleSpinBox* box : {lightAzimuth_, lightElevation_}) {
        box->setKeyboardTracking(false);
        connect(box, &QAbstractSpinBox::editingFinished, this, [this] { lightGesture_ = 0; });
        connect(box, &QDoubleSpinBox::valueChanged, this, [this] {
            if (syncing_) return;
            if (lightGesture_ == 0) lightGesture_ = ++gesture_;
            ProjectLight after = session_->light();
            after.azimuthDegrees = lightAzimuth_->value();
            after.elevationDegrees = lightElevation_->value();
            if (after.frame == LightFrame::Survey && after.azimuthDegrees >= 360.0)
                after.azimuthDegrees = 0.0;
            changeLight(tr("Move the light"), after, lightGesture_);
        });
    }
    connect(lightFrame_, &QComboBox::currentIndexChanged, this, [this](int index) {
        // A survey sun starts where hill-shaded maps put it, north-west at 45°; the view's
        // light starts as the headlight.
        const ProjectLight after =
            index == 1 ? ProjectLight{LightFrame::Survey, 315.0, 45.0} : ProjectLight{};
        changeLight(tr("Change the light's frame"), after, 0);
    });
    connect(headlight_, &QPushButton::clicked, this,
            [this] { changeLight(tr("Reset the light to the headlight"), ProjectLight{}, 0); });
    connect(lightDial_, &LightDial::pressed, this, [this] { lightGesture_ = ++gesture_; });
    connect(lightDial_, &LightDial::dragged, this, [this](const ProjectLight& light) {
        changeLight(tr("Drag the light"), light, lightGesture_);
    });
    connect(lightDial_, &LightDial::released, this, [this] { lightGesture_ = 0; });
    connect(session_, &SurveySession::lightChanged, this, &RenderParamsDock::syncLight);
    connect(session_, &SurveySession::cameraChanged, this, &RenderParamsDock::syncLight);

    connect(shading_, &QComboBox::currentIndexChanged, this, [this](int index) {
        change(tr("Change shading"), 1, [index](render::RenderParams& p) {
            p.shading = index == 0 ? render::Shading::DirectionalOcclusion
                                   : render::Shading::EmissionAbsorption;
        });
    });
    connect(step_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        change(tr("Change step Δt"), 2,
               [v](render::RenderParams& p) { p.step = static_cast<float>(v); });
    });
    connect(interval_, &QSpinBox::valueChanged, this, [this](int v) {
        change(tr("Change occlusion interval Δb"), 3,
               [v](render::RenderParams& p) { p.occlusionInterval = v; });
    });
    connect(cone_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        change(tr("Change cone angle θ"), 4,
               [v](render::RenderParams& p) { p.coneAngleDegrees = static_cast<float>(v); });
    });
    connect(absorption_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        change(tr("Change absorption"), 5,
               [v](render::RenderParams& p) { p.absorption = static_cast<float>(v); });
    });
    connect(ambient_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        change(tr("Change ambient light"), 6,
               [v](render::RenderParams& p) { p.ambient = static_cast<float>(v); });
    });
    connect(reveal_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        change(tr("Change horizon reveal"), 7,
               [v](render::RenderParams& p) { p.surfaceReveal = static_cast<float>(v / 100.0); });
    });
    // The Z scale is how the survey is looked at, like the camera: not an undoable edit.
    connect(zScale_, &QDoubleSpinBox::valueChanged, this, [this](double v) {
        if (!syncing_) session_->setVerticalScale(v);
    });
    connect(session_, &SurveySession::verticalScaleChanged, this, &RenderParamsDock::sync);
    connect(planes_, &QCheckBox::toggled, session_, &SurveySession::setSlicePlanesShown);
    connect(session_, &SurveySession::slicePlanesShownChanged, planes_, &QCheckBox::setChecked);
    connect(session_, &SurveySession::renderParamsChanged, this, &RenderParamsDock::sync);
    sync();
}

void RenderParamsDock::changeLight(const QString& text, const ProjectLight& after, int gesture) {
    if (syncing_ || after == session_->light()) return;
    undo_->push(new EditLightCommand(session_, session_->light(), after, text, gesture));
}

void RenderParamsDock::syncLight() {
    if (!lightFrame_) return;
    syncing_ = true;
    const ProjectLight& l = session_->light();
    const bool survey = l.frame == LightFrame::Survey;
    lightFrame_->setCurrentIndex(survey ? 1 : 0);
    lightAzimuth_->setRange(survey ? 0.0 : -180.0, survey ? 359.9 : 180.0);
    lightAzimuth_->setToolTip(survey ? tr("Degrees clockwise from grid north")
                                     : tr("Degrees to the right of the viewer's direction"));
    lightElevation_->setToolTip(survey ? tr("Degrees above the horizontal")
                                       : tr("Degrees above the viewer's direction"));
    lightAzimuth_->setValue(l.azimuthDegrees);
    lightElevation_->setValue(l.elevationDegrees);
    lightDial_->setLight(l);
    lightDial_->update();  // the camera or the cone angle moves the shaded suns
    const render::RenderParams& p = session_->renderParams();
    lightDial_->setMaxTiltDegrees(render::maxLightTiltDegrees(p.coneAngleDegrees));
    headlight_->setEnabled(!l.headlight());
    const render::EffectiveLight used = session_->effectiveLight();
    lightNote_->setText(
        !used.limited ? QString()
        : used.requestedTiltDegrees > 90.0f
            ? tr("Light behind the volume: using %1° from the view instead.")
                  .arg(used.tiltDegrees, 0, 'f', 0)
            : tr("Light %1° off the view, beyond the %2° the cone allows: using %2° instead.")
                  .arg(used.requestedTiltDegrees, 0, 'f', 0)
                  .arg(used.tiltDegrees, 0, 'f', 0));
    lightNote_->setVisible(used.limited);
    syncing_ = false;
}

void RenderParamsDock::change(const QString& text, int field,
                              const std::function<void(render::RenderParams&)>& apply) {
    if (syncing_) return;
    render::RenderParams after = session_->renderParams();
    apply(after);
    // One gesture: steps of one control (arrow clicks, the wheel, typing) until it finishes
    // editing (Enter, or the focus goes elsewhere) or another control changes.
    if (field != gestureField_) ++gesture_, gestureField_ = field;
    undo_->push(new EditRenderParamsCommand(session_, session_->renderParams(), after, text, field,
                                            field == 1 ? 0 : gesture_));
}

void RenderParamsDock::sync() {
    syncing_ = true;
    const render::RenderParams& p = session_->renderParams();
    shading_->setCurrentIndex(p.shading == render::Shading::DirectionalOcclusion ? 0 : 1);
    step_->setValue(p.step);
    interval_->setValue(p.occlusionInterval);
    cone_->setValue(p.coneAngleDegrees);
    absorption_->setValue(p.absorption);
    ambient_->setValue(p.ambient);
    reveal_->setValue(100.0 * p.surfaceReveal);
    zScale_->setValue(session_->verticalScale());
    planes_->setChecked(session_->slicePlanesShown());
    syncing_ = false;
    syncLight();  // the cone angle moves the light's limit
    syncing_ = true;
    // Samples along the volume's diagonal (in world units: Z scaled), the longest ray, at the
    // step the last final frame took.
    const glm::ivec3 d = session_->volumeView().dims;
    const double z = d.x * session_->verticalScale();
    const double diagonal = std::sqrt(z * z + double(d.y) * d.y + double(d.z) * d.z);
    const int samples = static_cast<int>(std::ceil(diagonal / (worldStep() * finalStepFactor_)));
    samples_->setText(finalStepFactor_ == 1 ? tr("up to %1").arg(samples)
                                            : tr("up to %1 at level %2 (%3× Δt)")
                                                  .arg(samples)
                                                  .arg(std::countr_zero(unsigned(finalStepFactor_)))
                                                  .arg(finalStepFactor_));
    samples_->setToolTip(
        finalStepFactor_ == 1
            ? QString()
            : tr("A streamed survey's frame counts the step in voxels of the finest level of "
                 "detail it reads, so that no level is sampled more finely than its voxels."));
    syncing_ = false;
}

double RenderParamsDock::worldStep() const {
    return session_->renderParams().step * std::min(1.0, session_->verticalScale());
}

void RenderParamsDock::showFrameTime(render::Quality quality, double milliseconds,
                                     const QString& backend, float step) {
    if (!timing_ || !session_) return;
    if (quality == render::Quality::Final && step > 0.0f) {
        // A power of two: the frame's level of detail.
        const int factor =
            1 << std::clamp(static_cast<int>(std::lround(std::log2(step / worldStep()))), 0, 16);
        if (factor != finalStepFactor_) {
            finalStepFactor_ = factor;
            sync();
        }
    }
    (quality == render::Quality::Interactive ? interactiveMs_ : finalMs_) = milliseconds;
    timing_->setText(tr("%1 ms final, %2 ms interactive (%3)")
                         .arg(finalMs_, 0, 'f', 0)
                         .arg(interactiveMs_, 0, 'f', 0)
                         .arg(backend));
}

// --- Base map ---------------------------------------------------------------------------------

BaseMapView::BaseMapView(SurveySession* session, QWidget* parent)
    : QWidget(parent), session_(session) {
    setObjectName(QStringLiteral("baseMapView"));
    setMinimumSize(160, 140);
    setMouseTracking(true);
    connect(session_, &SurveySession::positionChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::cursorChanged, this, [this](QObject* source) {
        if (source != this) update();
    });
    connect(session_, &SurveySession::horizonsChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::horizonChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::activeHorizonChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::horizonDisplayChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::transferFunctionChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::linesChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::activeLineChanged, this, qOverload<>(&QWidget::update));
}

const HorizonGrid* BaseMapView::isochron() const {
    const int top = session_->activeHorizon(), base = isochronBase();
    if (top < 0 || base < 0 || base == top) return nullptr;
    const std::pair key{session_->horizonEntry(top).revision,
                        session_->horizonEntry(base).revision};
    if (key != isochronKey_) {
        isochron_ = isochronGrid(session_->horizon(top).grid, session_->horizon(base).grid);
        isochronKey_ = key;
        isochronLow_ = INFINITY, isochronHigh_ = -INFINITY;
        for (int64_t i = 0; i < isochron_.size(); ++i)
            if (isochron_.cells[static_cast<std::size_t>(i)] != HorizonCell::Undefined) {
                const double v = isochron_.z[static_cast<std::size_t>(i)];
                isochronLow_ = std::min(isochronLow_, v),
                isochronHigh_ = std::max(isochronHigh_, v);
            }
    }
    return &isochron_;
}

void BaseMapView::setIsochronBase(int horizon) {
    isochronBaseId_ =
        horizon >= 0 && horizon < session_->horizonCount() ? session_->horizonEntry(horizon).id : 0;
    update();
}

int BaseMapView::isochronBase() const {
    for (int i = 0; i < session_->horizonCount(); ++i)
        if (isochronBaseId_ != 0 && session_->horizonEntry(i).id == isochronBaseId_) return i;
    return -1;
}

const HorizonGrid* BaseMapView::mappedGrid() const {
    if (const HorizonGrid* g = isochron()) return g;
    const int index = session_->activeHorizon();
    return index < 0 ? nullptr : &session_->horizon(index).grid;
}

QString BaseMapView::mapTitle() const {
    const int index = session_->activeHorizon();
    if (index < 0) return {};
    const QString top = QString::fromStdString(session_->horizon(index).name);
    if (!isochron()) return top;
    return tr("Isochron %1 → %2")
        .arg(top, QString::fromStdString(session_->horizon(isochronBase()).name));
}

const QImage& BaseMapView::horizonImage() const {
    // An isochron: thin to thick in the depth colours, over its own range.
    if (const HorizonGrid* g = isochron()) {
        if (!imageIsIsochron_ || imageIsochronKey_ != isochronKey_) {
            imageIsIsochron_ = true;
            imageIsochronKey_ = isochronKey_;
            horizonData_ = nullptr;
            horizonImage_ = QImage(static_cast<int>(g->crosslines), static_cast<int>(g->inlines),
                                   QImage::Format_ARGB32);
            horizonImage_.fill(Qt::transparent);
            const double span = std::max(isochronHigh_ - isochronLow_, 1e-12);
            for (int64_t il = 0; il < g->inlines; ++il) {
                auto* line = reinterpret_cast<QRgb*>(horizonImage_.scanLine(static_cast<int>(il)));
                for (int64_t xl = 0; xl < g->crosslines; ++xl) {
                    if (!g->defined(il, xl)) continue;
                    const auto c = depthColour((g->at(il, xl) - isochronLow_) / span);
                    line[xl] = qRgba(c[0], c[1], c[2], 230);
                }
            }
        }
        return horizonImage_;
    }
    // The colours the 3D view gives the active horizon (by Z or by the amplitude along it), so
    // that the map and its legend follow "3D and map colour by".
    const int index = session_->activeHorizon();
    std::shared_ptr<const SurveySession::SurfaceData> data =
        index < 0 ? nullptr : session_->surfaceData(session_->horizonEntry(index));
    if (data == horizonData_ && !imageIsIsochron_) return horizonImage_;
    imageIsIsochron_ = false;
    horizonData_ = data;
    horizonImage_ = QImage();
    if (!data || data->empty) return horizonImage_;
    const HorizonGrid& g = session_->horizon(index).grid;
    horizonImage_ =
        QImage(static_cast<int>(g.crosslines), static_cast<int>(g.inlines), QImage::Format_ARGB32);
    horizonImage_.fill(Qt::transparent);
    for (int64_t il = 0; il < g.inlines; ++il) {
        auto* line = reinterpret_cast<QRgb*>(horizonImage_.scanLine(static_cast<int>(il)));
        for (int64_t xl = 0; xl < g.crosslines; ++xl) {
            if (!g.defined(il, xl)) continue;
            const uint8_t* c = data->colours.data() + 3 * g.index(il, xl);
            line[xl] = qRgba(c[0], c[1], c[2],
                             g.cells[g.index(il, xl)] == HorizonCell::Interpolated ? 150 : 230);
        }
    }
    return horizonImage_;
}

void BaseMapView::setContours(bool shown, double interval) {
    contoursShown_ = shown;
    contourSetting_ = std::isfinite(interval) && interval > 0.0 ? interval : 0.0;
    contoursKey_ = {0, 0};  // computed again at the next paint
    update();
}

double BaseMapView::contourInterval() const {
    if (contourSetting_ > 0.0) return contourSetting_;
    const HorizonGrid* mapped = mappedGrid();
    if (!mapped) return 0.0;
    const HorizonGrid& g = *mapped;
    double lo = INFINITY, hi = -INFINITY;
    for (int64_t i = 0; i < g.size(); ++i)
        if (g.cells[static_cast<std::size_t>(i)] != HorizonCell::Undefined)
            lo = std::min<double>(lo, g.z[static_cast<std::size_t>(i)]),
            hi = std::max<double>(hi, g.z[static_cast<std::size_t>(i)]);
    return lo < hi ? roundContourInterval(lo, hi, 10) : 0.0;
}

const std::vector<ContourLevel>& BaseMapView::contours() const {
    static const std::vector<ContourLevel> none;
    const int index = session_->activeHorizon();
    const HorizonGrid* grid = mappedGrid();
    if (!contoursShown_ || index < 0 || !grid) return none;
    // The grids' revisions: a horizon's own (and 0), or the isochron's two.
    const std::pair key =
        isochron() ? isochronKey_ : std::pair{session_->horizonEntry(index).revision, uint64_t{0}};
    const double interval = contourInterval();
    if (key != contoursKey_ || interval != contoursInterval_) {
        contoursKey_ = key;
        contoursInterval_ = interval;
        contours_.clear();
        if (interval > 0.0) {
            // An interval too fine for the horizon's range (typed in): none rather than
            // thousands; the dock's box keeps the typed value so the user sees why.
            try {
                contours_ = contourLevels(*grid, interval);
            } catch (const Error&) {
                contours_.clear();
            }
        }
    }
    return contours_;
}

std::vector<BaseMapView::Text> BaseMapView::contourLabels() const {
    std::vector<Text> labels;
    const auto& levels = contours();
    if (levels.empty()) return labels;
    const Survey& s = session_->survey();
    const QFontMetricsF metrics(labelFont());
    const double interval = contourInterval();
    const QRectF plot = layout().plot;
    for (const ContourLevel& level : levels) {
        const long step = std::lround(level.value / interval);
        if (step % 5 != 0 || level.segments.empty()) continue;  // index contours only
        // Up to three labels, spread along the level's segments, none on another.
        const std::size_t n = level.segments.size();
        for (std::size_t k : {n / 4, n / 2, 3 * n / 4}) {
            const ContourSegment& seg = level.segments[std::min(k, n - 1)];
            const QPointF p =
                toWidget(s.transform.toXY(s.inlines.lineAt((seg.il0 + seg.il1) / 2),
                                          s.crosslines.lineAt((seg.xl0 + seg.xl1) / 2)));
            const QString text = QString::number(level.value, 'g', 6);
            const QSizeF size(metrics.horizontalAdvance(text) + 4, metrics.height());
            const QRectF rect(p - QPointF(size.width() / 2, size.height() / 2), size);
            if (!plot.contains(rect)) continue;
            bool clear = true;
            for (const Text& t : labels) clear = clear && !t.rect.intersects(rect);
            if (clear) labels.push_back({text, rect});
        }
    }
    return labels;
}

QString BaseMapView::cornerText(int corner) const {
    const auto c = session_->survey().corners()[static_cast<std::size_t>(corner)];
    return QStringLiteral("%1/%2").arg(c.il).arg(c.xl);
}

BaseMapView::Frame BaseMapView::frame() const {
    const auto corners = session_->survey().corners();
    double minX = 1e300, maxX = -1e300, minY = 1e300, maxY = -1e300;
    for (const auto& c : corners) {
        minX = std::min(minX, c.xy.x), maxX = std::max(maxX, c.xy.x);
        minY = std::min(minY, c.xy.y), maxY = std::max(maxY, c.xy.y);
    }
    // Margins for the grid's labels: northings left (as wide as the widest the survey can show),
    // eastings below.
    const QFontMetricsF grid(labelFont());
    const QString widestNorthing =
        QString::number(std::max(std::abs(minY), std::abs(maxY)), 'f', 0) +
        (minY < 0 ? QStringLiteral("-0") : QStringLiteral("0"));  // a digit to spare
    const double northingWidth = grid.horizontalAdvance(widestNorthing) + 6.0;
    const QRectF plot(northingWidth, 4.0, std::max(1.0, width() - northingWidth - 4.0),
                      std::max(1.0, height() - 4.0 - (grid.height() + 4.0)));
    // Inside the plot, room around the outline for the corner labels (placed outwards), the north
    // arrow (top right), the scale bar (bottom left) and, with a horizon map, its legend (top).
    const QFontMetricsF text(font());
    double cornerWidth = 0;
    for (int i = 0; i < 4; ++i)
        cornerWidth = std::max(cornerWidth, text.horizontalAdvance(cornerText(i)));
    const double side = cornerWidth + 6.0;
    const double top = text.height() + 4.0 + (horizonImage().isNull() ? 0.0 : legendHeight(text));
    const double bottom = text.height() + 4.0 + grid.height() + 12.0;  // corner label, scale bar
    QRectF fit = plot.adjusted(side, top, -(side + 26.0), -bottom);    // right: label, arrow
    if (fit.width() < 20 || fit.height() < 20) fit = plot.adjusted(4, 4, -4, -4);
    const double scale = std::min(fit.width() / std::max(maxX - minX, 1e-9),
                                  fit.height() / std::max(maxY - minY, 1e-9));
    // Centre the outline; Y grows upwards on the map.
    const double offsetX = fit.center().x() - scale * (minX + maxX) / 2.0;
    const double offsetY = fit.center().y() + scale * (minY + maxY) / 2.0;
    return {scale, offsetX, offsetY, plot};
}

QPointF BaseMapView::toWidget(XY xy) const {
    const Frame f = frame();
    return {f.offsetX + f.scale * xy.x, f.offsetY - f.scale * xy.y};
}

QFont BaseMapView::labelFont() const {
    QFont small = font();
    small.setPointSizeF(small.pointSizeF() * 0.8);
    return small;
}

BaseMapView::MapRect BaseMapView::visibleMap() const {
    const Frame f = frame();
    return {(f.plot.left() - f.offsetX) / f.scale, (f.plot.right() - f.offsetX) / f.scale,
            (f.offsetY - f.plot.bottom()) / f.scale, (f.offsetY - f.plot.top()) / f.scale};
}

double BaseMapView::gridStep() const {
    const Frame f = frame();
    const MapRect m = visibleMap();
    // The widest label the grid can have (eastings and northings of the view), with a gap.
    const double extent =
        std::max({std::abs(m.x0), std::abs(m.x1), std::abs(m.y0), std::abs(m.y1)});
    const double labelPixels =
        QFontMetricsF(labelFont()).horizontalAdvance(QString::number(extent, 'f', 0)) + 8.0;
    const double least = std::max(f.plot.width() / f.scale / 5.0, labelPixels / f.scale);
    const double magnitude = std::pow(10.0, std::floor(std::log10(std::max(least, 1e-9))));
    const double ratio = least / magnitude;  // in [1, 10)
    return (ratio <= 1 ? 1 : ratio <= 2 ? 2 : ratio <= 5 ? 5 : 10) * magnitude;
}

BaseMapView::Layout BaseMapView::layout() const {
    Layout out;
    const Frame f = frame();
    out.plot = f.plot;
    const QFontMetricsF grid(labelFont()), text(font());
    const double step = gridStep();
    const auto [x0, x1, y0, y1] = visibleMap();
    // Eastings centred under their lines, northings right-aligned beside theirs; a label that
    // would leave the widget or run into the previous one is left out.
    for (double gx = std::ceil(x0 / step) * step; gx <= x1; gx += step) {
        const QString label = QString::number(gx, 'f', 0);
        const double w = grid.horizontalAdvance(label), x = toWidget({gx, y0}).x();
        const QRectF r(x - w / 2, f.plot.bottom() + 2, w, grid.height());
        if (r.left() < f.plot.left() - 2 || r.right() > width()) continue;
        if (!out.eastings.empty() && out.eastings.back().rect.right() + 4 > r.left()) continue;
        out.eastings.push_back({label, r});
    }
    for (double gy = std::ceil(y0 / step) * step; gy <= y1; gy += step) {
        const QString label = QString::number(gy, 'f', 0);
        const double w = grid.horizontalAdvance(label), y = toWidget({x0, gy}).y();
        const QRectF r(f.plot.left() - 3 - w, y - grid.height() / 2, w, grid.height());
        if (r.top() < 0 || r.bottom() > f.plot.bottom()) continue;
        out.northings.push_back({label, r});
    }
    // Corner labels outwards from the outline's centre, kept inside the plot.
    const auto corners = session_->survey().corners();
    QPointF centre(0, 0);
    for (const auto& c : corners) centre += toWidget(c.xy) / 4.0;
    for (int i = 0; i < 4; ++i) {
        const QPointF p = toWidget(corners[static_cast<std::size_t>(i)].xy);
        const QString label = cornerText(i);
        const QSizeF size(text.horizontalAdvance(label), text.height());
        QPointF topLeft(p.x() >= centre.x() ? p.x() + 4 : p.x() - 4 - size.width(),
                        p.y() < centre.y() ? p.y() - 2 - size.height() : p.y() + 2);
        topLeft.setX(std::clamp(topLeft.x(), f.plot.left() + 1,
                                std::max(f.plot.left() + 1, f.plot.right() - 1 - size.width())));
        topLeft.setY(std::clamp(topLeft.y(), f.plot.top() + 1,
                                std::max(f.plot.top() + 1, f.plot.bottom() - 1 - size.height())));
        out.corners.push_back({label, QRectF(topLeft, size)});
    }
    out.northArrow = QRectF(f.plot.right() - 24, f.plot.top() + 2, 20, 44);
    // The scale bar: one grid step, bottom left of the plot, its label above it.
    out.scaleBar = QRectF(f.plot.left() + 8, f.plot.bottom() - 10 - grid.height(),
                          std::min(step * f.scale, f.plot.width() - 40), grid.height() + 6);
    if (!horizonImage().isNull())
        out.legend = QRectF(f.plot.left() + 6, f.plot.top() + 2,
                            std::min(200.0, f.plot.width() - 40), legendHeight(text));
    return out;
}

void BaseMapView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.fillRect(rect(), QColor(250, 250, 248));
    const Survey& s = session_->survey();
    const Layout l = layout();
    const double gridStep = this->gridStep();
    const auto [x0, x1, y0, y1] = visibleMap();
    // Coordinate grid at round numbers, inside the plot; labels in the margins.
    painter.save();
    painter.setClipRect(l.plot);
    painter.setPen(QPen(QColor(220, 220, 215), 1.0));
    for (double gx = std::ceil(x0 / gridStep) * gridStep; gx <= x1; gx += gridStep)
        painter.drawLine(toWidget({gx, y0}), toWidget({gx, y1}));
    for (double gy = std::ceil(y0 / gridStep) * gridStep; gy <= y1; gy += gridStep)
        painter.drawLine(toWidget({x0, gy}), toWidget({x1, gy}));
    painter.restore();
    painter.setPen(QPen(QColor(190, 190, 185), 1.0));
    painter.drawRect(l.plot);
    painter.setFont(labelFont());
    painter.setPen(QColor(120, 120, 115));
    for (const Text& t : l.eastings) painter.drawText(t.rect, Qt::AlignCenter, t.text);
    for (const Text& t : l.northings)
        painter.drawText(t.rect, Qt::AlignRight | Qt::AlignVCenter, t.text);
    painter.setFont(font());
    painter.setClipRect(l.plot);
    // Survey outline.
    const auto corners = s.corners();
    QPolygonF outline;
    for (const auto& c : corners) outline << toWidget(c.xy);
    painter.setPen(QPen(QColor(40, 60, 110), 2.0));
    painter.setBrush(QColor(200, 210, 235, 120));
    painter.drawPolygon(outline);
    // The active horizon's map: image pixel (xl, il) onto its bin, through the survey's affine
    // transform; its legend (name, coverage, colour scale) at the top.
    if (const QImage& map = horizonImage(); !map.isNull()) {
        auto at = [&](double il, double xl) {
            return toWidget(s.transform.toXY(s.inlines.lineAt(il), s.crosslines.lineAt(xl)));
        };
        const QPointF a = at(-0.5, -0.5), u = at(-0.5, 0.5) - a, v = at(0.5, -0.5) - a;
        painter.save();
        painter.setTransform(QTransform(u.x(), u.y(), v.x(), v.y(), a.x(), a.y()), true);
        painter.drawImage(QPointF(0, 0), map);
        painter.restore();
        // Contours over the map: thin lines, each fifth level heavier and labelled.
        if (const auto& levels = contours(); !levels.empty()) {
            const double interval = contourInterval();
            auto atIndex = [&](double il, double xl) {
                return toWidget(s.transform.toXY(s.inlines.lineAt(il), s.crosslines.lineAt(xl)));
            };
            for (const ContourLevel& level : levels) {
                const bool index = std::lround(level.value / interval) % 5 == 0;
                painter.setPen(QPen(QColor(30, 30, 30, index ? 220 : 150), index ? 1.4 : 0.8));
                for (const ContourSegment& seg : level.segments)
                    painter.drawLine(atIndex(seg.il0, seg.xl0), atIndex(seg.il1, seg.xl1));
            }
            painter.setFont(labelFont());
            for (const Text& t : contourLabels()) {
                painter.fillRect(t.rect, QColor(250, 250, 248, 220));
                painter.setPen(QColor(30, 30, 30));
                painter.drawText(t.rect, Qt::AlignCenter, t.text);
            }
            painter.setFont(font());
        }
        paintLegend(painter, l.legend);
    }
    painter.setPen(QColor(30, 30, 40));
    for (const Text& t : l.corners) painter.drawText(t.rect, Qt::AlignCenter, t.text);
    // The current inline and crossline.
    const int il = static_cast<int>(s.inlines.lineAt(session_->index(SliceAxis::Inline)));
    const int xl = static_cast<int>(s.crosslines.lineAt(session_->index(SliceAxis::Crossline)));
    painter.setPen(QPen(QColor(200, 40, 30), 1.5));
    painter.drawLine(toWidget(s.transform.toXY(il, s.crosslines.first)),
                     toWidget(s.transform.toXY(il, s.crosslines.last)));
    painter.setPen(QPen(QColor(30, 120, 40), 1.5));
    painter.drawLine(toWidget(s.transform.toXY(s.inlines.first, xl)),
                     toWidget(s.transform.toXY(s.inlines.last, xl)));
    paintLines(painter);
    // Cursor.
    if (const auto& cursor = session_->cursor()) {
        const QPointF q = toWidget(
            s.transform.toXY(s.inlines.lineAt(cursor->il), s.crosslines.lineAt(cursor->xl)));
        painter.setPen(QPen(QColor(230, 160, 0), 1.5));
        painter.setBrush(Qt::NoBrush);
        painter.drawEllipse(q, 4, 4);
    }
    // North arrow (grid north is up) and scale bar.
    painter.setPen(QPen(QColor(30, 30, 40), 1.5));
    painter.setBrush(QColor(30, 30, 40));
    const QRectF n = l.northArrow;
    const QPointF top(n.center().x(), n.top() + 2), bottom(n.center().x(), n.top() + 28);
    painter.drawLine(bottom, top);
    painter.drawPolygon(QPolygonF({top, top + QPointF(-5, 9), top + QPointF(5, 9)}));
    painter.drawText(QRectF(n.left(), n.top() + 28, n.width(), n.height() - 28), Qt::AlignCenter,
                     QStringLiteral("N"));
    const QRectF b = l.scaleBar;
    const double barY = b.bottom() - 3;
    painter.drawLine(QPointF(b.left(), barY), QPointF(b.right(), barY));
    painter.drawLine(QPointF(b.left(), barY - 4), QPointF(b.left(), barY + 3));
    painter.drawLine(QPointF(b.right(), barY - 4), QPointF(b.right(), barY + 3));
    painter.setFont(labelFont());
    const double barMetres = gridStep;
    painter.drawText(QRectF(b.left() + 3, b.top() - 3, 200, b.height() - 3),
                     Qt::AlignLeft | Qt::AlignTop,
                     barMetres >= 1000 ? QStringLiteral("%1 km").arg(barMetres / 1000.0)
                                       : QStringLiteral("%1 m").arg(barMetres));
}

void BaseMapView::paintLines(QPainter& painter) const {
    const Survey& s = session_->survey();
    auto at = [&](const LineNode& n) {
        return toWidget(s.transform.toXY(n.inlineNumber, n.crosslineNumber));
    };
    painter.save();
    // The active line last, over any other on the same path.
    std::vector<int> order;
    for (int i = 0; i < session_->lineCount(); ++i)
        if (i != session_->activeLine()) order.push_back(i);
    if (session_->activeLine() >= 0) order.push_back(session_->activeLine());
    for (int i : order) {
        const ArbitraryLine& line = session_->line(i);
        const bool active = i == session_->activeLine();
        QPolygonF polyline;
        for (const LineNode& n : line.nodes) polyline << at(n);
        painter.setPen(
            QPen(active ? QColor(235, 120, 0) : QColor(120, 60, 150), active ? 2.5 : 1.5));
        painter.setBrush(Qt::NoBrush);
        painter.drawPolyline(polyline);
        painter.setBrush(painter.pen().color());
        for (const QPointF& p : polyline) painter.drawEllipse(p, 2.5, 2.5);
        painter.setPen(QColor(30, 30, 40));
        painter.drawText(polyline.front() + QPointF(5, -5), QString::fromStdString(line.name));
    }
    if (drawing_ && !drawn_.empty()) {
        QPolygonF polyline;
        for (const XY& p : drawn_) polyline << toWidget(p);
        if (rubberBand_) polyline << *rubberBand_;
        painter.setPen(QPen(QColor(235, 120, 0), 2.0, Qt::DashLine));
        painter.setBrush(Qt::NoBrush);
        painter.drawPolyline(polyline);
    }
    painter.restore();
}

XY BaseMapView::toMap(QPointF position) const {
    const Frame f = frame();
    return {(position.x() - f.offsetX) / f.scale, (f.offsetY - position.y()) / f.scale};
}

void BaseMapView::setDrawing(bool on) {
    if (on == drawing_) return;
    drawing_ = on;
    drawn_.clear();
    rubberBand_.reset();
    setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor);
    if (on) setFocus(Qt::OtherFocusReason);  // Enter and Escape
    emit drawingChanged(on);
    update();
}

void BaseMapView::finishDrawing() {
    std::vector<XY> nodes = std::move(drawn_);
    setDrawing(false);
    if (nodes.size() < 2) return;
    const Survey& s = session_->survey();
    ArbitraryLine line;
    line.name = tr("Line %1").arg(session_->lineCount() + 1).toStdString();
    for (const XY& p : nodes) {
        const InlineCrossline lines = s.transform.toInlineCrossline(p.x, p.y);
        line.nodes.push_back({lines.il, lines.xl});
    }
    emit lineDrawn(line);
}

void BaseMapView::mousePressEvent(QMouseEvent* event) {
    if (!drawing_) return QWidget::mousePressEvent(event);
    if (event->button() == Qt::RightButton) return finishDrawing();
    if (event->button() != Qt::LeftButton) return;
    const XY p = toMap(event->position());
    // The second click of a double-click lands on the node the first one added.
    if (drawn_.empty() || std::hypot(p.x - drawn_.back().x, p.y - drawn_.back().y) > 1e-9)
        drawn_.push_back(p);
    update();
}

void BaseMapView::mouseDoubleClickEvent(QMouseEvent* event) {
    if (!drawing_) return QWidget::mouseDoubleClickEvent(event);
    mousePressEvent(event);
    finishDrawing();
}

void BaseMapView::keyPressEvent(QKeyEvent* event) {
    if (drawing_ && (event->key() == Qt::Key_Return || event->key() == Qt::Key_Enter))
        return finishDrawing();
    if (drawing_ && event->key() == Qt::Key_Escape) return setDrawing(false);
    QWidget::keyPressEvent(event);
}

double BaseMapView::legendHeight(const QFontMetricsF& text) const {
    return text.height() + 10.0 + QFontMetricsF(labelFont()).height();
}

void BaseMapView::paintLegend(QPainter& painter, const QRectF& r) const {
    const HorizonGrid& grid = *mappedGrid();
    const bool amplitude = !imageIsIsochron_ && horizonData_ &&
                           horizonData_->colouring == SurveySession::HorizonColouring::Amplitude;
    const double coverage =
        100.0 * double(grid.definedCount()) / double(std::max<int64_t>(1, grid.size()));
    const QFontMetricsF text(font());
    painter.save();
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(250, 250, 248, 220));
    painter.drawRect(r.adjusted(-3, -1, 3, 1));
    painter.setPen(QColor(30, 30, 40));
    painter.drawText(
        QRectF(r.left(), r.top(), r.width(), text.height()), Qt::AlignLeft | Qt::AlignVCenter,
        text.elidedText((amplitude ? tr("%1 amplitude, %2 % covered") : tr("%1, %2 % covered"))
                            .arg(mapTitle())
                            .arg(coverage, 0, 'f', 1),
                        Qt::ElideRight, r.width()));
    // The colour scale: shallow to deep in Z, or the transfer function's colours over its range,
    // the range's ends under it.
    const QRectF bar(r.left(), r.top() + text.height() + 2, r.width(), 6);
    QLinearGradient gradient(bar.topLeft(), bar.topRight());
    const TransferFunction& tf = session_->transferFunction();
    for (int i = 0; i <= 16; ++i) {
        const double t = i / 16.0;
        const auto c =
            amplitude ? tf.color8(tf.valueMin + t * (tf.valueMax - tf.valueMin)) : depthColour(t);
        gradient.setColorAt(t, QColor(c[0], c[1], c[2]));
    }
    painter.setPen(Qt::NoPen);
    painter.setBrush(gradient);
    painter.drawRect(bar);
    painter.setPen(QColor(30, 30, 40));
    painter.setFont(labelFont());
    const QRectF under(r.left(), bar.bottom() + 1, r.width(), r.bottom() - bar.bottom() - 1);
    const auto [low, high] = legendEnds();
    painter.drawText(under, Qt::AlignLeft | Qt::AlignVCenter, low);
    painter.drawText(under, Qt::AlignRight | Qt::AlignVCenter, high);
    painter.restore();
}

std::pair<QString, QString> BaseMapView::legendEnds() const {
    if (horizonImage().isNull()) return {};
    if (imageIsIsochron_) {
        const QString unit = QString::fromLatin1(toString(session_->survey().z.unit));
        return {QStringLiteral("%1 %2").arg(isochronLow_, 0, 'f', 0).arg(unit),
                QStringLiteral("%1 %2").arg(isochronHigh_, 0, 'f', 0).arg(unit)};
    }
    if (horizonData_->colouring == SurveySession::HorizonColouring::Amplitude) {
        const TransferFunction& tf = session_->transferFunction();
        return {QString::number(tf.valueMin, 'g', 4), QString::number(tf.valueMax, 'g', 4)};
    }
    const ZAxis& z = session_->survey().z;
    const QString unit = QString::fromLatin1(toString(z.unit));
    const double lo = z.valueAt(horizonData_->minHeight), hi = z.valueAt(horizonData_->maxHeight);
    return {QStringLiteral("%1 %2").arg(std::min(lo, hi), 0, 'f', 0).arg(unit),
            QStringLiteral("%1 %2").arg(std::max(lo, hi), 0, 'f', 0).arg(unit)};
}

void BaseMapView::mouseMoveEvent(QMouseEvent* event) {
    if (drawing_) {
        rubberBand_ = event->position();
        update();
    }
    const Frame f = frame();
    const XY xy{(event->position().x() - f.offsetX) / f.scale,
                (f.offsetY - event->position().y()) / f.scale};
    const Survey& s = session_->survey();
    const InlineCrossline lines = s.transform.toInlineCrossline(xy.x, xy.y);
    const double il = s.inlines.indexOf(lines.il), xl = s.crosslines.indexOf(lines.xl);
    if (il < -0.5 || xl < -0.5 || il > s.inlines.count() - 0.5 || xl > s.crosslines.count() - 0.5) {
        session_->setCursor(std::nullopt, this);
        return;
    }
    session_->setCursor(SurveyPoint{il, xl, static_cast<double>(session_->index(SliceAxis::Time))},
                        this);
}

void BaseMapView::leaveEvent(QEvent*) {
    session_->setCursor(std::nullopt, this);
}

BaseMapDock::BaseMapDock(QUndoStack* undo, QWidget* parent)
    : SessionDock(tr("Base map"), parent), undo_(undo) {
    setObjectName(QStringLiteral("baseMapDock"));
}

void BaseMapDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    view_ = nullptr;
    if (!session_) return;
    auto* body = new QWidget(this);
    auto* column = new QVBoxLayout(body);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(2);
    auto* controls = new QHBoxLayout;
    controls->setContentsMargins(6, 2, 6, 0);
    auto* shown = new QCheckBox(tr("Contours"), body);
    shown->setObjectName(QStringLiteral("contoursShown"));
    shown->setToolTip(tr("Contours of the active horizon on the map"));
    auto* interval = new QDoubleSpinBox(body);
    interval->setObjectName(QStringLiteral("contourInterval"));
    interval->setRange(0.0, 1e6);
    interval->setDecimals(2);
    interval->setSpecialValueText(tr("auto"));
    interval->setSuffix(QStringLiteral(" ") +
                        QString::fromLatin1(toString(session_->survey().z.unit)));
    interval->setToolTip(tr("Contour interval (auto: about ten contours over the horizon)"));
    controls->addWidget(shown);
    controls->addWidget(new QLabel(tr("every"), body));
    controls->addWidget(interval);
    controls->addStretch(1);
    auto* draw = new QToolButton(body);
    draw->setObjectName(QStringLiteral("drawLine"));
    draw->setText(tr("Draw Line"));
    draw->setCheckable(true);
    draw->setToolTip(
        tr("Draw an arbitrary line: click its nodes on the map, double-click or "
           "press Enter to end it, Escape to drop it"));
    controls->addWidget(draw);
    column->addLayout(controls);
    // What the map shows, and its export.
    auto* mapRow = new QHBoxLayout;
    mapRow->setContentsMargins(6, 0, 6, 0);
    mapChoice_ = new QComboBox(body);
    mapChoice_->setObjectName(QStringLiteral("mapContent"));
    mapChoice_->setToolTip(
        tr("The active horizon's Z, or the isochron from it down to another "
           "horizon"));
    auto* exportMap = new QToolButton(body);
    exportMap->setObjectName(QStringLiteral("exportMap"));
    exportMap->setText(tr("Export Map…"));
    exportMap->setToolTip(tr("What the map shows as a ZMAP+ or CPS-3 grid"));
    mapRow->addWidget(new QLabel(tr("Map"), body));
    mapRow->addWidget(mapChoice_, 1);
    mapRow->addWidget(exportMap);
    column->addLayout(mapRow);
    view_ = new BaseMapView(session_, body);
    connect(mapChoice_, &QComboBox::activated, this, [this](int item) {
        if (view_) view_->setIsochronBase(mapChoice_->itemData(item).toInt());
    });
    connect(session_, &SurveySession::horizonsChanged, this, &BaseMapDock::refillMapChoice);
    connect(exportMap, &QToolButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(
            this, tr("Export Map"), QStringLiteral("map.zmap"),
            tr("ZMAP+ grids (*.zmap *.dat);;CPS-3 grids (*.cps3 *.grd);;All files (*)"));
        if (path.isEmpty()) return;
        const QString problem = this->exportMap(path);
        emit message(problem.isEmpty() ? tr("Exported the map to %1").arg(path) : problem);
    });
    refillMapChoice();
    connect(draw, &QToolButton::toggled, view_, &BaseMapView::setDrawing);
    connect(view_, &BaseMapView::drawingChanged, draw, &QToolButton::setChecked);
    connect(view_, &BaseMapView::lineDrawn, this, [this](const ArbitraryLine& line) {
        try {
            undo_->push(new AddLineCommand(
                session_, line, -1, tr("Draw line %1").arg(QString::fromStdString(line.name))));
        } catch (const Error&) {
            return;  // all nodes at one place: nothing to add
        }
        emit lineAdded();
    });
    column->addWidget(view_, 1);
    shown->setChecked(contoursShown_);
    interval->setValue(contourInterval_);
    view_->setContours(contoursShown_, contourInterval_);
    auto apply = [this, shown, interval] {
        contoursShown_ = shown->isChecked();
        contourInterval_ = interval->value();
        if (view_) view_->setContours(contoursShown_, contourInterval_);
    };
    connect(shown, &QCheckBox::toggled, this, apply);
    connect(interval, &QDoubleSpinBox::valueChanged, this, apply);
    setWidget(body);
}

void BaseMapDock::refillMapChoice() {
    if (!mapChoice_ || !view_) return;
    const int base = view_->isochronBase();
    const QSignalBlocker block(mapChoice_);
    mapChoice_->clear();
    mapChoice_->addItem(tr("Active horizon (Z)"), -1);
    for (int i = 0; i < session_->horizonCount(); ++i)
        mapChoice_->addItem(
            tr("Isochron down to %1").arg(QString::fromStdString(session_->horizon(i).name)), i);
    mapChoice_->setCurrentIndex(base + 1);
}

QString BaseMapDock::exportMap(const QString& path) {
    const HorizonGrid* grid = view_ ? view_->mappedGrid() : nullptr;
    if (!grid) return tr("No map to export: choose a horizon");
    try {
        const std::filesystem::path file = path.toStdString();
        const MapGrid map =
            mapGridFromHorizon(*grid, session_->survey(), view_->mapTitle().toStdString());
        writeMapGrid(file, map, mapGridFormatOf(file).value_or(MapGridFormat::ZmapPlus));
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

// --- Survey information and readout -----------------------------------------------------------

QString readoutLine(const SurveySession& session, const SurveyPoint& point) {
    const PointReadout r = session.readout(point);
    QString line = QStringLiteral("IL %1  XL %2  Z %3 %4")
                       .arg(r.inlineNumber)
                       .arg(r.crosslineNumber)
                       .arg(r.z, 0, 'g', 10)
                       .arg(QString::fromLatin1(toString(session.survey().z.unit)));
    if (r.amplitude) line += QStringLiteral("  amp %1").arg(*r.amplitude, 0, 'g', 5);
    line += QStringLiteral("  X %1  Y %2").arg(r.xy.x, 0, 'f', 1).arg(r.xy.y, 0, 'f', 1);
    if (r.latLon)
        line += QStringLiteral("  %1° %2°  %3")
                    .arg(r.latLon->lat, 0, 'f', 6)
                    .arg(r.latLon->lon, 0, 'f', 6)
                    .arg(QString::fromStdString(r.mgrs));
    return line;
}

SurveyInfoDock::SurveyInfoDock(QWidget* parent) : SessionDock(tr("Survey"), parent) {
    setObjectName(QStringLiteral("surveyInfoDock"));
}

void SurveyInfoDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    fields_.clear();
    if (!session_) return;
    auto* body = new QWidget(this);
    auto* form = new QFormLayout(body);
    const Survey& s = session_->survey();
    auto fact = [&](const QString& name, const QString& value) {
        auto* label = new QLabel(value, body);
        label->setTextInteractionFlags(Qt::TextSelectableByMouse);
        form->addRow(name, label);
        fields_[name] = label;
    };
    fact(tr("Survey"), QString::fromStdString(s.name));
    if (session_->geoReference())
        fact(tr("CRS"), QStringLiteral("EPSG:%1 %2")
                            .arg(*s.epsg)
                            .arg(QString::fromStdString(session_->geoReference()->crsName())));
    else if (!session_->crsProblem().empty())
        fact(tr("CRS"), QString::fromStdString(session_->crsProblem()));
    else
        fact(tr("CRS"), tr("none: X/Y only"));
    fact(tr("Inlines"), QStringLiteral("%1–%2 step %3")
                            .arg(s.inlines.first)
                            .arg(s.inlines.last)
                            .arg(s.inlines.step));
    fact(tr("Crosslines"), QStringLiteral("%1–%2 step %3")
                               .arg(s.crosslines.first)
                               .arg(s.crosslines.last)
                               .arg(s.crosslines.step));
    fact(tr("Z"), QStringLiteral("%1–%2 %3, step %4")
                      .arg(s.z.start)
                      .arg(s.z.last())
                      .arg(QString::fromLatin1(toString(s.z.unit)))
                      .arg(s.z.step));
    fact(tr("Bin size"),
         QStringLiteral("%1 × %2").arg(s.binSize()[0], 0, 'f', 2).arg(s.binSize()[1], 0, 'f', 2));
    fact(tr("Rotation"), QStringLiteral("%1°").arg(s.rotationDegrees(), 0, 'f', 3));
    // The readout's fields are as wide as their widest value from the start, so that the dock
    // is made wide enough for them and a longitude or MGRS reference never needs a scroll bar.
    const std::pair<const char*, QString> readout[] = {
        {"IL", QStringLiteral("-000000")},           {"XL", QStringLiteral("-000000")},
        {"Z value", QStringLiteral("-00000.00 ms")}, {"Amplitude", QStringLiteral("-0.00000e+00")},
        {"X", QStringLiteral("-0000000.00")},        {"Y", QStringLiteral("-0000000.00")},
        {"Latitude", QStringLiteral("-00.0000000")}, {"Longitude", QStringLiteral("-000.0000000")},
        {"MGRS", QStringLiteral("00WWW0000000000")}};
    for (const auto& [name, widest] : readout) {
        const QString title = tr(name);
        fact(title, QStringLiteral("–"));
        QLabel* value = fields_[title];
        // Geographic coordinates name their datum (the readout converts to WGS84).
        if (title == tr("Latitude") || title == tr("Longitude"))
            if (auto* row = qobject_cast<QLabel*>(form->labelForField(value)))
                row->setText(tr("%1 (WGS84)").arg(title));
        value->setObjectName(
            QStringLiteral("readout%1").arg(QString::fromLatin1(name).remove(QLatin1Char(' '))));
        value->setMinimumWidth(value->fontMetrics().horizontalAdvance(widest) + 2);
    }
    setScrollingBody(this, body);
    connect(session_, &SurveySession::cursorChanged, this, &SurveyInfoDock::updateCursor);
}

QString SurveyInfoDock::field(const QString& name) const {
    const auto it = fields_.find(name == QLatin1String("Z") ? tr("Z value") : name);
    return it == fields_.end() ? QString() : it->second->text();
}

void SurveyInfoDock::updateCursor() {
    const auto& cursor = session_->cursor();
    auto set = [&](const QString& name, const QString& value) { fields_[name]->setText(value); };
    if (!cursor) {
        for (const QString& name : {tr("IL"), tr("XL"), tr("Z value"), tr("Amplitude"), tr("X"),
                                    tr("Y"), tr("Latitude"), tr("Longitude"), tr("MGRS")})
            set(name, QStringLiteral("–"));
        return;
    }
    const PointReadout r = session_->readout(*cursor);
    set(tr("IL"), QString::number(r.inlineNumber));
    set(tr("XL"), QString::number(r.crosslineNumber));
    set(tr("Z value"), QStringLiteral("%1 %2")
                           .arg(r.z, 0, 'g', 10)
                           .arg(QString::fromLatin1(toString(session_->survey().z.unit))));
    set(tr("Amplitude"), r.amplitude ? QString::number(*r.amplitude, 'g', 6) : QStringLiteral("–"));
    set(tr("X"), QString::number(r.xy.x, 'f', 2));
    set(tr("Y"), QString::number(r.xy.y, 'f', 2));
    set(tr("Latitude"), r.latLon ? QString::number(r.latLon->lat, 'f', 7) : tr("no CRS"));
    set(tr("Longitude"), r.latLon ? QString::number(r.latLon->lon, 'f', 7) : tr("no CRS"));
    set(tr("MGRS"), r.latLon ? QString::fromStdString(r.mgrs) : QStringLiteral("–"));
}

}  // namespace penumbra::ui
