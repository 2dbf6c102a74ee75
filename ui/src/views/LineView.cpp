#include "views/LineView.h"

#include <QMouseEvent>
#include <QPainter>

#include <algorithm>
#include <cmath>

#include "models/AxisTicks.h"
#include "models/HorizonPicking.h"

namespace penumbra::ui {
namespace {

constexpr double kBarExtent = 12.0;

QString zText(double v) {
    return QString::number(v, 'f', std::abs(v - std::round(v)) < 1e-6 ? 0 : 1)
        .replace(QLatin1Char('-'), QChar(0x2212));
}

}  // namespace

LineView::LineView(SurveySession* session, QWidget* parent)
    : QWidget(parent),
      session_(session),
      picking_(*session,
               {[this](QPointF p) { return pointAt(p); },
                [this](QPointF p) {
                    bool invertible = false;
                    return indexToWidget().inverted(&invertible).map(p).x();
                },
                [this](Horizon& horizon, QPointF p) { return removePickNear(horizon, p); }},
               tr("Pick on line"), tr("Paint %1 picks on line")) {
    setObjectName(QStringLiteral("lineView"));
    setMinimumSize(200, 140);
    setMouseTracking(true);
    connect(session_, &SurveySession::linesChanged, this, &LineView::rebuild);
    connect(session_, &SurveySession::activeLineChanged, this, &LineView::rebuild);
    connect(session_, &SurveySession::sectionDisplayChanged, this, &LineView::rebuild);
    // A streamed survey's section arrives later; its progress shows in the empty view's text.
    connect(session_, &SurveySession::lineSectionLoaded, this, &LineView::rebuild);
    connect(session_, &SurveySession::lineSectionProgress, this, &LineView::rebuild);
    for (auto signal : {&SurveySession::horizonsChanged, &SurveySession::horizonDisplayChanged})
        connect(session_, signal, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::horizonChanged, this, qOverload<>(&QWidget::update));
    connect(session_, &SurveySession::pickingEnabledChanged, this,
            [this](bool on) { setCursor(on ? Qt::CrossCursor : Qt::ArrowCursor); });
    rebuild();
}

void LineView::rebuild() {
    table_ = sectionColourTable(session_->sectionDisplay());
    emptyReason_.clear();
    section_ = nullptr;
    const int active = session_->activeLine();
    if (active < 0) {
        emptyReason_ = session_->lineCount() == 0
                           ? tr("No arbitrary line: draw one on the base map, or New or Import")
                           : tr("No line chosen");
    } else {
        section_ = session_->lineSection(active, &emptyReason_);
    }
    if (section_)
        colourSection(section_->section, table_, session_->sectionClip(), image_);
    else
        image_ = QImage();
    update();
}

QRectF LineView::plotRect() const {
    const QFontMetricsF fm(font());
    // Room for the Z labels, and for the top axes' titles left of the plot.
    QFont bold = font();
    bold.setBold(true);
    const double title = QFontMetricsF(bold).horizontalAdvance(tr("Distance (m)")) + 8;
    const double side =
        std::max(fm.height() + 4 + fm.horizontalAdvance(QStringLiteral("00000.0")) + 6, title);
    const double bar = kBarExtent + 6 + kBarExtent + 4 +
                       fm.horizontalAdvance(amplitudeText(-session_->sectionClip())) + 2;
    const double top = 2 * fm.height() + 8;  // distances, then the nodes' labels
    return QRectF(side, top, std::max(1.0, width() - side - bar),
                  std::max(1.0, height() - top - 4));
}

QTransform LineView::indexToWidget() const {
    const QRectF plot = plotRect();
    const double columns = section_ ? std::max<int64_t>(1, section_->section.width) : 1;
    const double rows = section_ ? std::max<int64_t>(1, section_->section.height) : 1;
    const double w = plot.width() / columns, h = plot.height() / rows;
    return QTransform(w, 0, 0, h, plot.left() + w / 2, plot.top() + h / 2);
}

QPointF LineView::positionOf(double trace, double sample) const {
    return indexToWidget().map(QPointF(trace, sample));
}

std::vector<LineView::NodeLabel> LineView::nodeLabels() const {
    std::vector<NodeLabel> labels;
    const int active = session_->activeLine();
    if (!section_ || active < 0) return labels;
    const ArbitraryLine& line = session_->line(active);
    for (std::size_t i = 0; i < line.nodes.size() && i < section_->path.nodeTraces.size(); ++i) {
        const LineNode& n = line.nodes[i];
        auto number = [](double v) {
            return QString::number(v, 'f', std::abs(v - std::round(v)) < 1e-6 ? 0 : 1);
        };
        labels.push_back(
            {QStringLiteral("%1/%2").arg(number(n.inlineNumber), number(n.crosslineNumber)),
             positionOf(section_->path.nodeTraces[i], 0).x(),
             {}});
    }
    const QFontMetricsF fm(font());
    const QRectF plot = plotRect();
    double free = plot.left();  // where the next label may start
    for (NodeLabel& label : labels) {
        const double w = fm.horizontalAdvance(label.text) + 4;
        const double left = std::max(
            std::clamp(label.x - w / 2, plot.left(), std::max(plot.left(), plot.right() - w)),
            free);
        if (left + w > width()) continue;  // no room beside the one before
        label.box = QRectF(left, fm.height() + 3, w, fm.height());
        free = left + w + 4;
    }
    return labels;
}

std::vector<double> LineView::horizonSamples(int index) const {
    if (!section_) return {};
    const HorizonGrid& grid = session_->horizon(index).grid;
    std::vector<double> z = gridAlongLine(grid.z, grid.inlines, grid.crosslines, section_->path);
    for (double& v : z) v = session_->survey().z.indexOf(v);  // NaN stays NaN
    return z;
}

void LineView::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.fillRect(rect(), palette().window());
    const QRectF plot = plotRect();
    if (!section_) {
        painter.setPen(palette().color(QPalette::WindowText));
        painter.drawText(rect().adjusted(8, 8, -8, -8), Qt::AlignCenter | Qt::TextWordWrap,
                         emptyReason_);
        return;
    }
    const SectionDisplay& d = session_->sectionDisplay();
    const Slice2D& s = section_->section;
    const QTransform toWidget = indexToWidget();
    painter.save();
    painter.setClipRect(plot);
    const bool density = d.mode != SectionMode::Wiggle;
    painter.fillRect(plot, density ? QColor(kNoDataColour) : QColor(Qt::white));
    if (density) {
        painter.save();
        painter.setTransform(QTransform::fromTranslate(-0.5, -0.5) * toWidget, true);
        painter.drawImage(QPointF(0, 0), image_);
        painter.restore();
    }
    if (d.mode != SectionMode::Density)
        paintWiggles(painter, s.values, static_cast<int>(s.width), static_cast<int>(s.height),
                     toWidget, plot, session_->sectionClip(), d.polarityReversed);
    // The nodes: where the line turns.
    painter.setPen(QPen(QColor(20, 20, 20, 200), 1.0, Qt::DashLine));
    for (const NodeLabel& n : nodeLabels())
        painter.drawLine(QPointF(n.x, plot.top()), QPointF(n.x, plot.bottom()));
    // Horizons where they cross the line, the active one thicker.
    painter.setRenderHint(QPainter::Antialiasing);
    for (int h = 0; h < session_->horizonCount(); ++h) {
        const auto& entry = session_->horizonEntry(h);
        if (!entry.visible) continue;
        const auto z = horizonSamples(h);
        const auto& c = entry.horizon.colour;
        painter.setPen(QPen(QColor(c.r, c.g, c.b),
                            entry.line.width + (h == session_->activeHorizon() ? 1.0 : 0.0)));
        QPolygonF run;
        auto flush = [&] {
            if (run.size() > 1) painter.drawPolyline(run);
            run.clear();
        };
        for (std::size_t t = 0; t < z.size(); ++t) {
            if (std::isnan(z[t])) {
                flush();
                continue;
            }
            run << toWidget.map(QPointF(static_cast<double>(t), z[t]));
        }
        flush();
    }
    painter.restore();
    painter.setPen(QColor(120, 120, 125));
    painter.drawRect(plot);
    // Axes: the distance along the line across the top, the nodes' IL/XL under it, Z down the side.
    const QFontMetricsF fm(font());
    painter.setPen(palette().color(QPalette::WindowText));
    const auto& traces = section_->path.traces;
    const double length = section_->path.length;
    const double stepDistance = niceStep(length * 90.0 / std::max(1.0, plot.width()));
    for (double distance = 0.0; distance <= length + 1e-9; distance += stepDistance) {
        // The column at this distance: between the traces around it (distances increase).
        const auto after =
            std::lower_bound(traces.begin(), traces.end(), distance,
                             [](const LineTrace& t, double value) { return t.distance < value; });
        double column = static_cast<double>(after - traces.begin());
        if (after != traces.begin() && after != traces.end() && after->distance > distance) {
            const LineTrace& before = *(after - 1);
            column -= (after->distance - distance) / (after->distance - before.distance);
        }
        const double x = positionOf(std::min(column, double(traces.size() - 1)), 0).x();
        painter.drawLine(QPointF(x, plot.top() - 4), QPointF(x, plot.top()));
        const QString text = QString::number(distance, 'f', 0);
        const double w = fm.horizontalAdvance(text);
        painter.drawText(
            QRectF(std::clamp(x - w / 2, plot.left() - 2, width() - w), 1, w, fm.height()),
            Qt::AlignCenter, text);
    }
    for (const NodeLabel& n : nodeLabels()) {
        if (n.box.isEmpty()) continue;
        painter.fillRect(n.box, QColor(255, 255, 255, 200));
        painter.drawText(n.box, Qt::AlignCenter, n.text);
    }
    const ZAxis& zAxis = session_->survey().z;
    for (double value :
         axisTicks(zAxis.start, zAxis.step, zAxis.count, plot.height(), 2.5 * fm.height())) {
        const double y = positionOf(0, zAxis.indexOf(value)).y();
        painter.drawLine(QPointF(plot.left() - 4, y), QPointF(plot.left(), y));
        painter.drawText(QRectF(fm.height() + 4, y - fm.height() / 2,
                                plot.left() - 6 - (fm.height() + 4), fm.height()),
                         Qt::AlignRight | Qt::AlignVCenter, zText(value));
    }
    QFont bold = font();
    bold.setBold(true);
    painter.setFont(bold);
    painter.drawText(QRectF(0, 1, plot.left() - 6, fm.height()), Qt::AlignRight | Qt::AlignVCenter,
                     tr("Distance (m)"));
    painter.drawText(QRectF(0, fm.height() + 3, plot.left() - 6, fm.height()),
                     Qt::AlignRight | Qt::AlignVCenter, tr("IL/XL"));
    painter.save();
    painter.translate(1, plot.center().y());
    painter.rotate(-90);
    painter.drawText(QRectF(-plot.height() / 2, 0, plot.height(), fm.height()), Qt::AlignCenter,
                     zAxis.domain == ZDomain::Time
                         ? tr("Time (%1)").arg(QString::fromLatin1(toString(zAxis.unit)))
                         : tr("Depth (%1)").arg(QString::fromLatin1(toString(zAxis.unit))));
    painter.restore();
    painter.setFont(font());
    paintColourBar(painter,
                   QRectF(plot.right() + 2 + kBarExtent + 6, plot.top(), kBarExtent, plot.height()),
                   table_, session_->sectionClip(), font(), palette().color(QPalette::WindowText),
                   width(), height());
}

