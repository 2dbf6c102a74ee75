#include "docks/LineDock.h"

#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QInputDialog>
#include <QLineEdit>
#include <QPlainTextEdit>
#include <QSignalBlocker>
#include <QToolButton>
#include <QUndoStack>
#include <QVBoxLayout>

#include "commands/Commands.h"
#include "docks/DockBody.h"
#include "penumbra/core/Error.h"

namespace penumbra::ui {
namespace {

// The columns' choice, as the dialogs offer it.
QComboBox* columnsBox(QWidget* parent) {
    auto* box = new QComboBox(parent);
    box->setObjectName(QStringLiteral("lineColumns"));
    box->addItem(QObject::tr("IL XL (line numbers)"),
                 static_cast<int>(LineColumns::InlineCrossline));
    box->addItem(QObject::tr("X Y (map coordinates)"), static_cast<int>(LineColumns::XY));
    return box;
}

// Asks for the columns of a file to import or export; false when cancelled.
bool askColumns(QWidget* parent, const QString& title, LineColumns& columns) {
    bool ok = false;
    const QStringList items{QObject::tr("IL XL (line numbers)"),
                            QObject::tr("X Y (map coordinates)")};
    const QString item =
        QInputDialog::getItem(parent, title, QObject::tr("Columns:"), items, 0, false, &ok);
    if (!ok) return false;
    columns = item == items[1] ? LineColumns::XY : LineColumns::InlineCrossline;
    return true;
}

}  // namespace

LineDock::LineDock(QUndoStack* undo, QWidget* parent)
    : SessionDock(tr("Arbitrary line"), parent), undo_(undo) {
    setObjectName(QStringLiteral("lineDock"));
}

void LineDock::setSession(SurveySession* session) {
    clearSessionBody(this, session_, session);
    view_ = nullptr;
    choice_ = nullptr;
    if (!session_) return;
    auto* body = new QWidget(this);
    auto* column = new QVBoxLayout(body);
    column->setContentsMargins(0, 0, 0, 0);
    column->setSpacing(2);
    auto* row = new QHBoxLayout;
    row->setContentsMargins(6, 2, 6, 0);
    choice_ = new QComboBox(body);
    choice_->setObjectName(QStringLiteral("lineChoice"));
    choice_->setMinimumContentsLength(12);
    choice_->setToolTip(tr("The line whose section is shown"));
    row->addWidget(choice_, 1);
    auto button = [&](const QString& name, const QString& text, const QString& tip) {
        auto* b = new QToolButton(body);
        b->setObjectName(name);
        b->setText(text);
        b->setToolTip(tip);
        row->addWidget(b);
        return b;
    };
    QToolButton* add = button(QStringLiteral("lineNew"), tr("New…"),
                              tr("A line from typed or pasted nodes (IL XL or X Y, one a row)"));
    QToolButton* import = button(QStringLiteral("lineImport"), tr("Import…"),
                                 tr("A line from an ASCII file of nodes"));
    export_ = button(QStringLiteral("lineExport"), tr("Export…"),
                     tr("The chosen line's nodes to an ASCII file"));
    rename_ = button(QStringLiteral("lineRename"), tr("Rename…"), tr("Rename the chosen line"));
    remove_ = button(QStringLiteral("lineRemove"), tr("Remove"),
                     tr("Remove the chosen line (Edit ▸ Undo brings it back)"));
    column->addLayout(row);
    view_ = new LineView(session_, body);
    column->addWidget(view_, 1);
    connect(view_, &LineView::horizonEdited, this,
            [this](int index, const Horizon& before, const QString& text) {
                undo_->push(new EditHorizonCommand(session_, index, before,
                                                   session_->horizon(index), text));
            });
    connect(view_, &LineView::message, this, &LineDock::message);
    setWidget(body);
    connect(add, &QToolButton::clicked, this, &LineDock::newLine);
    connect(import, &QToolButton::clicked, this, &LineDock::importDialog);
    connect(export_, &QToolButton::clicked, this, &LineDock::exportDialog);
    connect(rename_, &QToolButton::clicked, this, &LineDock::renameActive);
    connect(remove_, &QToolButton::clicked, this, &LineDock::removeActiveLine);
    connect(choice_, &QComboBox::currentIndexChanged, this, [this](int index) {
        if (session_) session_->setActiveLine(index);
    });
    connect(session_, &SurveySession::linesChanged, this, &LineDock::refillChoice);
    connect(session_, &SurveySession::activeLineChanged, this, &LineDock::refillChoice);
    refillChoice();
}

void LineDock::refillChoice() {
    if (!choice_) return;
    const QSignalBlocker block(choice_);
    choice_->clear();
    for (int i = 0; i < session_->lineCount(); ++i)
        choice_->addItem(QString::fromStdString(session_->line(i).name));
    choice_->setCurrentIndex(session_->activeLine());
    const bool any = session_->activeLine() >= 0;
    export_->setEnabled(any);
    rename_->setEnabled(any);
    remove_->setEnabled(any);
}

QString LineDock::addLineFromText(const QString& name, const QString& nodes, LineColumns columns) {
    try {
        ArbitraryLine line = parseLineText(nodes.toStdString(), tr("the typed nodes").toStdString(),
                                           session_->survey(), columns, name.toStdString());
        undo_->push(new AddLineCommand(session_, std::move(line), -1, tr("New line %1").arg(name)));
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

QString LineDock::importLine(const QString& path, LineColumns columns) {
    try {
        ArbitraryLine line = readLineText(path.toStdString(), session_->survey(), columns);
        const QString name = QString::fromStdString(line.name);
        undo_->push(
            new AddLineCommand(session_, std::move(line), -1, tr("Import line %1").arg(name)));
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

QString LineDock::exportActiveLine(const QString& path, LineColumns columns) {
    const int active = session_->activeLine();
    if (active < 0) return tr("No line chosen");
    try {
        writeLineText(path.toStdString(), session_->line(active), session_->survey(), columns);
    } catch (const Error& e) {
        return QString::fromStdString(e.what());
    }
    return {};
}

void LineDock::removeActiveLine() {
    const int active = session_ ? session_->activeLine() : -1;
    if (active < 0) return;
    undo_->push(new AddLineCommand(
        session_, session_->line(active), active,
        tr("Remove line %1").arg(QString::fromStdString(session_->line(active).name)), true));
}

void LineDock::newLine() {
    QDialog dialog(this);
    dialog.setWindowTitle(tr("New Arbitrary Line"));
    auto* form = new QFormLayout(&dialog);
    auto* name = new QLineEdit(tr("Line %1").arg(session_->lineCount() + 1), &dialog);
    name->setObjectName(QStringLiteral("lineName"));
    QComboBox* columns = columnsBox(&dialog);
    auto* nodes = new QPlainTextEdit(&dialog);
    nodes->setObjectName(QStringLiteral("lineNodes"));
    const Survey& s = session_->survey();
    nodes->setPlaceholderText(tr("One node a row, e.g.\n%1 %2\n%3 %4")
                                  .arg(s.inlines.first)
                                  .arg(s.crosslines.first)
                                  .arg(s.inlines.last)
                                  .arg(s.crosslines.last));
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, &dialog);
    form->addRow(tr("Name:"), name);
    form->addRow(tr("Columns:"), columns);
    form->addRow(tr("Nodes:"), nodes);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::rejected, &dialog, &QDialog::reject);
    connect(buttons, &QDialogButtonBox::accepted, &dialog, [&] {
        const QString problem = addLineFromText(
            name->text().trimmed().isEmpty() ? tr("Line") : name->text().trimmed(),
            nodes->toPlainText(), static_cast<LineColumns>(columns->currentData().toInt()));
        if (problem.isEmpty())
            dialog.accept();
        else
            nodes->setToolTip(problem), emit message(problem);
    });
    dialog.exec();
}

void LineDock::importDialog() {
    const QString path = QFileDialog::getOpenFileName(
        this, tr("Import Arbitrary Line"), {}, tr("Line nodes (*.txt *.dat *.csv);;All files (*)"));
    LineColumns columns;
    if (path.isEmpty() || !askColumns(this, tr("Import Arbitrary Line"), columns)) return;
    const QString problem = importLine(path, columns);
    emit message(problem.isEmpty() ? tr("Imported line from %1").arg(path) : problem);
}

void LineDock::exportDialog() {
    if (session_->activeLine() < 0) return;
    const QString path = QFileDialog::getSaveFileName(
        this, tr("Export Arbitrary Line"),
        QString::fromStdString(session_->line(session_->activeLine()).name) +
            QStringLiteral(".txt"),
        tr("Line nodes (*.txt);;All files (*)"));
    LineColumns columns;
    if (path.isEmpty() || !askColumns(this, tr("Export Arbitrary Line"), columns)) return;
    const QString problem = exportActiveLine(path, columns);
    emit message(problem.isEmpty() ? tr("Exported the line to %1").arg(path) : problem);
}

void LineDock::renameActive() {
    const int active = session_->activeLine();
    if (active < 0) return;
    const ArbitraryLine before = session_->line(active);
    bool ok = false;
    const QString name =
        QInputDialog::getText(this, tr("Rename Line"), tr("Name:"), QLineEdit::Normal,
                              QString::fromStdString(before.name), &ok)
            .trimmed();
    if (!ok || name.isEmpty() || name.toStdString() == before.name) return;
    ArbitraryLine after = before;
    after.name = name.toStdString();
    undo_->push(
        new EditLineCommand(session_, active, before, after, tr("Rename line %1").arg(name)));
}

}  // namespace penumbra::ui
