#include "views/SliceView.h"

#include <QElapsedTimer>
#include <QKeyEvent>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QScrollBar>
#include <QWheelEvent>

#include <algorithm>
#include <cmath>

#include "models/AxisTicks.h"
#include "models/HorizonPicking.h"
#include "penumbra/horizons/Tracker.h"
#include "penumbra/tf/Colormaps.h"
#include "views/SectionPainting.h"

namespace penumbra::ui {
namespace {

constexpr double kBarExtent = 12.0;  // scroll bars and the colour bar, pixels

QString numberText(double v) {
    return QString::number(v, 'f', std::abs(v - std::round(v)) < 1e-6 ? 0 : 2)
        .replace(QLatin1Char('-'), QChar(0x2212));
}

// The time slice's cells in map X/Y: X = x0 + col·xPerCol + row·xPerRow (likewise Y), where the
// column is the crossline index and the row the inline index.
struct MapAffine {
    double x0, xPerCol, xPerRow, y0, yPerCol, yPerRow;
    double minX, maxX, minY, maxY;  // the outline of the cells' outer edges
};

MapAffine mapAffine(const Survey& s) {
    MapAffine m{};
    const XY origin = s.transform.toXY(s.inlines.lineAt(0), s.crosslines.lineAt(0));
    const XY alongXl = s.transform.toXY(s.inlines.lineAt(0), s.crosslines.lineAt(1));
    const XY alongIl = s.transform.toXY(s.inlines.lineAt(1), s.crosslines.lineAt(0));
    m.x0 = origin.x, m.y0 = origin.y;
    m.xPerCol = alongXl.x - origin.x, m.yPerCol = alongXl.y - origin.y;
    m.xPerRow = alongIl.x - origin.x, m.yPerRow = alongIl.y - origin.y;
    m.minX = m.minY = 1e300, m.maxX = m.maxY = -1e300;
    const double cols = s.crosslines.count(), rows = s.inlines.count();
    for (const auto& [c, r] : {std::pair{-0.5, -0.5}, std::pair{cols - 0.5, -0.5},
                               std::pair{cols - 0.5, rows - 0.5}, std::pair{-0.5, rows - 0.5}}) {
        const double x = m.x0 + c * m.xPerCol + r * m.xPerRow;
        const double y = m.y0 + c * m.yPerCol + r * m.yPerRow;
        m.minX = std::min(m.minX, x), m.maxX = std::max(m.maxX, x);
        m.minY = std::min(m.minY, y), m.maxY = std::max(m.maxY, y);
    }
    return m;
}

}  // namespace

SliceView::SliceView(SurveySession* session, SliceAxis axis, QWidget* parent)
    : QWidget(parent),
      session_(session),
      axis_(axis),
      picking_(
          *session,
          {[this](QPointF p) { return std::optional<SurveyPoint>(pointAt(p)); },
           [this](QPointF p) { return axis_ == SliceAxis::Inline ? pointAt(p).xl : pointAt(p).il; },
           [this](Horizon& horizon, QPointF p) { return removePickNear(p, horizon); }},
          tr("Pick"), tr("Paint %1 picks")) {
    setObjectName(QStringLiteral("%1SliceView").arg(axisName(axis)));
    setMinimumSize(200, 140);
    setMouseTracking(true);
    setFocusPolicy(Qt::StrongFocus);
    horizontalBar_ = new QScrollBar(Qt::Horizontal, this);
    verticalBar_ = new QScrollBar(Qt::Vertical, this);
    for (QScrollBar* bar : {horizontalBar_, verticalBar_}) {
        bar->hide();
        connect(bar, &QScrollBar::valueChanged, this, [this] {
            if (syncingBars_) return;
            pan_ = {-double(horizontalBar_->value()), -double(verticalBar_->value())};
            clampPan();
            update();
        });
    }
    rebuildColormap();
    connect(session_, &SurveySession::positionChanged, this, &SliceView::onPositionChanged);
    connect(session_, &SurveySession::sliceLoaded, this, [this](SliceAxis axis) {
        if (axis == axis_) rebuildImage();
    });
    connect(session_, &SurveySession::sliceProgress, this, [this](SliceAxis axis, double f) {
        if (axis != axis_ || shownLevel_ == 0) return;
        fullResolutionRead_ = f;
        update();
    });
    connect(session_, &SurveySession::sliceFailed, this, &SliceView::message);
    connect(session_, &SurveySession::sectionDisplayChanged, this, [this] {
        rebuildColormap();
        rebuildImage();
        clampPan();
        syncScrollBars();
    });
    connect(session_, &SurveySession::cursorChanged, this, [this](QObject* source) {
        if (source != this) update();
    });
    for (auto signal : {&SurveySession::horizonsChanged, &SurveySession::horizonDisplayChanged})
        connect(session_, signal, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::horizonChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::activeHorizonChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::pickingEnabledChanged, this, [this](bool on) {
        setCursor(on && axis_ != SliceAxis::Time ? Qt::CrossCursor : Qt::ArrowCursor);
    });
    rebuildImage();
}

SliceAxis SliceView::horizontalAxis() const {
    return axis_ == SliceAxis::Crossline ? SliceAxis::Inline : SliceAxis::Crossline;
}

SliceAxis SliceView::verticalAxis() const {
    return axis_ == SliceAxis::Time ? SliceAxis::Inline : SliceAxis::Time;
}

bool SliceView::mapOriented() const {
    return axis_ == SliceAxis::Time &&
           session_->sectionDisplay().timeSliceOrientation == TimeSliceOrientation::Map;
}

void SliceView::rebuildColormap() {
    lut_ = sectionColourTable(session_->sectionDisplay());
}

void SliceView::rebuildImage() {
    QElapsedTimer timer;
    timer.start();
    SurveySession::ShownSlice shown = session_->slice(axis_);
    Slice2D& slice = shown.slice;
    shownLevel_ = shown.level;
    fullResolutionRead_ = 0.0;  // until the read of this position reports
    colourSection(slice, lut_, session_->sectionClip(), image_);
    values_ = std::move(slice.values);
    lastUpdateMs_ = static_cast<double>(timer.nsecsElapsed()) / 1e6;
    update();
}

void SliceView::onPositionChanged(SliceAxis axis, int) {
    if (axis == axis_)
        rebuildImage();  // the zoom and pan stay: the interpreter keeps the part looked at
    else
        update();  // only a crosshair moved
}

// --- Geometry -------------------------------------------------------------------------------

QRectF SliceView::plotRect() const {
    // The margins fit the labels' text, and measuring text is slow (it is shaped): they are
    // measured again only when what the labels show changes, not for every point a paint maps
    // (a horizon's line maps each trace; 2000 horizons took seconds a slice).
    MarginKey key{font(), mapOriented(), 0.0, 0.0, session_->sectionClip()};
    if (key.mapOriented) {
        const MapAffine m = mapAffine(session_->survey());
        key.first = std::max(std::abs(m.minY), std::abs(m.maxY));
    } else {
        const AxisValues v = axisValues(session_->survey(), verticalAxis());
        key.first = v.first;
        key.last = v.first + v.step * (v.count - 1);
    }
    if (marginKey_ != key) {
        const QFontMetricsF fm(font());
        // Side labels: as wide as the widest the axis can show, with its title along the edge.
        const double sideLabel =
            key.mapOriented ? fm.horizontalAdvance(numberText(key.first) + QStringLiteral("0"))
                            : std::max(fm.horizontalAdvance(numberText(key.first)),
                                       fm.horizontalAdvance(numberText(key.last)));
        const double barLabel = std::max(fm.horizontalAdvance(amplitudeText(-key.clip)),
                                         fm.horizontalAdvance(amplitudeText(key.clip)));
        margins_ = QMarginsF(fm.height() + 4 + sideLabel + 6, fm.height() + 6,
                             kBarExtent + 6 + kBarExtent + 4 + barLabel + 2, kBarExtent + 2);
        marginKey_ = key;
    }
    return QRectF(margins_.left(), margins_.top(),
                  std::max(1.0, width() - margins_.left() - margins_.right()),
                  std::max(1.0, height() - margins_.top() - margins_.bottom()));
}

QTransform SliceView::indexToContent() const {
    const QRectF plot = plotRect();
    const SectionDisplay& d = session_->sectionDisplay();
    if (mapOriented()) {
        const MapAffine m = mapAffine(session_->survey());
        const double k = std::min(plot.width() / std::max(m.maxX - m.minX, 1e-9),
                                  plot.height() / std::max(m.maxY - m.minY, 1e-9));
        return QTransform(k * m.xPerCol, -k * m.yPerCol, k * m.xPerRow, -k * m.yPerRow,
                          k * (m.x0 - m.minX), k * (m.maxY - m.y0));
    }
    double cellWidth = plot.width() / std::max(1, columns());
    double cellHeight = plot.height() / std::max(1, rows());
    if (d.fixedScale) {
        const double pixelsPerCm = logicalDpiX() / 2.54;
        cellWidth = pixelsPerCm / d.tracesPerCm;
        cellHeight = axis_ == SliceAxis::Time
                         ? cellWidth
                         : pixelsPerCm * std::abs(session_->survey().z.step) / d.zPerCm;
    }
    return QTransform(cellWidth, 0, 0, cellHeight, cellWidth / 2, cellHeight / 2);
}

QSizeF SliceView::contentSize() const {
    const QRectF box =
        indexToContent().mapRect(QRectF(-0.5, -0.5, std::max(1, columns()), std::max(1, rows())));
    return box.size();
}

QTransform SliceView::indexToWidget() const {
    const QRectF plot = plotRect();
    return indexToContent() * QTransform::fromScale(zoom_, zoom_) *
           QTransform::fromTranslate(plot.left() + pan_.x(), plot.top() + pan_.y());
}

void SliceView::clampPan() {
    const QRectF plot = plotRect();
    const QSizeF content = contentSize() * zoom_;
    auto clamp = [](double pan, double view, double extent) {
        return extent <= view ? (view - extent) / 2 : std::clamp(pan, view - extent, 0.0);
    };
    pan_ = {clamp(pan_.x(), plot.width(), content.width()),
            clamp(pan_.y(), plot.height(), content.height())};
}

void SliceView::syncScrollBars() {
    const QRectF plot = plotRect();
    const QSizeF content = contentSize() * zoom_;
    syncingBars_ = true;
    horizontalBar_->setGeometry(
        QRectF(plot.left(), plot.bottom() + 2, plot.width(), kBarExtent).toAlignedRect());
    verticalBar_->setGeometry(
        QRectF(plot.right() + 2, plot.top(), kBarExtent, plot.height()).toAlignedRect());
    // Less than a hundredth of a pixel over is the rounding of a fitted section (cells of
    // plot / columns summed back), nothing to scroll.
    const int overX = static_cast<int>(std::ceil(content.width() - plot.width() - 0.01));
    const int overY = static_cast<int>(std::ceil(content.height() - plot.height() - 0.01));
    horizontalBar_->setVisible(overX > 0);
    verticalBar_->setVisible(overY > 0);
    horizontalBar_->setRange(0, std::max(0, overX));
    verticalBar_->setRange(0, std::max(0, overY));
    horizontalBar_->setPageStep(static_cast<int>(plot.width()));
    verticalBar_->setPageStep(static_cast<int>(plot.height()));
    horizontalBar_->setValue(static_cast<int>(std::lround(-pan_.x())));
    verticalBar_->setValue(static_cast<int>(std::lround(-pan_.y())));
    syncingBars_ = false;
}

bool SliceView::scrollBarsShown() const {
    return !horizontalBar_->isHidden() || !verticalBar_->isHidden();
}

QPointF SliceView::positionOf(double column, double row) const {
    return indexToWidget().map(QPointF(column, row));
}

QPointF SliceView::crosshair() const {
    return positionOf(session_->index(horizontalAxis()), session_->index(verticalAxis()));
}

SurveyPoint SliceView::pointAt(QPointF position) const {
    bool invertible = false;
    const QPointF index = indexToWidget().inverted(&invertible).map(position);
    const double column = index.x(), row = index.y();
    const double here = session_->index(axis_);
    switch (axis_) {
        case SliceAxis::Inline:
            return {here, column, row};
        case SliceAxis::Crossline:
            return {column, here, row};
        case SliceAxis::Time:
            return {row, column, here};
    }
    return {};
}

// --- Axes and colour bar ----------------------------------------------------------------------

QString SliceView::topTitle() const {
    if (mapOriented()) return tr("Easting (m)");
    return horizontalAxis() == SliceAxis::Inline ? tr("IL") : tr("XL");
}

QString SliceView::sideTitle() const {
    if (mapOriented()) return tr("Northing (m)");
    if (verticalAxis() == SliceAxis::Inline) return tr("IL");
    const Survey& s = session_->survey();
    return tr("%1 (%2)")
        .arg(s.z.domain == ZDomain::Time ? tr("Time") : tr("Depth"))
        .arg(QString::fromLatin1(toString(s.z.unit)));
}

std::vector<SliceView::Tick> SliceView::topTicks() const {
    std::vector<Tick> ticks;
    const QRectF plot = plotRect();
    const QFontMetricsF fm(font());
    if (mapOriented()) {
        const MapAffine m = mapAffine(session_->survey());
        const double k = zoom_ * std::min(plot.width() / std::max(m.maxX - m.minX, 1e-9),
                                          plot.height() / std::max(m.maxY - m.minY, 1e-9));
        const double x0 = m.minX - pan_.x() / k;  // the eastings at the plot's edges
        const double x1 = x0 + plot.width() / k;
        const double step = niceStep(
            (fm.horizontalAdvance(numberText(std::abs(m.maxX)) + QStringLiteral("00"))) / k);
        for (double x = std::ceil(x0 / step) * step; x <= x1; x += step) {
            const double position = plot.left() + pan_.x() + (x - m.minX) * k;
            ticks.push_back({x, position, numberText(x)});
        }
        return ticks;
    }
    const AxisValues v = axisValues(session_->survey(), horizontalAxis());
    const double widest =
        std::max(fm.horizontalAdvance(numberText(v.first)),
                 fm.horizontalAdvance(numberText(v.first + v.step * (v.count - 1))));
    const QTransform t = indexToWidget();
    const double content = contentSize().width() * zoom_;
    for (double value : axisTicks(v.first, v.step, v.count, content, widest + 14)) {
        const double position = t.map(QPointF((value - v.first) / v.step, 0)).x();
        if (position < plot.left() - 0.5 || position > plot.right() + 0.5) continue;
        ticks.push_back({value, position, numberText(value)});
    }
    return ticks;
}

std::vector<SliceView::Tick> SliceView::sideTicks() const {
    std::vector<Tick> ticks;
    const QRectF plot = plotRect();
    const QFontMetricsF fm(font());
    if (mapOriented()) {
        const MapAffine m = mapAffine(session_->survey());
        const double k = zoom_ * std::min(plot.width() / std::max(m.maxX - m.minX, 1e-9),
                                          plot.height() / std::max(m.maxY - m.minY, 1e-9));
        const double yTop = m.maxY + pan_.y() / k;  // the northings at the plot's edges
        const double yBottom = yTop - plot.height() / k;
        const double step = niceStep(2.5 * fm.height() / k);
        for (double y = std::ceil(yBottom / step) * step; y <= yTop; y += step) {
            const double position = plot.top() + pan_.y() + (m.maxY - y) * k;
            ticks.push_back({y, position, numberText(y)});
        }
        return ticks;
    }
    const AxisValues v = axisValues(session_->survey(), verticalAxis());
    const QTransform t = indexToWidget();
    const double content = contentSize().height() * zoom_;
    for (double value : axisTicks(v.first, v.step, v.count, content, 2.5 * fm.height())) {
        const double position = t.map(QPointF(0, (value - v.first) / v.step)).y();
        if (position < plot.top() - 0.5 || position > plot.bottom() + 0.5) continue;
        ticks.push_back({value, position, numberText(value)});
    }
    return ticks;
}

SliceView::ColourBar SliceView::colourBar() const {
    const QRectF plot = plotRect();
    ColourBar bar;
    bar.bar = QRectF(plot.right() + 2 + kBarExtent + 6, plot.top(), kBarExtent, plot.height());
    const double clip = session_->sectionClip();
    bar.top = clip;
    bar.bottom = -clip;
    bar.labels = {{clip, bar.bar.top(), amplitudeText(clip)},
                  {0.0, bar.bar.center().y(), QStringLiteral("0")},
                  {-clip, bar.bar.bottom(), amplitudeText(-clip)}};
    return bar;
}

// --- Painting ---------------------------------------------------------------------------------

void SliceView::resizeEvent(QResizeEvent*) {
    clampPan();
    syncScrollBars();
}

void SliceView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().window());
    if (image_.isNull()) return;
    const QRectF plot = plotRect();
    const SectionDisplay& d = session_->sectionDisplay();
    const bool sections = axis_ != SliceAxis::Time;
    const bool density = !sections || d.mode != SectionMode::Wiggle;
    painter.save();
    painter.setClipRect(plot);
    painter.fillRect(plot, density ? QColor(kNoDataColour) : QColor(Qt::white));
    if (density) {
        painter.save();
        painter.setTransform(QTransform::fromTranslate(-0.5, -0.5) * indexToWidget(), true);
        painter.drawImage(QPointF(0, 0), image_);
        painter.restore();
    }
    if (sections && d.mode != SectionMode::Density) paintWiggles(painter);
    if (d.grid) {
        painter.setPen(QPen(QColor(0, 0, 0, 90), 1.0, Qt::DotLine));
        for (const Tick& t : topTicks())
            painter.drawLine(QPointF(t.position, plot.top()), QPointF(t.position, plot.bottom()));
        for (const Tick& t : sideTicks())
            painter.drawLine(QPointF(plot.left(), t.position), QPointF(plot.right(), t.position));
    }
    // The other two slices: a line along each, over the whole slice.
    const double column = session_->index(horizontalAxis()), row = session_->index(verticalAxis());
    painter.setPen(QPen(QColor(20, 20, 20, 200), 1.0, Qt::DashLine));
    painter.drawLine(positionOf(column, -0.5), positionOf(column, rows() - 0.5));
    painter.drawLine(positionOf(-0.5, row), positionOf(columns() - 0.5, row));
    // The point under the mouse in another view, projected into this slice.
    if (const auto& cursor = session_->cursor()) {
        double c = 0, r = 0;
        switch (axis_) {
            case SliceAxis::Inline:
                c = cursor->xl, r = cursor->z;
                break;
            case SliceAxis::Crossline:
                c = cursor->il, r = cursor->z;
                break;
            case SliceAxis::Time:
                c = cursor->xl, r = cursor->il;
                break;
        }
        painter.setPen(QPen(QColor(255, 200, 0), 1.5));
        painter.setBrush(Qt::NoBrush);
        painter.drawEllipse(positionOf(c, r), 4.0, 4.0);
    }
    paintHorizons(painter);
    if (mapOriented()) {
        // The corners' line numbers, as on the base map.
        const Survey& s = session_->survey();
        const QFontMetricsF fm(font());
        painter.setPen(QColor(20, 20, 30));
        const double cols = columns() - 1.0, rws = rows() - 1.0;
        for (const auto& [c, r] : {std::pair{0.0, 0.0}, std::pair{cols, 0.0}, std::pair{cols, rws},
                                   std::pair{0.0, rws}}) {
            const QString text =
                QStringLiteral("%1/%2").arg(s.inlines.lineAt(r)).arg(s.crosslines.lineAt(c));
            const QPointF p = positionOf(c, r);
            QRectF box(p + QPointF(3, -fm.height() - 1),
                       QSizeF(fm.horizontalAdvance(text), fm.height()));
            box.moveLeft(std::clamp(box.left(), plot.left() + 1,
                                    std::max(plot.left() + 1, plot.right() - box.width() - 1)));
            box.moveTop(std::clamp(box.top(), plot.top() + 1,
                                   std::max(plot.top() + 1, plot.bottom() - box.height() - 1)));
            painter.fillRect(box, QColor(255, 255, 255, 170));
            painter.drawText(box, Qt::AlignCenter, text);
        }
    }
    if (shownLevel_ > 0) {
        // A streamed survey's preview: say so until the full resolution arrives. Centred, over
        // everything else (the corners carry a time slice's line numbers).
        const QString failure = session_->sliceFailure(axis_);
        const QString text =
            !failure.isEmpty() ? tr("Level %1 preview: the full resolution could not be read: %2")
                                     .arg(shownLevel_)
                                     .arg(failure)
            : fullResolutionRead_ > 0.0
                ? tr("Level %1 preview: loading full resolution… %2 %")
                      .arg(shownLevel_)
                      .arg(static_cast<int>(fullResolutionRead_ * 100.0))
                : tr("Level %1 preview: loading full resolution…").arg(shownLevel_);
        const QFontMetricsF fm(font());
        const QSizeF size(fm.horizontalAdvance(text) + 8, fm.height() + 4);
        const QRectF box(plot.center() - QPointF(size.width() / 2, size.height() / 2), size);
        painter.fillRect(box, QColor(255, 255, 255, 220));
        painter.setPen(QColor(20, 20, 30));
        painter.drawText(box, Qt::AlignCenter, text);
    }
    painter.restore();
    painter.setPen(QColor(120, 120, 125));
    painter.drawRect(plot);
    paintAxes(painter);
    paintColourBar(painter);
}

