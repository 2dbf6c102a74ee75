#pragma once

#include <QAbstractTableModel>

#include <functional>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

// The opacity control points of the session's transfer function as a table (amplitude,
// opacity), editable; rows follow the curve editor.
class OpacityPointsModel : public QAbstractTableModel {
    Q_OBJECT
  public:
    explicit OpacityPointsModel(SurveySession* session, QObject* parent = nullptr);
    int rowCount(const QModelIndex& parent = {}) const override;
    int columnCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role) const override;
    QVariant headerData(int section, Qt::Orientation orientation, int role) const override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;
    bool setData(const QModelIndex& index, const QVariant& value, int role) override;

    // Where edits go (the dock turns them into undoable commands).
    std::function<void(const TransferFunction&, const QString&)> edit;

  private:
    void reset();
    SurveySession* session_;
    int rows_ = 0;
};

}  // namespace penumbra::ui
