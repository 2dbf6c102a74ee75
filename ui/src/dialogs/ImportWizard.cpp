#include "dialogs/ImportWizard.h"

#include <QApplication>
#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QFileInfo>
#include <QFontDatabase>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeyEvent>
#include <QLabel>
#include <QLineEdit>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QStandardPaths>
#include <QTableWidget>
#include <QTimer>
#include <QVBoxLayout>
#include <QWizardPage>

#include "dialogs/ModalJob.h"
#include "penumbra/core/Error.h"
#include "penumbra/survey/Geodesy.h"

namespace penumbra::ui {

// A page whose Next (or Finish) waits on a condition of the wizard.
class CheckedPage : public QWizardPage {
  public:
    CheckedPage(QWidget* parent, std::function<bool()> complete)
        : QWizardPage(parent), complete_(std::move(complete)) {}
    bool isComplete() const override { return complete_(); }
    void recheck() { emit completeChanged(); }

  private:
    std::function<bool()> complete_;
};

namespace {

QSpinBox* byteBox(QWidget* parent, int value, const char* name) {
    auto* box = new QSpinBox(parent);
    box->setObjectName(QString::fromLatin1(name));
    box->setRange(1, 237);
    box->setValue(value);
    return box;
}

}  // namespace

QString ImportWizard::defaultProjectsFolder() {
    return QStandardPaths::writableLocation(QStandardPaths::DocumentsLocation) +
           QStringLiteral("/Penumbra Projects");
}

ImportWizard::ImportWizard(QWidget* parent, const QString& segyPath, Purpose purpose)
    : QWizard(parent), purpose_(purpose) {
    setObjectName(QStringLiteral("importWizard"));
    setWindowTitle(purpose == Purpose::NewProject ? tr("New Project from SEG-Y")
                                                  : tr("Import SEG-Y"));
    setOption(QWizard::NoBackButtonOnStartPage);
    resize(820, 620);

    // Page 1: the file and its headers; Next once the headers could be read.
    filePage_ = new CheckedPage(this, [this] { return headersRead_ && tracesReadable_; });
    filePage_->setTitle(tr("SEG-Y file"));
    filePage_->setSubTitle(tr("The textual and binary headers of the file."));
    auto* fileLayout = new QVBoxLayout(filePage_);
    auto* fileRow = new QHBoxLayout;
    file_ = new QLineEdit(segyPath, filePage_);
    file_->setObjectName(QStringLiteral("segyFile"));
    file_->setPlaceholderText(tr("Path of a SEG-Y file (Browse… or type it and press Return)"));
    // Return loads the file typed: it must not also press Next and skip this page.
    file_->installEventFilter(this);
    auto* browse = new QPushButton(tr("Browse…"), filePage_);
    fileRow->addWidget(file_, 1);
    fileRow->addWidget(browse);
    fileLayout->addLayout(fileRow);
    fileProblem_ = new QLabel(filePage_);
    fileProblem_->setObjectName(QStringLiteral("fileProblem"));
    fileProblem_->setWordWrap(true);
    fileProblem_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    fileProblem_->setStyleSheet(QStringLiteral("color: #a01010;"));
    fileProblem_->hide();
    fileLayout->addWidget(fileProblem_);
    textHeader_ = new QPlainTextEdit(filePage_);
    textHeader_->setObjectName(QStringLiteral("textHeader"));
    textHeader_->setReadOnly(true);
    textHeader_->setFont(QFontDatabase::systemFont(QFontDatabase::FixedFont));
    textHeader_->setLineWrapMode(QPlainTextEdit::NoWrap);
    fileLayout->addWidget(textHeader_, 3);
    binaryHeader_ = new QTableWidget(0, 2, filePage_);
    binaryHeader_->setObjectName(QStringLiteral("binaryHeader"));
    binaryHeader_->setHorizontalHeaderLabels({tr("Binary header field"), tr("Value")});
    // The field column as wide as its title and its longest name, the values taking the rest.
    binaryHeader_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
    binaryHeader_->horizontalHeader()->setStretchLastSection(true);
    binaryHeader_->verticalHeader()->hide();
    fileLayout->addWidget(binaryHeader_, 2);
    addPage(filePage_);
    connect(browse, &QPushButton::clicked, this, [this] {
        const QString path = QFileDialog::getOpenFileName(
            this, tr("SEG-Y file"), {}, tr("SEG-Y (*.sgy *.segy *.SGY *.SEGY);;All files (*)"));
        if (path.isEmpty()) return;
        file_->setText(path);
        loadFile();
    });
    // Loaded when typing ends (Return or leaving the field), not on every keystroke: a partial
    // path such as "/" is not a file to scan or to name a dataset after.
    connect(file_, &QLineEdit::editingFinished, this, [this] { loadFile(); });

    // Page 2: header bytes and the geometry they give; Next only once they give one.
    geometryPage_ = new CheckedPage(this, [this] { return scan_.has_value(); });
    geometryPage_->setTitle(tr("Geometry"));
    geometryPage_->setSubTitle(tr(
        "Where the trace headers keep the line numbers and coordinates (1-based byte positions)."));
    auto* form = new QFormLayout(geometryPage_);
    inlineByte_ = byteBox(geometryPage_, 189, "inlineByte");
    crosslineByte_ = byteBox(geometryPage_, 193, "crosslineByte");
    cdpXByte_ = byteBox(geometryPage_, 181, "cdpXByte");
    cdpYByte_ = byteBox(geometryPage_, 185, "cdpYByte");
    scalarByte_ = byteBox(geometryPage_, 71, "scalarByte");
    endian_ = new QComboBox(geometryPage_);
    endian_->addItems({tr("Detect"), tr("Big-endian"), tr("Little-endian")});
    fillMissing_ = new QCheckBox(tr("Fill bins without a trace with zeros"), geometryPage_);
    preview_ = new QLabel(geometryPage_);
    preview_->setObjectName(QStringLiteral("geometryPreview"));
    preview_->setWordWrap(true);
    preview_->setTextInteractionFlags(Qt::TextSelectableByMouse);
    preview_->setMinimumHeight(140);
    form->addRow(tr("Inline"), inlineByte_);
    form->addRow(tr("Crossline"), crosslineByte_);
    form->addRow(tr("CDP X"), cdpXByte_);
    form->addRow(tr("CDP Y"), cdpYByte_);
    form->addRow(tr("Coordinate scalar"), scalarByte_);
    form->addRow(tr("Byte order"), endian_);
    form->addRow(fillMissing_);
    form->addRow(tr("Geometry"), preview_);
    addPage(geometryPage_);
    for (QSpinBox* box : {inlineByte_, crosslineByte_, cdpXByte_, cdpYByte_, scalarByte_})
        connect(box, &QSpinBox::valueChanged, this, [this] { rescan(); });
    connect(endian_, &QComboBox::currentIndexChanged, this, [this] { rescan(); });
    connect(fillMissing_, &QCheckBox::toggled, this, [this] { rescan(); });

    // Page 3: CRS and where it goes.
    auto* outputPage = new QWizardPage(this);
    outputPage->setTitle(tr("Coordinates and output"));
    outputPage->setSubTitle(
        purpose == Purpose::NewProject
            ? tr("The projected CRS of the CDP coordinates (leave empty for X/Y only), and where "
                 "to save the project (its volume goes into the project's folder).")
            : tr("The projected CRS of the CDP coordinates (leave empty for X/Y only), and the "
                 "dataset folder."));
    auto* outForm = new QFormLayout(outputPage);
    crs_ = new QLineEdit(outputPage);
    crs_->setObjectName(QStringLiteral("crs"));
    // Says what to type without looking like a value already typed.
    crs_->setPlaceholderText(tr("none (X/Y only); for example EPSG:23031"));
    crsPreview_ = new QLabel(outputPage);
    crsPreview_->setObjectName(QStringLiteral("crsPreview"));
    crsPreview_->setWordWrap(true);
    // Two lines reserved from the start: a message that grows to a second line while typing
    // would move the rows below it under the mouse.
    crsPreview_->setMinimumHeight(2 * crsPreview_->fontMetrics().lineSpacing());
    crsPreview_->setAlignment(Qt::AlignLeft | Qt::AlignTop);
    output_ = new QLineEdit(outputPage);
    output_->setObjectName(QStringLiteral("outputFolder"));
    connect(output_, &QLineEdit::textEdited, this, [this] { outputEdited_ = true; });
    format_ = new QComboBox(outputPage);
    format_->setObjectName(QStringLiteral("outputFormat"));
    format_->addItems({QStringLiteral("float32"), QStringLiteral("uint8")});
    outForm->addRow(tr("CRS"), crs_);
    outForm->addRow(QString(), crsPreview_);
    if (purpose == Purpose::NewProject) {
        auto* row = new QHBoxLayout;
        project_ = new QLineEdit(outputPage);
        project_->setObjectName(QStringLiteral("projectFile"));
        auto* choose = new QPushButton(tr("Browse…"), outputPage);
        row->addWidget(project_, 1);
        row->addWidget(choose);
        outForm->addRow(tr("Project file"), row);
        output_->setReadOnly(true);  // follows the project: <folder>/volumes/<name>
        outForm->addRow(tr("Volume folder"), output_);
        connect(choose, &QPushButton::clicked, this, [this] {
            const QString path =
                QFileDialog::getSaveFileName(this, tr("Save the New Project As"), project_->text(),
                                             tr("Penumbra projects (*.penumbra)"));
            if (!path.isEmpty()) project_->setText(path);
        });
        connect(project_, &QLineEdit::textChanged, this, [this] {
            const QFileInfo manifest(projectManifest());
            output_->setText(manifest.fileName().isEmpty()
                                 ? QString()
                                 : manifest.absolutePath() + QStringLiteral("/volumes/") +
                                       manifest.completeBaseName());
        });
    } else {
        outForm->addRow(tr("Dataset folder"), output_);
    }
    outForm->addRow(tr("Voxel format"), format_);
    addPage(outputPage);
    connect(crs_, &QLineEdit::textChanged, this, [this] { checkCrs(); });
    if (!segyPath.isEmpty()) loadFile();
}

QString ImportWizard::projectManifest() const {
    if (!project_) return {};
    QString path = project_->text().trimmed();
    if (!path.isEmpty() && !path.endsWith(QLatin1String(".penumbra")))
        path += QStringLiteral(".penumbra");
    return path;
}

bool ImportWizard::eventFilter(QObject* watched, QEvent* event) {
    if (watched == file_ && event->type() == QEvent::KeyPress) {
        const int key = static_cast<QKeyEvent*>(event)->key();
        if (key == Qt::Key_Return || key == Qt::Key_Enter) {
            loadFile();
            return true;
        }
    }
    return QWizard::eventFilter(watched, event);
}

SegyReadOptions ImportWizard::readOptions() const {
    SegyReadOptions options;
    options.headerBytes = {inlineByte_->value(), crosslineByte_->value(), cdpXByte_->value(),
                           cdpYByte_->value(), scalarByte_->value()};
    if (endian_->currentIndex() == 1) options.endianness = SegyEndianness::Big;
    if (endian_->currentIndex() == 2) options.endianness = SegyEndianness::Little;
    options.fillMissingTraces = fillMissing_->isChecked();
    return options;
}

void ImportWizard::loadFile() {
    const QString path = file_->text().trimmed();
    if (path == loadedFile_ && (headersRead_ || path.isEmpty())) return;  // Return, then focus-out
    loadedFile_ = path;
    textHeader_->clear();
    binaryHeader_->setRowCount(0);
    headersRead_ = false;
    tracesReadable_ = false;
    QString problem;
    if (!path.isEmpty()) {
        try {
            const SegyHeaders headers = readSegyHeaders(path.toStdString());
            headersRead_ = true;
            textHeader_->setPlainText(QString::fromStdString(headers.textHeader));
            for (const auto& [name, value] : headers.binaryHeader) {
                const int row = binaryHeader_->rowCount();
                binaryHeader_->insertRow(row);
                binaryHeader_->setItem(row, 0, new QTableWidgetItem(QString::fromStdString(name)));
                binaryHeader_->setItem(row, 1, new QTableWidgetItem(QString::number(value)));
            }
            // The headers are shown even when the traces cannot be read (truncated, not SEG-Y);
            // then no header byte chosen on the next page could help, and Next stays off.
            checkSegyTraces(path.toStdString(), headers.endianness);
            tracesReadable_ = true;
        } catch (const Error& e) {
            problem = QString::fromStdString(e.what());
        }
    }
    rescan();
    // Headers that read but traces that do not (truncated, not SEG-Y, prestack): said here, on
    // the page the user is looking at, not only on the next one.
    if (problem.isEmpty() && headersRead_ && !scan_)
        problem = preview_->text().section(QLatin1Char('\n'), 1);
    fileProblem_->setText(problem.isEmpty() ? QString() : tr("Cannot import: %1").arg(problem));
    fileProblem_->setVisible(!problem.isEmpty());
    filePage_->recheck();
    proposeOutput();
}

void ImportWizard::proposeOutput() {
    // A dataset folder or a new project named after the file, in the projects folder: the
    // SEG-Y's own folder may be read-only or shared (a delivery area). Only for a real file, and
    // never over what the user typed.
    const QFileInfo info(file_->text().trimmed());
    if (!info.isFile() || info.completeBaseName().isEmpty()) return;
    const QString name = info.completeBaseName();
    if (purpose_ == Purpose::NewProject) {
        if (project_->text().isEmpty())
            project_->setText(defaultProjectsFolder() + QLatin1Char('/') + name + QLatin1Char('/') +
                              name + QStringLiteral(".penumbra"));
        return;
    }
    if (outputEdited_) return;
    output_->setText(defaultProjectsFolder() + QLatin1Char('/') + name +
                     QStringLiteral("-dataset"));
}

void ImportWizard::rescan() {
    scan_.reset();
    if (file_->text().trimmed().isEmpty()) {
        preview_->setText(tr("No file."));
        geometryPage_->recheck();
        return;
    }
    try {
        scan_ = scanSegy(file_->text().trimmed().toStdString(), readOptions());
        const Survey& s = scan_->survey;
        preview_->setText(tr("IL %1–%2 (%3)\nXL %4–%5 (%6)\n%7 samples at %8 µs\n%9, %10-endian, "
                             "%11-sorted, %12 traces%13\n"
                             "bin %14 × %15, rotation %16°, fit RMS %17")
                              .arg(s.inlines.first)
                              .arg(s.inlines.last)
                              .arg(s.inlines.count())
                              .arg(s.crosslines.first)
                              .arg(s.crosslines.last)
                              .arg(s.crosslines.count())
                              .arg(scan_->samples)
                              .arg(scan_->sampleIntervalUs)
                              .arg(QString::fromStdString(describe(scan_->format)),
                                   toString(scan_->endianness), toString(scan_->sorting))
                              .arg(scan_->traceCount)
                              .arg(scan_->missingTraces > 0
                                       ? tr(", %1 missing (filled)").arg(scan_->missingTraces)
                                       : QString())
                              .arg(s.binSize()[0], 0, 'f', 2)
                              .arg(s.binSize()[1], 0, 'f', 2)
                              .arg(s.rotationDegrees(), 0, 'f', 2)
                              .arg(scan_->fit.rmsResidual, 0, 'f', 3));
    } catch (const Error& e) {
        preview_->setText(
            tr("Cannot use these settings:\n%1").arg(QString::fromStdString(e.what())));
    }
    geometryPage_->recheck();
    checkCrs();
}

void ImportWizard::checkCrs() {
    epsg_.reset();
    const QString text = crs_->text().trimmed();
    if (text.isEmpty()) {
        crsPreview_->setText(tr("No CRS: the survey works in X/Y only."));
        return;
    }
    try {
        const int epsg = parseEpsg(text.toStdString());
        GeoReference geo(epsg);
        epsg_ = epsg;
        QString preview = QString::fromStdString(geo.crsName());
        if (scan_) {
            const auto corner = scan_->survey.corners()[0];
            const LatLon ll = geo.toWgs84(corner.xy);
            preview += tr("\nIL %1 / XL %2: %3°, %4° (%5)")
                           .arg(corner.il)
                           .arg(corner.xl)
                           .arg(ll.lat, 0, 'f', 6)
                           .arg(ll.lon, 0, 'f', 6)
                           .arg(QString::fromStdString(toMgrs(ll)));
        }
        crsPreview_->setText(preview);
    } catch (const Error& e) {
        crsPreview_->setText(QString::fromStdString(e.what()));
    }
}

bool ImportWizard::runImport() {
    if (!scan_) {
        QMessageBox::warning(this, tr("Import SEG-Y"), preview_->text());
        return false;
    }
    if (!crs_->text().trimmed().isEmpty() && !epsg_) {
        QMessageBox::warning(this, tr("Import SEG-Y"), crsPreview_->text());
        return false;
    }
    if (output_->text().trimmed().isEmpty()) {
        QMessageBox::warning(this, tr("Import SEG-Y"), tr("Choose a dataset folder."));
        return false;
    }
    ImportOptions options;
    options.read = readOptions();
    options.epsg = epsg_;
    options.output = format_->currentIndex() == 1 ? VoxelType::UInt8 : VoxelType::Float32;
    if (purpose_ == Purpose::NewProject && QFileInfo(projectManifest()).fileName().isEmpty()) {
        QMessageBox::warning(this, windowTitle(), tr("Choose where to save the project."));
        return false;
    }
    const std::filesystem::path source = file_->text().trimmed().toStdString(),
                                target = output_->text().trimmed().toStdString();
    try {
        checkDatasetTarget(target, ExistingDataset::Refuse);
    } catch (const DatasetExistsError&) {
        const QString question =
            tr("%1 already holds a dataset.\n\nReplace it with the import of %2? The old "
               "dataset stays as it is until the import has finished.")
                .arg(QString::fromStdString(target.string()), QFileInfo(file_->text()).fileName());
        const auto answer = askReplace_
                                ? askReplace_(question)
                                : QMessageBox::question(this, tr("Import SEG-Y"), question,
                                                        QMessageBox::Yes | QMessageBox::Cancel,
                                                        QMessageBox::Cancel);
        if (answer != QMessageBox::Yes) return false;
        options.existing = ExistingDataset::Replace;
    } catch (const Error& e) {
        QMessageBox::warning(this, tr("Import SEG-Y"), QString::fromStdString(e.what()));
        return false;
    }
    const ModalJobResult run =
        runModalJob(this, tr("Importing %1…").arg(file_->text()),
                    [source, target, options](const ProgressCallback& progress) {
                        importSegy(source, target, options, progress);
                    });
    if (run.outcome == ModalJobResult::Outcome::Cancelled) return false;
    if (run.outcome == ModalJobResult::Outcome::Failed) {
        QMessageBox::critical(this, tr("Import SEG-Y"), run.failure);
        return false;
    }
    imported_ = target;
    return true;
}

void ImportWizard::accept() {
    if (runImport()) QWizard::accept();
}

}  // namespace penumbra::ui
