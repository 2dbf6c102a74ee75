#pragma once

// What the inline, crossline, time-slice and arbitrary-line views share when they draw amplitudes:
// the section display's colour table, the variable-density image, wiggle traces and the colour
// bar, so that every section looks the same for the same display settings.
#include <QImage>
#include <QRectF>
#include <QString>
#include <QTransform>

#include <array>
#include <vector>

#include "penumbra/project/Project.h"
#include "penumbra/volume/Volume.h"

class QPainter;
class QFont;
class QPalette;

namespace penumbra::ui {

// Where a section has no data (a NaN or infinite sample) and around it: the plot's background,
// as the 3D planes show it (render::kNoDataGrey).
inline constexpr QRgb kNoDataColour = 0xff46464a;

using SectionColourTable = std::array<QRgb, 256>;

// Entry 0 is the most negative displayed amplitude (the most positive with polarity reversed),
// 255 the most positive.
SectionColourTable sectionColourTable(const SectionDisplay& display);

// One pixel per sample, amplitudes ±clip across the table; no data in kNoDataColour.
void colourSection(const Slice2D& slice, const SectionColourTable& table, double clip,
                   QImage& image);

// Amplitude text as the axes write it (a true minus sign).
QString amplitudeText(double v);

// Each shown trace of `values` (row-major, columns × rows) as a line about its centre, the
// positive lobes filled (negative with reversed polarity); one clip swings one trace spacing,
// limited to 1.5, and traces closer than 3 pixels are thinned to every k-th. indexToWidget maps
// (column, row) to the widget.
void paintWiggles(QPainter& painter, const std::vector<float>& values, int columns, int rows,
                  const QTransform& indexToWidget, const QRectF& plot, double clip,
                  bool polarityReversed);

// The colour bar at `bar`, ±clip at its ends and 0 in the middle, labelled on its right.
void paintColourBar(QPainter& painter, const QRectF& bar, const SectionColourTable& table,
                    double clip, const QFont& font, const QColor& text, double widgetWidth,
                    double widgetHeight);

}  // namespace penumbra::ui