void SliceView::paintAxes(QPainter& painter) const {
    const QRectF plot = plotRect();
    const QFontMetricsF fm(font());
    painter.setPen(palette().color(QPalette::WindowText));
    for (const Tick& t : topTicks()) {
        painter.drawLine(QPointF(t.position, plot.top() - 4), QPointF(t.position, plot.top()));
        const double w = fm.horizontalAdvance(t.text);
        // Never left of the plot, where the axis title sits.
        const double left = std::clamp(t.position - w / 2, plot.left() - 2, width() - w);
        painter.drawText(QRectF(left, 1, w, fm.height()), Qt::AlignCenter, t.text);
    }
    for (const Tick& t : sideTicks()) {
        painter.drawLine(QPointF(plot.left() - 4, t.position), QPointF(plot.left(), t.position));
        const double w = plot.left() - 6 - (fm.height() + 4);
        painter.drawText(QRectF(fm.height() + 4, t.position - fm.height() / 2, w, fm.height()),
                         Qt::AlignRight | Qt::AlignVCenter, t.text);
    }
    // The axes' names: the top one in the corner, the side one along the left edge.
    QFont bold = font();
    bold.setBold(true);
    painter.setFont(bold);
    painter.drawText(QRectF(0, 1, plot.left() - 6, fm.height()), Qt::AlignRight | Qt::AlignVCenter,
                     topTitle());
    painter.save();
    painter.translate(1, plot.center().y());
    painter.rotate(-90);
    painter.drawText(QRectF(-plot.height() / 2, 0, plot.height(), fm.height()), Qt::AlignCenter,
                     sideTitle());
    painter.restore();
    painter.setFont(font());
}

