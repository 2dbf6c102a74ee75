#pragma once

#include <QDialog>

#include <filesystem>
#include <functional>
#include <optional>

#include "penumbra/attributes/Attributes.h"

class QComboBox;
class QLineEdit;
class QSpinBox;

namespace penumbra::ui {

// Analysis ▸ Compute Attribute: the attribute (envelope, instantaneous phase or frequency,
// cosine of phase, RMS amplitude, semblance), its window where it takes one, and the dataset
// folder to write (by default beside the survey's, named after it and the attribute). Compute
// runs it on a job runner's thread behind a cancellable progress dialog; a folder that holds a
// dataset is replaced only after asking, and a cancelled or failed run leaves it as it was.
class AttributeDialog : public QDialog {
    Q_OBJECT
  public:
    // `source`: the dataset to compute from (a folder, .pvol or store).
    AttributeDialog(const std::filesystem::path& source, QWidget* parent = nullptr);

    QComboBox* kindBox() const { return kind_; }
    QSpinBox* windowBox() const { return window_; }
    QLineEdit* outputEdit() const { return output_; }
    // Runs the computation with the dialog's choices; true once the dataset is in place.
    bool runCompute();
    const std::optional<std::filesystem::path>& written() const { return written_; }
    // Tests: answers the replace question, and sees (and may stop, returning false) each
    // progress step, on the job's thread.
    void setAskReplace(std::function<bool(const QString&)> ask) { askReplace_ = std::move(ask); }
    void setProgressObserver(std::function<bool(double)> observer) {
        progressObserver_ = std::move(observer);
    }

  signals:
    void progressed(double fraction);

  public slots:
    void accept() override;

  private:
    void suggestOutput();
    std::filesystem::path source_;
    QComboBox* kind_ = nullptr;
    QSpinBox* window_ = nullptr;
    QLineEdit* output_ = nullptr;
    bool outputEdited_ = false;
    std::optional<std::filesystem::path> written_;
    std::function<bool(const QString&)> askReplace_;
    std::function<bool(double)> progressObserver_;
};

}  // namespace penumbra::ui
