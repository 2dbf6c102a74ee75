#include "models/HorizonListModel.h"

#include <QColor>

#include <algorithm>

namespace penumbra::ui {

HorizonListModel::HorizonListModel(SurveySession* session, QObject* parent)
    : QAbstractListModel(parent), session_(session) {
    // The session is the source of truth; the list is rebuilt when horizons come and go.
    connect(session_, &SurveySession::horizonsChanged, this, [this] {
        beginResetModel();
        endResetModel();
    });
    connect(session_, &SurveySession::horizonChanged, this, [this](int row) {
        if (row >= 0 && row < rowCount()) emit dataChanged(index(row), index(row));
    });
}

int HorizonListModel::rowCount(const QModelIndex& parent) const {
    return parent.isValid() ? 0 : session_->horizonCount();
}

QVariant HorizonListModel::data(const QModelIndex& index, int role) const {
    if (!index.isValid() || index.row() < 0 || index.row() >= rowCount()) return {};
    const auto& entry = session_->horizonEntry(index.row());
    const Horizon& h = entry.horizon;
    switch (role) {
        case Qt::DisplayRole:
        case Qt::EditRole:
            return QString::fromStdString(h.name);
        case Qt::DecorationRole:
            return QColor(h.colour.r, h.colour.g, h.colour.b);
        case Qt::CheckStateRole:
            return entry.visible ? Qt::Checked : Qt::Unchecked;
        case Qt::ToolTipRole: {
            const int64_t defined = h.grid.definedCount(),
                          total = std::max<int64_t>(1, h.grid.size());
            return tr("%1 (%2): %3 of %4 traces (%5 %), %6 interpolated, %7 seeds")
                .arg(QString::fromStdString(h.name), QString::fromLatin1(toString(h.event)))
                .arg(defined)
                .arg(h.grid.size())
                .arg(100.0 * double(defined) / double(total), 0, 'f', 1)
                .arg(h.grid.count(HorizonCell::Interpolated))
                .arg(h.seeds.size());
        }
        default:
            return {};
    }
}

bool HorizonListModel::setData(const QModelIndex& index, const QVariant& value, int role) {
    if (!index.isValid() || index.row() >= rowCount()) return false;
    if (role == Qt::CheckStateRole) {
        session_->setHorizonVisible(index.row(), value.toInt() == Qt::Checked);
        return true;
    }
    if (role == Qt::EditRole) {
        const QString name = value.toString().trimmed();
        if (name.isEmpty()) return false;
        if (rename) rename(index.row(), name);
        return true;
    }
    return false;
}

Qt::ItemFlags HorizonListModel::flags(const QModelIndex& index) const {
    if (!index.isValid()) return Qt::NoItemFlags;
    return Qt::ItemIsSelectable | Qt::ItemIsEnabled | Qt::ItemIsEditable | Qt::ItemIsUserCheckable;
}

}  // namespace penumbra::ui
