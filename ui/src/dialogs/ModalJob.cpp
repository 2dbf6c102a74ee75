#include "dialogs/ModalJob.h"

#include <QEventLoop>
#include <QProgressDialog>

#include "jobs/JobRunner.h"

namespace penumbra::ui {

ModalJobResult runModalJob(QWidget* parent, const QString& label,
                           std::function<void(const ProgressCallback&)> work,
                           const std::function<void(double)>& progressed) {
    JobRunner jobs;
    QProgressDialog dialog(label, QObject::tr("Cancel"), 0, 1000, parent);
    dialog.setWindowModality(Qt::WindowModal);
    dialog.setMinimumDuration(200);
    QEventLoop loop;
    ModalJobResult result;
    bool succeeded = false, cancelled = false;
    QObject::connect(&jobs, &JobRunner::progress, &dialog, [&](double f) {
        dialog.setValue(static_cast<int>(f * 1000));
        if (progressed) progressed(f);
    });
    QObject::connect(&dialog, &QProgressDialog::canceled, &jobs, &JobRunner::cancel);
    QObject::connect(&jobs, &JobRunner::failed, &dialog,
                     [&result](const QString& m) { result.failure = m; });
    QObject::connect(&jobs, &JobRunner::cancelled, &dialog, [&cancelled] { cancelled = true; });
    QObject::connect(&jobs, &JobRunner::idle, &loop, &QEventLoop::quit);
    jobs.start([&succeeded, work = std::move(work)](const ProgressCallback& progress) {
        work(progress);
        return std::function<void()>([&succeeded] { succeeded = true; });
    });
    loop.exec();
    dialog.reset();
    result.outcome = cancelled   ? ModalJobResult::Outcome::Cancelled
                     : succeeded ? ModalJobResult::Outcome::Done
                                 : ModalJobResult::Outcome::Failed;
    return result;
}

}  // namespace penumbra::ui
