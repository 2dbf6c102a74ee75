#pragma once

// The project lifecycle of the workspace, without widgets: which project is open (its manifest,
// its lock, whether it is read-only, and the state last loaded or saved, the baseline of
// "modified"), opening it (the lock, recovery of unsaved work, a missing volume), saving, Save As,
// autosave on an injectable clock, and the question about unsaved changes. What only the window
// knows (its views, its layout, its dialogs) comes through ProjectWorkspace; a test gives a fake.
#include <QObject>
#include <QString>

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "penumbra/project/Project.h"
#include "penumbra/project/ProjectLock.h"
#include "penumbra/ui/SurveySession.h"

namespace penumbra::ui {

enum class ProjectPrompt { Recover, LockedElsewhere, UnsavedChanges, MissingVolume, Warnings };
// Later: keep a recovery file for another time (neither recover nor discard it).
enum class ProjectAnswer { Yes, No, Cancel, Save, Discard, Open, Ok, Later };

class ProjectWorkspace {
  public:
    virtual ~ProjectWorkspace() = default;
    virtual SurveySession* session() const = 0;
    // Takes a new session and shows it (the window hands it to its views).
    virtual void openSession(std::unique_ptr<SurveySession> session) = 0;
    // The window's layout (QMainWindow::saveGeometry and saveState), and restoring a saved one.
    virtual QByteArray layoutGeometry() const = 0;
    virtual QByteArray layoutState() const = 0;
    virtual void restoreLayout(const QByteArray& geometry, const QByteArray& state) = 0;
    // A question with these answers (the first is the default).
    virtual ProjectAnswer ask(ProjectPrompt prompt, const QString& text,
                              const std::vector<ProjectAnswer>& answers) = 0;
    virtual void showError(const QString& title, const QString& text) = 0;
    // Where the missing volume is now ("" when the user gives up), and where to save a project
    // that has no file yet ("": cancelled).
    virtual QString locateVolume(const QString& missing) = 0;
    virtual QString chooseProjectFile() = 0;
    virtual void showStatus(const QString& text, int milliseconds) = 0;
};

class ProjectController : public QObject {
    Q_OBJECT
  public:
    using Clock = std::function<std::chrono::steady_clock::time_point()>;

    explicit ProjectController(ProjectWorkspace& workspace, QObject* parent = nullptr);
    ~ProjectController() override;

    // The open project's manifest (empty: an untitled workspace on a dataset or the demo).
    const std::filesystem::path& manifest() const { return manifest_; }
    bool readOnly() const { return readOnly_; }
    // Whether the interpretation (not only the view) differs from the last load or save.
    bool modified() const;
    // What is on screen, as a project state.
    ProjectState capture() const;

    // How datasets held in an HDF5 store open: Automatic (the default) streams those too large
    // for memory; Streamed streams every store (penumbra --stream).
    void setStoreAccess(StoreAccess access) { storeAccess_ = access; }
    StoreAccess storeAccess() const { return storeAccess_; }

    // Opens a dataset folder or .pvol as an untitled workspace, after maybeSave().
    bool openDataset(const std::filesystem::path& path);
    bool openProject(const std::filesystem::path& manifest);
    // Offers the autosaved work of an untitled session that did not end cleanly.
    bool offerUntitledRecovery();
    // A new project at `manifest` for a session on a freshly imported volume: shown, then saved.
    bool startNewProject(std::unique_ptr<SurveySession> session,
                         const std::filesystem::path& manifest, const std::string& sourceSegy);
    bool saveAs(std::filesystem::path manifest);
    bool save();  // Save As when there is no project file yet, or it is read-only
    // Asks about unsaved changes; false when the user cancels. A change of the view alone is
    // saved without asking.
    bool maybeSave();
    // Gives up the project (releases the lock); call when the window closes.
    void close();

    // Autosave: tick() (from the window's timer, or a test) writes the recovery file once the
    // interval has passed since the last load, save or autosave, if anything changed.
    void setAutosaveInterval(std::chrono::milliseconds interval) { interval_ = interval; }
    std::chrono::milliseconds autosaveInterval() const { return interval_; }
    void setClock(Clock clock) { clock_ = std::move(clock); }
    void tick();
    bool autosaveNow();  // true when it wrote the recovery file

    static std::filesystem::path untitledRecoveryManifest();

  signals:
    // The manifest, read-only or modified state may have changed (title, Save action).
    void projectChanged();
    // A file the user opened or saved, for the recent-files menu.
    void fileUsed(const QString& path);

  private:
    bool openLoadedState(const LoadedProject& loaded, const std::filesystem::path& pathsFrom);
    void release();
    std::filesystem::path recoveryManifest() const;
    void restartAutosaveClock() { lastAutosave_ = clock_(); }
    // The recovery file the user kept for later: this process neither overwrites nor removes it.
    bool recoveryKept(const std::filesystem::path& manifest) const;
    void removeRecoveryUnlessKept(const std::filesystem::path& manifest);
    void keepRecovery(const std::filesystem::path& manifest);

    ProjectWorkspace& workspace_;
    std::filesystem::path manifest_;
    ProjectLock lock_;
    bool readOnly_ = false;
    StoreAccess storeAccess_ = StoreAccess::Automatic;
    ProjectState baseline_;
    std::chrono::milliseconds interval_{std::chrono::minutes(5)};
    Clock clock_ = [] { return std::chrono::steady_clock::now(); };
    std::chrono::steady_clock::time_point lastAutosave_;
    std::vector<std::filesystem::path> keptRecoveries_;
};

}  // namespace penumbra::ui
