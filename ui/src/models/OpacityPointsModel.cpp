#include "models/OpacityPointsModel.h"

#include <algorithm>

namespace penumbra::ui {

OpacityPointsModel::OpacityPointsModel(SurveySession* session, QObject* parent)
    : QAbstractTableModel(parent), session_(session) {
    rows_ = static_cast<int>(session_->transferFunction().opacity.size());
    connect(session_, &SurveySession::transferFunctionChanged, this, &OpacityPointsModel::reset);
}

void OpacityPointsModel::reset() {
    const int rows = static_cast<int>(session_->transferFunction().opacity.size());
    if (rows == rows_) {
        if (rows > 0) emit dataChanged(index(0, 0), index(rows - 1, 1));
        return;
    }
    beginResetModel();
    rows_ = rows;
    endResetModel();
}

int OpacityPointsModel::rowCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : rows_;
}
int OpacityPointsModel::columnCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : 2;
}

QVariant OpacityPointsModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() >= rows_ ||
        (role != Qt::DisplayRole && role != Qt::EditRole))
        return {};
    const TransferFunction& tf = session_->transferFunction();
    const OpacityPoint& p = tf.opacity[static_cast<std::size_t>(index.row())];
    if (index.column() == 0) return tf.valueMin + p.position * (tf.valueMax - tf.valueMin);
    return static_cast<double>(p.opacity);
}

QVariant OpacityPointsModel::headerData(int section, Qt::Orientation orientation, int role) const {
    if (role != Qt::DisplayRole) return {};
    if (orientation == Qt::Vertical) return section + 1;
    return section == 0 ? tr("Amplitude") : tr("Opacity");
}

Qt::ItemFlags OpacityPointsModel::flags(const QModelIndex& index) const {
    if (!index.isValid()) return Qt::NoItemFlags;
    return Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsEditable;
}

bool OpacityPointsModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (!index.isValid() || role != Qt::EditRole || index.row() >= rows_) return false;
    bool ok = false;
    const double v = value.toDouble(&ok);
    if (!ok) return false;
    TransferFunction tf = session_->transferFunction();
    OpacityPoint& p = tf.opacity[static_cast<std::size_t>(index.row())];
    if (index.column() == 0)
        p.position = std::clamp((v - tf.valueMin) / (tf.valueMax - tf.valueMin), 0.0, 1.0);
    else
        p.opacity = static_cast<float>(std::clamp(v, 0.0, 1.0));
    tf.sortPoints();
    if (edit) edit(tf, tr("Edit opacity point"));
    return true;
}

}  // namespace penumbra::ui
