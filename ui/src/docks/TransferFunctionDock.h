#pragma once

#include <QDockWidget>
#include <QWidget>
#include "docks/SessionDock.h"

#include <functional>
#include <optional>
#include <vector>

#include "models/OpacityPointsModel.h"
#include "penumbra/ui/SurveySession.h"

class QComboBox;
class QDoubleSpinBox;
class QLabel;
class QTableView;
class QUndoStack;

namespace penumbra::ui {

// The curve editor: the data's histogram (log scale) behind an opacity curve, and a colour strip
// beneath it. Left press on a point and drag to move it; press on an empty spot to add a point
// there (opacity above, colour in the strip); right-click (or Delete over it) removes a point;
// double-click a colour point to pick its colour.
class TransferFunctionCurve : public QWidget {
    Q_OBJECT
  public:
    explicit TransferFunctionCurve(SurveySession* session, QWidget* parent = nullptr);

    // Widget position of an opacity point / colour point (for tests).
    QPointF opacityPointPosition(int index) const;
    QPointF colorPointPosition(int index) const;
    QSize sizeHint() const override { return {360, 190}; }

    // The amplitude scale under the colour strip: the range's ends (and zero when inside it),
    // with a true minus sign, where no control point can cover them.
    struct ValueLabel {
        QString text;
        QRectF rect;
    };
    std::vector<ValueLabel> valueLabels() const;

    // Called with the new TF and a description on every change; `gesture` groups one drag's edits.
    std::function<void(const TransferFunction&, const QString&, int gesture)> edit;

  protected:
    void paintEvent(QPaintEvent* event) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;

  private:
    QRectF curveArea() const;
    QRectF stripArea() const;
    double positionAt(double x) const;
    double opacityAt(double y) const;
    std::optional<int> opacityPointNear(QPointF p) const;
    std::optional<int> colorPointNear(QPointF p) const;
    void commit(TransferFunction tf, const QString& text);

    SurveySession* session_;
    enum class Drag { None, Opacity, Color } drag_ = Drag::None;
    int dragIndex_ = -1;
    int gesture_ = 0;
};

// The transfer-function dock: editor, presets, value range, save/load and the points table.
class TransferFunctionDock : public SessionDock {
    Q_OBJECT
  public:
    // Made once; its body is made for each session (setSession; none: empty).
    TransferFunctionDock(QUndoStack* undo, QWidget* parent = nullptr);
    void setSession(SurveySession* session) override;

    TransferFunctionCurve* editor() const { return editor_; }
    OpacityPointsModel* model() const { return model_; }
    QComboBox* presets() const { return presets_; }
    // A preset by name (TransferFunction::presetNames), as one undoable edit; throws
    // penumbra::Error for another name.
    void applyPreset(const QString& name);
    // Save the session's TF to a JSON file / load one as an undoable edit: empty, or why not.
    QString saveTo(const QString& path);
    QString loadFrom(const QString& path);

  private:
    void push(const TransferFunction& tf, const QString& text, int gesture);
    void syncRange();

    SurveySession* session_ = nullptr;
    QUndoStack* undo_;
    TransferFunctionCurve* editor_ = nullptr;
    OpacityPointsModel* model_ = nullptr;
    QComboBox* presets_;
    QDoubleSpinBox* rangeMin_;
    QDoubleSpinBox* rangeMax_;
    QLabel* kind_;
    bool syncing_ = false;
};

}  // namespace penumbra::ui
