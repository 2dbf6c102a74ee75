#include "docks/TransferFunctionDock.h"

#include <QColorDialog>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QMessageBox>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QPushButton>
#include <QTableView>
#include <QUndoStack>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>

#include "commands/Commands.h"
#include "docks/DockBody.h"
#include "penumbra/core/Error.h"
#include "penumbra/scene/RenderScene.h"

namespace penumbra::ui {

// --- TransferFunctionCurve ---------------------------------------------------------------------

TransferFunctionCurve::TransferFunctionCurve(SurveySession* session, QWidget* parent)
    : QWidget(parent), session_(session) {
    setObjectName(QStringLiteral("transferFunctionEditor"));
    setMinimumSize(240, 150);
    setMouseTracking(true);
    connect(session_, &SurveySession::transferFunctionChanged, this, qOverload<>(&QWidget::update));
}

// From the top: the curve, the colour strip (its markers sit just above it), the value scale.
QRectF TransferFunctionCurve::curveArea() const {
    return QRectF(8, 6, width() - 16, height() - 56);
}
QRectF TransferFunctionCurve::stripArea() const {
    return QRectF(8, height() - 42, width() - 16, 18);
}

std::vector<TransferFunctionCurve::ValueLabel> TransferFunctionCurve::valueLabels() const {
    const TransferFunction& tf = session_->transferFunction();
    const QRectF s = stripArea();
    const QFontMetricsF metrics(font());
    const double top = s.bottom() + 2, height = metrics.height();
    auto text = [](double v) {
        return QString::number(v, 'g', 4).replace(QLatin1Char('-'), QChar(0x2212));
    };
    std::vector<ValueLabel> labels;
    const QString low = text(tf.valueMin), high = text(tf.valueMax);
    labels.push_back({low, QRectF(s.left(), top, metrics.horizontalAdvance(low), height)});
    const double highWidth = metrics.horizontalAdvance(high);
    labels.push_back({high, QRectF(s.right() - highWidth, top, highWidth, height)});
    if (tf.valueMin < 0 && tf.valueMax > 0) {
        const double x = s.left() + s.width() * (-tf.valueMin) / (tf.valueMax - tf.valueMin);
        const double w = metrics.horizontalAdvance(QStringLiteral("0"));
        const QRectF zero(x - w / 2, top, w, height);
        // Only where it does not run into an end's label.
        if (!zero.adjusted(-6, 0, 6, 0).intersects(labels[0].rect) &&
            !zero.adjusted(-6, 0, 6, 0).intersects(labels[1].rect))
            labels.push_back({QStringLiteral("0"), zero});
    }
    return labels;
}

double TransferFunctionCurve::positionAt(double x) const {
    const QRectF a = curveArea();
    return std::clamp((x - a.left()) / a.width(), 0.0, 1.0);
}

double TransferFunctionCurve::opacityAt(double y) const {
    const QRectF a = curveArea();
    return std::clamp((a.bottom() - y) / a.height(), 0.0, 1.0);
}

QPointF TransferFunctionCurve::opacityPointPosition(int index) const {
    const QRectF a = curveArea();
    const OpacityPoint& p =
        session_->transferFunction().opacity.at(static_cast<std::size_t>(index));
    return {a.left() + p.position * a.width(), a.bottom() - p.opacity * a.height()};
}

QPointF TransferFunctionCurve::colorPointPosition(int index) const {
    const QRectF s = stripArea();
    const ColorPoint& p = session_->transferFunction().colors.at(static_cast<std::size_t>(index));
    return {s.left() + p.position * s.width(), s.center().y()};
}

std::optional<int> TransferFunctionCurve::opacityPointNear(QPointF p) const {
    const auto& points = session_->transferFunction().opacity;
    for (int i = 0; i < static_cast<int>(points.size()); ++i)
        if (QLineF(opacityPointPosition(i), p).length() <= 7.0) return i;
    return std::nullopt;
}

std::optional<int> TransferFunctionCurve::colorPointNear(QPointF p) const {
    const auto& points = session_->transferFunction().colors;
    for (int i = 0; i < static_cast<int>(points.size()); ++i)
        if (std::abs(colorPointPosition(i).x() - p.x()) <= 6.0 &&
            stripArea().adjusted(0, -4, 0, 4).contains(p))
            return i;
    return std::nullopt;
}

void TransferFunctionCurve::commit(TransferFunction tf, const QString& text) {
    tf.sortPoints();
    tf.name = "custom";
    if (edit) edit(tf, text, gesture_);
}

void TransferFunctionCurve::paintEvent(QPaintEvent*) {
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.fillRect(rect(), QColor(32, 34, 40));
    const TransferFunction& tf = session_->transferFunction();
    const QRectF a = curveArea();
    // Histogram of the amplitudes over the TF's range, log scale.
    const int bins = std::max(8, static_cast<int>(a.width() / 2));
    const std::vector<double> counts =
        session_->statistics().rebinned(bins, tf.valueMin, tf.valueMax);
    const double peak = std::log1p(*std::max_element(counts.begin(), counts.end()));
    painter.setPen(Qt::NoPen);
    painter.setBrush(QColor(90, 95, 110));
    for (int b = 0; b < bins; ++b) {
        const double h =
            peak > 0 ? std::log1p(counts[static_cast<std::size_t>(b)]) / peak * a.height() : 0.0;
        painter.drawRect(
            QRectF(a.left() + a.width() * b / bins, a.bottom() - h, a.width() / bins, h));
    }
    // Opacity curve.
    QPainterPath curve;
    for (int i = 0; i < static_cast<int>(tf.opacity.size()); ++i) {
        const QPointF p = opacityPointPosition(i);
        if (i == 0)
            curve.moveTo(QPointF(a.left(), p.y())), curve.lineTo(p);
        else
            curve.lineTo(p);
    }
    if (!tf.opacity.empty())
        curve.lineTo(
            QPointF(a.right(), opacityPointPosition(static_cast<int>(tf.opacity.size()) - 1).y()));
    painter.setPen(QPen(QColor(240, 240, 245), 1.5));
    painter.setBrush(Qt::NoBrush);
    painter.drawPath(curve);
    painter.setBrush(QColor(240, 240, 245));
    for (int i = 0; i < static_cast<int>(tf.opacity.size()); ++i)
        painter.drawEllipse(opacityPointPosition(i), 4, 4);
    // Colour strip and its points.
    const QRectF s = stripArea();
    QLinearGradient gradient(s.topLeft(), s.topRight());
    for (const ColorPoint& c : tf.colors)
        gradient.setColorAt(std::clamp(c.position, 0.0, 1.0), QColor::fromRgbF(c.r, c.g, c.b));
    painter.setPen(Qt::NoPen);
    painter.setBrush(gradient);
    painter.drawRect(s);
    for (int i = 0; i < static_cast<int>(tf.colors.size()); ++i) {
        const QPointF p = colorPointPosition(i);
        const ColorPoint& c = tf.colors[static_cast<std::size_t>(i)];
        painter.setPen(QPen(Qt::black, 1));
        painter.setBrush(QColor::fromRgbF(c.r, c.g, c.b));
        painter.drawPolygon(QPolygonF({QPointF(p.x(), s.top() - 2), QPointF(p.x() - 5, s.top() - 9),
                                       QPointF(p.x() + 5, s.top() - 9)}));
    }
    painter.setPen(QColor(200, 200, 210));
    for (const ValueLabel& label : valueLabels())
        painter.drawText(label.rect, Qt::AlignCenter, label.text);
}

void TransferFunctionCurve::mousePressEvent(QMouseEvent* event) {
    ++gesture_;
    const QPointF p = event->position();
    TransferFunction tf = session_->transferFunction();
    if (event->button() == Qt::RightButton) {
        if (const auto i = opacityPointNear(p); i && tf.opacity.size() > 1) {
            tf.opacity.erase(tf.opacity.begin() + *i);
            commit(tf, tr("Delete opacity point"));
        } else if (const auto c = colorPointNear(p); c && tf.colors.size() > 1) {
            tf.colors.erase(tf.colors.begin() + *c);
            commit(tf, tr("Delete colour point"));
        }
        return;
    }
    if (event->button() != Qt::LeftButton) return;
    if (const auto c = colorPointNear(p)) {
        drag_ = Drag::Color;
        dragIndex_ = *c;
    } else if (const auto i = opacityPointNear(p)) {
        drag_ = Drag::Opacity;
        dragIndex_ = *i;
    } else if (stripArea().adjusted(0, -4, 0, 4).contains(p)) {
        const double position = positionAt(p.x());
        const Rgba colour = tf.evaluate(tf.valueMin + position * (tf.valueMax - tf.valueMin));
        tf.colors.push_back({position, colour[0], colour[1], colour[2]});
        commit(tf, tr("Add colour point"));
        drag_ = Drag::Color;
        dragIndex_ = static_cast<int>(
            std::find_if(session_->transferFunction().colors.begin(),
                         session_->transferFunction().colors.end(),
                         [&](const ColorPoint& c) { return c.position == position; }) -
            session_->transferFunction().colors.begin());
    } else if (curveArea().contains(p)) {
        const double position = positionAt(p.x());
        tf.opacity.push_back({position, static_cast<float>(opacityAt(p.y()))});
        commit(tf, tr("Add opacity point"));
        drag_ = Drag::Opacity;
        dragIndex_ = static_cast<int>(
            std::find_if(session_->transferFunction().opacity.begin(),
                         session_->transferFunction().opacity.end(),
                         [&](const OpacityPoint& o) { return o.position == position; }) -
            session_->transferFunction().opacity.begin());
    }
}

void TransferFunctionCurve::mouseMoveEvent(QMouseEvent* event) {
    if (drag_ == Drag::None) return;
    TransferFunction tf = session_->transferFunction();
    const QPointF p = event->position();
    if (drag_ == Drag::Opacity && dragIndex_ >= 0 &&
        dragIndex_ < static_cast<int>(tf.opacity.size())) {
        OpacityPoint& o = tf.opacity[static_cast<std::size_t>(dragIndex_)];
        o.position = positionAt(p.x());
        o.opacity = static_cast<float>(opacityAt(p.y()));
        const double moved = o.position;
        commit(tf, tr("Move opacity point"));
        const auto& after = session_->transferFunction().opacity;
        dragIndex_ = static_cast<int>(
            std::find_if(after.begin(), after.end(),
                         [&](const OpacityPoint& q) { return q.position == moved; }) -
            after.begin());
    } else if (drag_ == Drag::Color && dragIndex_ >= 0 &&
               dragIndex_ < static_cast<int>(tf.colors.size())) {
        ColorPoint& c = tf.colors[static_cast<std::size_t>(dragIndex_)];
        c.position = positionAt(p.x());
        const double moved = c.position;
        commit(tf, tr("Move colour point"));
        const auto& after = session_->transferFunction().colors;
        dragIndex_ = static_cast<int>(
            std::find_if(after.begin(), after.end(),
                         [&](const ColorPoint& q) { return q.position == moved; }) -
            after.begin());
    }
}

void TransferFunctionCurve::mouseReleaseEvent(QMouseEvent*) {
    drag_ = Drag::None;
    dragIndex_ = -1;
}

void TransferFunctionCurve::mouseDoubleClickEvent(QMouseEvent* event) {
    const auto c = colorPointNear(event->position());
    if (!c) return;
    TransferFunction tf = session_->transferFunction();
    ColorPoint& point = tf.colors[static_cast<std::size_t>(*c)];
    const QColor chosen = QColorDialog::getColor(QColor::fromRgbF(point.r, point.g, point.b), this,
                                                 tr("Colour point"));
    if (!chosen.isValid()) return;
    ++gesture_;
    point.r = static_cast<float>(chosen.redF());
    point.g = static_cast<float>(chosen.greenF());
    point.b = static_cast<float>(chosen.blueF());
    commit(tf, tr("Change colour point"));
}

// --- TransferFunctionDock -----------------------------------------------------------------------

TransferFunctionDock::TransferFunctionDock(QUndoStack* undo, QWidget* parent)
    : SessionDock(tr("Transfer function"), parent), undo_(undo) {
    setObjectName(QStringLiteral("transferFunctionDock"));
}

void TransferFunctionDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    delete model_;  // the model is the dock's, not the body's
    model_ = nullptr;
    editor_ = nullptr;
    if (!session_) return;
    SurveySession* const session_in = session_;
    auto* body = new QWidget(this);
    auto* layout = new QVBoxLayout(body);
    layout->setContentsMargins(4, 4, 4, 4);
    editor_ = new TransferFunctionCurve(session_in, body);
    editor_->edit = [this](const TransferFunction& tf, const QString& text, int gesture) {
        push(tf, text, gesture);
    };
    layout->addWidget(editor_, 1);

