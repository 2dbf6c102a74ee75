#pragma once

#include <QMessageBox>
#include <QWizard>

#include <filesystem>
#include <functional>
#include <optional>

#include "penumbra/seismic/Import.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;
class QSpinBox;
class QTableWidget;

namespace penumbra::ui {

class CheckedPage;

// SEG-Y import in three pages: the file with its textual and binary headers (and why it cannot
// be imported, when it cannot); the header bytes of inline, crossline, CDP X/Y and scalar with a
// live geometry preview (Next only once they give a geometry); the CRS (checked, with a corner's
// latitude/longitude) and where to write: a dataset folder, or for a new project the project
// file (its dataset goes to the project's volumes/ folder). Finishing runs the import with a
// cancellable progress dialog; a folder that holds a dataset is replaced only after asking, and a
// cancelled or failed import leaves the folder as it was.
class ImportWizard : public QWizard {
    Q_OBJECT
  public:
    enum class Purpose { Dataset, NewProject };
    explicit ImportWizard(QWidget* parent = nullptr, const QString& segyPath = {},
                          Purpose purpose = Purpose::Dataset);

    // Where projects go unless the user says otherwise: <Documents>/Penumbra Projects.
    static QString defaultProjectsFolder();

    // The controls, for tests and for the main window.
    QLineEdit* fileEdit() const { return file_; }
    QPlainTextEdit* textHeader() const { return textHeader_; }
    QSpinBox* inlineByte() const { return inlineByte_; }
    QSpinBox* crosslineByte() const { return crosslineByte_; }
    QLabel* geometryPreview() const { return preview_; }
    QLineEdit* crsEdit() const { return crs_; }
    QLabel* crsPreview() const { return crsPreview_; }
    QLineEdit* outputEdit() const { return output_; }
    QComboBox* formatBox() const { return format_; }
    QLabel* fileProblem() const { return fileProblem_; }
    QTableWidget* binaryHeaderTable() const { return binaryHeader_; }
    QLineEdit* projectEdit() const { return project_; }  // NewProject only (else null)
    // The project file chosen on the last page (NewProject).
    QString projectManifest() const;

    // The scan of the current file with the current header bytes, if it succeeded.
    const std::optional<SegyInfo>& scan() const { return scan_; }
    // Where the dataset went, after a successful import.
    const std::optional<std::filesystem::path>& imported() const { return imported_; }
    // Runs the import now (what Finish does); returns false (with a message shown) on failure.
    bool runImport();

    // Asks whether to replace the dataset that the output folder already holds (a message box
    // unless a test sets another handler). Yes replaces it; anything else keeps it.
    using ReplaceHandler = std::function<QMessageBox::StandardButton(const QString& question)>;
    void setReplaceHandler(ReplaceHandler handler) { askReplace_ = std::move(handler); }

    void accept() override;

  protected:
    bool eventFilter(QObject* watched, QEvent* event) override;

  private:
    void loadFile();
    void rescan();
    void checkCrs();
    void proposeOutput();
    SegyReadOptions readOptions() const;

    Purpose purpose_;
    CheckedPage* filePage_ = nullptr;
    CheckedPage* geometryPage_ = nullptr;
    QLabel* fileProblem_ = nullptr;
    QLineEdit* project_ = nullptr;
    bool headersRead_ = false;
    bool tracesReadable_ = false;  // checkSegyTraces passed
    bool outputEdited_ = false;    // the user typed a folder: no more proposals
    QString loadedFile_;

    QLineEdit* file_;
    QPlainTextEdit* textHeader_;
    QTableWidget* binaryHeader_;
    QSpinBox* inlineByte_;
    QSpinBox* crosslineByte_;
    QSpinBox* cdpXByte_;
    QSpinBox* cdpYByte_;
    QSpinBox* scalarByte_;
    QComboBox* endian_;
    QCheckBox* fillMissing_;
    QLabel* preview_;
    QLineEdit* crs_;
    QLabel* crsPreview_;
    QLineEdit* output_;
    QComboBox* format_;
    std::optional<SegyInfo> scan_;
    std::optional<int> epsg_;
    std::optional<std::filesystem::path> imported_;
    ReplaceHandler askReplace_;
};

}  // namespace penumbra::ui