void SliceView::paintColourBar(QPainter& painter) const {
    ::penumbra::ui::paintColourBar(painter, colourBar().bar, lut_, session_->sectionClip(), font(),
                                   palette().color(QPalette::WindowText), width(), height());
}

void SliceView::paintWiggles(QPainter& painter) const {
    ::penumbra::ui::paintWiggles(painter, values_, columns(), rows(), indexToWidget(), plotRect(),
                                 session_->sectionClip(),
                                 session_->sectionDisplay().polarityReversed);
}

void SliceView::paintHorizons(QPainter& painter) const {
    painter.setRenderHint(QPainter::Antialiasing);
    const int here = session_->index(axis_);
    // One mapping for every point of every horizon (each positionOf works it out again).
    const QTransform toWidget = indexToWidget();
    const auto positionOf = [&](double column, double row) {
        return toWidget.map(QPointF(column, row));
    };
    for (int h = 0; h < session_->horizonCount(); ++h) {
        const auto& entry = session_->horizonEntry(h);
        if (!entry.visible) continue;
        const Horizon& horizon = entry.horizon;
        const bool active = h == session_->activeHorizon();
        const QColor colour(horizon.colour.r, horizon.colour.g, horizon.colour.b);
        if (axis_ == SliceAxis::Time) {
            // Where the horizon crosses this time slice: the cells within half a sample of it,
            // drawn in index space (the view may be rotated north up).
            painter.save();
            painter.setRenderHint(QPainter::Antialiasing, false);
            painter.setTransform(toWidget, true);
            painter.setPen(Qt::NoPen);
            painter.setBrush(colour);
            for (int64_t il = 0; il < horizon.grid.inlines; ++il)
                for (int64_t xl = 0; xl < horizon.grid.crosslines; ++xl) {
                    const double z = session_->horizonSample(h, il, xl);
                    if (std::isfinite(z) && std::abs(z - here) <= 0.5)
                        painter.drawRect(QRectF(double(xl) - 0.5, double(il) - 0.5, 1.0, 1.0));
                }
            painter.restore();
            continue;
        }
        // A polyline along the slice in the horizon's width and style, broken where it is
        // undefined; segments to interpolated cells fainter.
        const int64_t columns =
            axis_ == SliceAxis::Inline ? horizon.grid.crosslines : horizon.grid.inlines;
        auto sampleAt = [&](int64_t c) {
            return axis_ == SliceAxis::Inline ? session_->horizonSample(h, here, c)
                                              : session_->horizonSample(h, c, here);
        };
        auto cellAt = [&](int64_t c) {
            return axis_ == SliceAxis::Inline ? horizon.grid.cells[horizon.grid.index(here, c)]
                                              : horizon.grid.cells[horizon.grid.index(c, here)];
        };
        const double width = entry.line.width + (active ? 1.0 : 0.0);
        const Qt::PenStyle style = entry.line.style == LineStyle::Dashed   ? Qt::DashLine
                                   : entry.line.style == LineStyle::Dotted ? Qt::DotLine
                                                                           : Qt::SolidLine;
        QColor faint = colour;
        faint.setAlpha(110);
        // Consecutive segments go into one path per shade, so that dashes run on across traces.
        QPainterPath solidPath, faintPath;
        for (int64_t c = 0; c + 1 < columns; ++c) {
            const double a = sampleAt(c), b = sampleAt(c + 1);
            if (!std::isfinite(a) || !std::isfinite(b)) continue;
            const bool interpolated = cellAt(c) == HorizonCell::Interpolated ||
                                      cellAt(c + 1) == HorizonCell::Interpolated;
            QPainterPath& path = interpolated ? faintPath : solidPath;
            const QPointF from = positionOf(double(c), a), to = positionOf(double(c + 1), b);
            if (path.elementCount() == 0 || path.currentPosition() != from) path.moveTo(from);
            path.lineTo(to);
        }
        painter.setBrush(Qt::NoBrush);
        painter.setPen(QPen(faint, width, style, Qt::RoundCap, Qt::RoundJoin));
        painter.drawPath(faintPath);
        painter.setPen(QPen(colour, width, style, Qt::RoundCap, Qt::RoundJoin));
        painter.drawPath(solidPath);
        if (columns == 1 && std::isfinite(sampleAt(0))) {
            painter.setPen(QPen(colour, width));
            painter.drawPoint(positionOf(0, sampleAt(0)));
        }
        if (!active) continue;
        // The active horizon's seeds on this slice.
        painter.setPen(QPen(Qt::black, 1.0));
        painter.setBrush(colour);
        const Survey& s = session_->survey();
        for (const HorizonPick& p : horizon.seeds) {
            const double il = s.inlines.indexOf(p.il), xl = s.crosslines.indexOf(p.xl),
                         z = s.z.indexOf(p.z);
            const double slicePosition = axis_ == SliceAxis::Inline ? il : xl;
            if (std::abs(slicePosition - here) > 0.5) continue;
            painter.drawEllipse(positionOf(axis_ == SliceAxis::Inline ? xl : il, z), 3.5, 3.5);
        }
    }
    painter.setBrush(Qt::NoBrush);
}