    auto* row = new QHBoxLayout;
    presets_ = new QComboBox(body);
    presets_->setObjectName(QStringLiteral("transferFunctionPresets"));
    presets_->addItem(tr("Preset…"));
    for (const auto& name : TransferFunction::presetNames())
        presets_->addItem(QString::fromStdString(name));
    connect(presets_, &QComboBox::activated, this, [this](int index) {
        if (index <= 0) return;
        applyPreset(presets_->itemText(index));
        presets_->setCurrentIndex(0);
    });
    auto* save = new QPushButton(tr("Save…"), body);
    auto* load = new QPushButton(tr("Load…"), body);
    connect(save, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getSaveFileName(this, tr("Save Transfer Function"), {},
                                                          tr("Transfer functions (*.json)"));
        if (path.isEmpty()) return;
        if (const QString why = saveTo(path); !why.isEmpty())
            QMessageBox::warning(this, tr("Cannot save transfer function"), why);
    });
    connect(load, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getOpenFileName(this, tr("Load Transfer Function"), {},
                                                          tr("Transfer functions (*.json)"));
        if (path.isEmpty()) return;
        if (const QString why = loadFrom(path); !why.isEmpty())
            QMessageBox::warning(this, tr("Cannot load transfer function"), why);
    });
    row->addWidget(presets_, 1);
    row->addWidget(save);
    row->addWidget(load);
    layout->addLayout(row);

    auto* range = new QHBoxLayout;
    rangeMin_ = new QDoubleSpinBox(body);
    rangeMax_ = new QDoubleSpinBox(body);
    for (QDoubleSpinBox* box : {rangeMin_, rangeMax_}) {
        const double span =
            std::max(std::abs(session->statistics().min), std::abs(session->statistics().max)) *
                4.0 +
            1.0;
        box->setRange(-span, span);
        box->setDecimals(6);
        box->setKeyboardTracking(false);
    }
    rangeMin_->setObjectName(QStringLiteral("transferFunctionMin"));
    rangeMax_->setObjectName(QStringLiteral("transferFunctionMax"));
    kind_ = new QLabel(body);
    kind_->setText(session->voxelType() == VoxelType::UInt8
                       ? tr("uint8: 256 RGBA entries, one per code")
                       : tr("float32: value range at float precision"));
    range->addWidget(new QLabel(tr("Range"), body));
    range->addWidget(rangeMin_, 1);
    range->addWidget(rangeMax_, 1);
    layout->addLayout(range);
    layout->addWidget(kind_);
    auto onRange = [this] {
        if (syncing_) return;
        TransferFunction tf = session_->transferFunction();
        if (!(rangeMax_->value() > rangeMin_->value())) return;
        tf.valueMin = rangeMin_->value();
        tf.valueMax = rangeMax_->value();
        push(tf, tr("Change transfer-function range"), 0);
    };
    connect(rangeMin_, &QDoubleSpinBox::valueChanged, this, onRange);
    connect(rangeMax_, &QDoubleSpinBox::valueChanged, this, onRange);

    model_ = new OpacityPointsModel(session_in, this);
    model_->edit = [this](const TransferFunction& tf, const QString& text) { push(tf, text, 0); };
    auto* table = new QTableView(body);
    table->setObjectName(QStringLiteral("opacityPointsTable"));
    table->setModel(model_);
    table->horizontalHeader()->setStretchLastSection(true);
    table->verticalHeader()->setDefaultSectionSize(20);
    table->setMaximumHeight(110);
    layout->addWidget(table);
    setScrollingBody(this, body);
    connect(session_, &SurveySession::transferFunctionChanged, this,
            &TransferFunctionDock::syncRange);
    syncRange();
}

void TransferFunctionDock::syncRange() {
    syncing_ = true;
    rangeMin_->setValue(session_->transferFunction().valueMin);
    rangeMax_->setValue(session_->transferFunction().valueMax);
    syncing_ = false;
}

void TransferFunctionDock::push(const TransferFunction& tf, const QString& text, int gesture) {
    if (tf == session_->transferFunction()) return;
    undo_->push(
        new EditTransferFunctionCommand(session_, session_->transferFunction(), tf, text, gesture));
}

void TransferFunctionDock::applyPreset(const QString& name) {
    push(TransferFunction::preset(name.toStdString(), session_->displayClip()),
         tr("Apply preset %1").arg(name), 0);
}

QString TransferFunctionDock::saveTo(const QString& path) {
    try {
        saveTransferFunction(path.toStdString(), session_->transferFunction());
        return {};
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
}

QString TransferFunctionDock::loadFrom(const QString& path) {
    try {
        push(loadTransferFunction(path.toStdString()), tr("Load transfer function"), 0);
        return {};
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
}

}  // namespace penumbra::ui
