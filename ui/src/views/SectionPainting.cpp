#include "views/SectionPainting.h"

#include <QFontMetricsF>
#include <QLinearGradient>
#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

#include "penumbra/tf/Colormaps.h"

namespace penumbra::ui {
namespace {

constexpr double kWiggleClip = 1.5;    // a wiggle swings at most this many trace spacings
constexpr double kMinWiggleGap = 3.0;  // pixels between drawn wiggles (others are skipped)

}  // namespace

SectionColourTable sectionColourTable(const SectionDisplay& d) {
    SectionColourTable table{};
    for (int i = 0; i < 256; ++i) {
        const double t = i / 255.0;
        const auto c = colormapColour(d.colormap, d.polarityReversed ? 1.0 - t : t);
        table[static_cast<std::size_t>(i)] = qRgb(c[0], c[1], c[2]);
    }
    return table;
}

void colourSection(const Slice2D& slice, const SectionColourTable& table, double clip,
                   QImage& image) {
    if (image.width() != slice.width || image.height() != slice.height)
        image = QImage(static_cast<int>(slice.width), static_cast<int>(slice.height),
                       QImage::Format_RGB32);
    const float toIndex = 127.5f / static_cast<float>(clip);
    for (int64_t row = 0; row < slice.height; ++row) {
        auto* line = reinterpret_cast<QRgb*>(image.scanLine(static_cast<int>(row)));
        const float* values = slice.values.data() + row * slice.width;
        for (int64_t col = 0; col < slice.width; ++col) {
            const float v = values[col];
            line[col] = std::isfinite(v) ? table[static_cast<std::size_t>(static_cast<int>(
                                               std::clamp(v * toIndex + 127.5f, 0.0f, 255.0f)))]
                                         : kNoDataColour;
        }
    }
}

QString amplitudeText(double v) {
    return QString::number(v, 'g', 4).replace(QLatin1Char('-'), QChar(0x2212));
}

void paintWiggles(QPainter& painter, const std::vector<float>& values, int columns, int rows,
                  const QTransform& t, const QRectF& plot, double clip, bool polarityReversed) {
    const double spacing = std::abs(t.map(QPointF(1, 0)).x() - t.map(QPointF(0, 0)).x());
    if (!(spacing > 0) || !(clip > 0)) return;
    const int every = std::max(1, static_cast<int>(std::ceil(kMinWiggleGap / spacing)));
    const double swing = spacing * every / clip;
    const double sign = polarityReversed ? -1.0 : 1.0;
    bool invertible = false;
    const QTransform back = t.inverted(&invertible);
    const int firstRow = std::max(0, static_cast<int>(std::floor(back.map(plot.topLeft()).y())));
    const int lastRow =
        std::min(rows - 1, static_cast<int>(std::ceil(back.map(plot.bottomLeft()).y())));
    const int firstColumn =
        std::max(0, static_cast<int>(std::floor(back.map(plot.topLeft()).x())) - 1);
    const int lastColumn =
        std::min(columns - 1, static_cast<int>(std::ceil(back.map(plot.topRight()).x())) + 1);
    if (lastRow <= firstRow) return;
    painter.save();
    painter.setRenderHint(QPainter::Antialiasing);
    const QColor ink(10, 10, 10);
    for (int c = firstColumn - firstColumn % every; c <= lastColumn; c += every) {
        if (c < 0) continue;
        const double x0 = t.map(QPointF(c, 0)).x();
        QPolygonF line;
        QPainterPath fill;
        fill.moveTo(x0, t.map(QPointF(c, firstRow)).y());
        for (int r = firstRow; r <= lastRow; ++r) {
            const float v = values[static_cast<std::size_t>(r) * columns + c];
            const double a = std::isfinite(v) ? sign * v : 0.0;
            const double dx = std::clamp(a * swing, -kWiggleClip * spacing * every,
                                         kWiggleClip * spacing * every);
            const double y = t.map(QPointF(c, r)).y();
            line << QPointF(x0 + dx, y);
            fill.lineTo(x0 + std::max(dx, 0.0), y);
        }
        fill.lineTo(x0, t.map(QPointF(c, lastRow)).y());
        fill.closeSubpath();
        painter.fillPath(fill, ink);
        painter.setPen(QPen(ink, 0.8));
        painter.drawPolyline(line);
    }
    painter.restore();
}

void paintColourBar(QPainter& painter, const QRectF& bar, const SectionColourTable& table,
                    double clip, const QFont& font, const QColor& text, double widgetWidth,
                    double widgetHeight) {
    QLinearGradient gradient(bar.topLeft(), bar.bottomLeft());
    for (int i = 0; i <= 16; ++i)
        gradient.setColorAt(i / 16.0, QColor(table[static_cast<std::size_t>(255 - i * 255 / 16)]));
    painter.setPen(QColor(120, 120, 125));
    painter.setBrush(gradient);
    painter.drawRect(bar);
    painter.setBrush(Qt::NoBrush);
    const QFontMetricsF fm(font);
    painter.setPen(text);
    const std::pair<double, QString> labels[] = {{bar.top(), amplitudeText(clip)},
                                                 {bar.center().y(), QStringLiteral("0")},
                                                 {bar.bottom(), amplitudeText(-clip)}};
    for (const auto& [position, label] : labels) {
        const double top = std::clamp(position - fm.height() / 2, 0.0, widgetHeight - fm.height());
        painter.drawText(QRectF(bar.right() + 4, top, widgetWidth - bar.right() - 4, fm.height()),
                         Qt::AlignLeft | Qt::AlignVCenter, label);
    }
}

}  // namespace penumbra::ui