bool SliceView::canPick() const {
    // Snapping to an event reads traces anywhere in the volume: a streamed survey has none in
    // memory (the horizons dock says so).
    return session_->pickingEnabled() && axis_ != SliceAxis::Time &&
           session_->activeHorizon() >= 0 && !session_->streamed();
}

void SliceView::report(const PickFeedback& feedback) {
    if (!feedback.message.isEmpty()) emit message(feedback.message);
    if (feedback.edit)
        emit horizonEdited(feedback.edit->horizon, feedback.edit->before, feedback.edit->text);
}

bool SliceView::removePickNear(QPointF position, Horizon& horizon) const {
    const QTransform toWidget = indexToWidget();
    return removeSeedNear(
        *session_, horizon, axis_, session_->index(axis_), position,
        [&](double column, double row) { return toWidget.map(QPointF(column, row)); });
}

void SliceView::wheelEvent(QWheelEvent* event) {
    const double factor = std::pow(1.0015, event->angleDelta().y());
    const double least = session_->sectionDisplay().fixedScale ? 0.25 : 1.0;
    const double newZoom = std::clamp(zoom_ * factor, least, 64.0);
    // Keep the point under the mouse fixed.
    const QPointF at = event->position() - plotRect().topLeft();
    pan_ = at - (at - pan_) * (newZoom / zoom_);
    zoom_ = newZoom;
    clampPan();
    syncScrollBars();
    update();
    emit zoomChanged(zoom_);
    event->accept();
}

