#pragma once

#include "penumbra/data/Export.h"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

namespace penumbra {

// Who holds a project's lock, as the holder wrote it into the lock file.
struct PENUMBRA_DATA_EXPORT LockOwner {
    std::string host;
    std::string user;
    int64_t pid = 0;
    int64_t processStart = 0;  // clock ticks since boot, for the record
    std::string since;         // ISO 8601, UTC
    // The lock file is there but no process holds the lock: its holder ended (or died) without
    // removing it. The next acquire() takes it.
    bool stale = false;
    std::string describe() const;  // "user@host (process 1234) since ..."
};

// Reads the lock of a project; none when there is no lock file.
PENUMBRA_DATA_EXPORT std::optional<LockOwner> readProjectLock(
    const std::filesystem::path& manifest);

// Holds a project's lock while alive. The lock is the operating system's: an open-file-description
// lock (fcntl F_OFD_SETLK) on <folder>/.<name>.penumbra.lock, into which the holder writes who it
// is. The OS releases it when the holder exits, is killed, or becomes a zombie, so there is no
// stale lock to break and no race in taking one over. Locks of one process are shared: a second
// acquire() of a project this process holds succeeds and keeps the lock until both are released.
// The lock file is removed with the last release.
class PENUMBRA_DATA_EXPORT ProjectLock {
  public:
    ProjectLock() = default;
    ~ProjectLock() = default;
    ProjectLock(ProjectLock&& other) noexcept = default;
    ProjectLock& operator=(ProjectLock&& other) noexcept = default;
    ProjectLock(const ProjectLock&) = delete;
    ProjectLock& operator=(const ProjectLock&) = delete;

    // Takes the lock, or returns the owner of the process that holds it. Throws penumbra::Error
    // when the lock file cannot be created or locked (a read-only folder, a file system without
    // locks).
    static std::optional<LockOwner> acquire(const std::filesystem::path& manifest,
                                            ProjectLock& lock);

    bool held() const { return handle_ != nullptr; }
    void release() { handle_.reset(); }

    struct Handle;  // the open, locked file; shared by the locks of one process on one project

  private:
    std::shared_ptr<Handle> handle_;
};

// This process as a lock owner.
PENUMBRA_DATA_EXPORT LockOwner currentProcessOwner();

}  // namespace penumbra