std::optional<SurveyPoint> LineView::pointAt(QPointF position) const {
    if (!section_ || section_->path.traces.empty() || !plotRect().contains(position))
        return std::nullopt;
    bool invertible = false;
    const QPointF index = indexToWidget().inverted(&invertible).map(position);
    const auto& traces = section_->path.traces;
    const double c = std::clamp(index.x(), 0.0, double(traces.size() - 1));
    const auto i0 = static_cast<std::size_t>(std::floor(c));
    const std::size_t i1 = std::min(i0 + 1, traces.size() - 1);
    const double t = c - static_cast<double>(i0);
    return SurveyPoint{traces[i0].il + t * (traces[i1].il - traces[i0].il),
                       traces[i0].xl + t * (traces[i1].xl - traces[i0].xl), index.y()};
}

bool LineView::removePickNear(Horizon& horizon, QPointF position) const {
    if (!section_) return false;
    // The seed nearest the click among those on the line's traces.
    const auto& traces = section_->path.traces;
    const auto place = [&](double il, double xl, double z) -> std::optional<QPointF> {
        for (std::size_t c = 0; c < traces.size(); ++c)
            if (std::abs(traces[c].il - il) <= 0.5 && std::abs(traces[c].xl - xl) <= 0.5)
                return positionOf(static_cast<double>(c), z);
        return std::nullopt;
    };
    return removeSeedNear(*session_, horizon, position, place);
}

void LineView::mouseMoveEvent(QMouseEvent* event) {
    if (!section_) return;
    picking_.move(event->position());
    session_->setCursor(pointAt(event->position()), this);
}

void LineView::mousePressEvent(QMouseEvent* event) {
    if (event->button() != Qt::LeftButton || !session_->pickingEnabled() ||
        session_->activeHorizon() < 0 || !pointAt(event->position()))
        return QWidget::mousePressEvent(event);
    const PickFeedback feedback =
        picking_.press(event->position(), event->modifiers() & Qt::ControlModifier);
    if (!feedback.message.isEmpty()) emit message(feedback.message);
    if (feedback.edit)
        emit horizonEdited(feedback.edit->horizon, feedback.edit->before, feedback.edit->text);
}

void LineView::mouseReleaseEvent(QMouseEvent* event) {
    if (!picking_.painting()) return QWidget::mouseReleaseEvent(event);
    if (const auto edit = picking_.release())
        emit horizonEdited(edit->horizon, edit->before, edit->text);
}

void LineView::leaveEvent(QEvent*) {
    session_->setCursor(std::nullopt, this);
}

}  // namespace penumbra::ui