void SliceView::fit() {
    zoom_ = 1.0;
    pan_ = {0, 0};
    clampPan();
    syncScrollBars();
    update();
    emit zoomChanged(zoom_);
}

void SliceView::mousePressEvent(QMouseEvent* event) {
    setFocus();
    if (event->button() == Qt::LeftButton && canPick()) {
        report(picking_.press(event->position(), event->modifiers() & Qt::ControlModifier));
        return;
    }
    if (event->button() == Qt::LeftButton || event->button() == Qt::MiddleButton) {
        panning_ = true;
        lastMouse_ = event->pos();
    }
}

void SliceView::mouseMoveEvent(QMouseEvent* event) {
    if (picking_.painting() && canPick()) picking_.move(event->position());
    if (panning_) {
        pan_ += event->pos() - lastMouse_;
        lastMouse_ = event->pos();
        clampPan();
        syncScrollBars();
        update();
    }
    const SurveyPoint p = pointAt(event->position());
    const bool inside = plotRect().contains(event->position()) && p.il >= -0.5 && p.xl >= -0.5 &&
                        p.z >= -0.5 && p.il <= session_->count(SliceAxis::Inline) - 0.5 &&
                        p.xl <= session_->count(SliceAxis::Crossline) - 0.5 &&
                        p.z <= session_->count(SliceAxis::Time) - 0.5;
    session_->setCursor(inside ? std::optional<SurveyPoint>(p) : std::nullopt, this);
}

void SliceView::mouseReleaseEvent(QMouseEvent*) {
    panning_ = false;
    if (const auto edit = picking_.release())
        emit horizonEdited(edit->horizon, edit->before, edit->text);
}

void SliceView::mouseDoubleClickEvent(QMouseEvent*) {
    fit();
}

void SliceView::keyPressEvent(QKeyEvent* event) {
    int delta = 0;
    switch (event->key()) {
        case Qt::Key_Right:
        case Qt::Key_Up:
        case Qt::Key_Plus:
            delta = 1;
            break;
        case Qt::Key_Left:
        case Qt::Key_Down:
        case Qt::Key_Minus:
            delta = -1;
            break;
        case Qt::Key_PageUp:
            delta = 10;
            break;
        case Qt::Key_PageDown:
            delta = -10;
            break;
        case Qt::Key_Home:
            delta = -session_->count(axis_);
            break;
        case Qt::Key_End:
            delta = session_->count(axis_);
            break;
        default:
            QWidget::keyPressEvent(event);
            return;
    }
    emit stepRequested(delta);
    event->accept();
}

void SliceView::leaveEvent(QEvent*) {
    session_->setCursor(std::nullopt, this);
}

}  // namespace penumbra::ui
