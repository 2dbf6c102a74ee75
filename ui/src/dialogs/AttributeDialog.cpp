#include "dialogs/AttributeDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>

#include "dialogs/ModalJob.h"
#include "penumbra/core/Error.h"

namespace penumbra::ui {

namespace {

constexpr AttributeKind kKinds[] = {AttributeKind::Envelope,  AttributeKind::Phase,
                                    AttributeKind::Frequency, AttributeKind::CosinePhase,
                                    AttributeKind::Rms,       AttributeKind::Semblance};

}  // namespace

AttributeDialog::AttributeDialog(const std::filesystem::path& source, QWidget* parent)
    : QDialog(parent), source_(source) {
    setWindowTitle(tr("Compute Attribute"));
    setObjectName(QStringLiteral("attributeDialog"));
    setMinimumWidth(560);  // room for the output folder's path
    auto* form = new QFormLayout;
    kind_ = new QComboBox(this);
    kind_->setObjectName(QStringLiteral("attributeKind"));
    for (AttributeKind k : kKinds)
        kind_->addItem(QString::fromUtf8(attributeTitle(k)), static_cast<int>(k));
    form->addRow(tr("Attribute"), kind_);
    window_ = new QSpinBox(this);
    window_->setObjectName(QStringLiteral("attributeWindow"));
    window_->setRange(1, kMaxAttributeWindow);
    window_->setValue(kDefaultAttributeWindow);
    window_->setPrefix(QStringLiteral("± "));
    window_->setSuffix(tr(" samples"));
    form->addRow(tr("Window"), window_);
    output_ = new QLineEdit(this);
    output_->setObjectName(QStringLiteral("attributeOutput"));
    auto* browse = new QPushButton(tr("Browse…"), this);
    auto* row = new QHBoxLayout;
    row->addWidget(output_, 1);
    row->addWidget(browse);
    form->addRow(tr("Write to"), row);
    auto* note = new QLabel(
        tr("A new dataset beside the survey: the attribute as a float32 store, streamed a few "
           "inlines at a time."),
        this);
    note->setWordWrap(true);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    buttons->button(QDialogButtonBox::Ok)->setText(tr("Compute"));
    auto* column = new QVBoxLayout(this);
    column->addLayout(form);
    column->addWidget(note);
    column->addWidget(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, &AttributeDialog::accept);
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(output_, &QLineEdit::textEdited, this, [this] { outputEdited_ = true; });
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString folder =
            QFileDialog::getSaveFileName(this, tr("Attribute Dataset Folder"), output_->text());
        if (!folder.isEmpty()) output_->setText(folder), outputEdited_ = true;
    });
    connect(kind_, &QComboBox::currentIndexChanged, this, [this] {
        const auto kind = static_cast<AttributeKind>(kind_->currentData().toInt());
        window_->setEnabled(usesWindow(kind));
        if (!outputEdited_) suggestOutput();
    });
    window_->setEnabled(false);
    suggestOutput();
}

void AttributeDialog::suggestOutput() {
    namespace fs = std::filesystem;
    const fs::path folder = fs::is_directory(source_) ? source_ : source_.parent_path();
    const auto kind = static_cast<AttributeKind>(kind_->currentData().toInt());
    const fs::path name = folder.filename().string() + "-" + toString(kind);
    output_->setText(QString::fromStdString((folder.parent_path() / name).string()));
}

bool AttributeDialog::runCompute() {
    AttributeDatasetOptions options;
    options.params.kind = static_cast<AttributeKind>(kind_->currentData().toInt());
    options.params.window = window_->value();
    options.params.sampleInterval = 0;  // from the survey
    const std::filesystem::path target = output_->text().trimmed().toStdString();
    if (target.empty()) {
        QMessageBox::warning(this, windowTitle(), tr("Choose a folder to write the attribute to."));
        return false;
    }
    try {
        checkDatasetTarget(target, ExistingDataset::Refuse);
    } catch (const DatasetExistsError&) {
        const QString question = tr("%1 already holds a dataset. Replace it?").arg(output_->text());
        const bool yes = askReplace_
                             ? askReplace_(question)
                             : QMessageBox::question(this, windowTitle(), question,
                                                     QMessageBox::Yes | QMessageBox::Cancel,
                                                     QMessageBox::Cancel) == QMessageBox::Yes;
        if (!yes) return false;
        options.existing = ExistingDataset::Replace;
    } catch (const Error& e) {
        QMessageBox::warning(this, windowTitle(), QString::fromStdString(e.what()));
        return false;
    }
    const ModalJobResult run = runModalJob(
        this, tr("Computing %1…").arg(kind_->currentText()),
        [this, options, target](const ProgressCallback& progress) {
            computeAttributeDataset(source_, target, options, [&](double f) {
                return (!progressObserver_ || progressObserver_(f)) && progress(f);
            });
        },
        [this](double f) { emit progressed(f); });
    if (run.outcome == ModalJobResult::Outcome::Cancelled) return false;
    if (run.outcome == ModalJobResult::Outcome::Failed) {
        QMessageBox::critical(this, windowTitle(), run.failure);
        return false;
    }
    written_ = target;
    return true;
}

void AttributeDialog::accept() {
    if (runCompute()) QDialog::accept();
}

}  // namespace penumbra::ui
