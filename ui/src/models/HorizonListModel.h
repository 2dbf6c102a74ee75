#pragma once

#include <QAbstractListModel>

#include <functional>

#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

// The session's horizons as a list: display/edit role the name, decoration the colour, check
// state whether it is shown, tooltip its coverage. Renaming goes through `rename` (undoable).
class HorizonListModel : public QAbstractListModel {
    Q_OBJECT
  public:
    explicit HorizonListModel(SurveySession* session, QObject* parent = nullptr);
    int rowCount(const QModelIndex& parent = {}) const override;
    QVariant data(const QModelIndex& index, int role) const override;
    bool setData(const QModelIndex& index, const QVariant& value, int role) override;
    Qt::ItemFlags flags(const QModelIndex& index) const override;

    std::function<void(int row, const QString& name)> rename;

  private:
    SurveySession* session_;
};

}  // namespace penumbra::ui
