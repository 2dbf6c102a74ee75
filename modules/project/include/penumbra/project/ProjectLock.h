#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace penumbra {

// Who holds a project's lock file.
struct LockOwner {
    std::string host;
    std::string user;
    int64_t pid = 0;
    int64_t processStart =
        0;              // the process's start time (clock ticks since boot), against PID reuse
    std::string since;  // ISO 8601, UTC
    // The holder is gone: same host, and no such process (or a different one under that PID).
    bool stale = false;
    std::string describe() const;  // "user@host (process 1234) since ..."
};

// Reads the lock file of a project; none when it is not locked.
std::optional<LockOwner> readProjectLock(const std::filesystem::path& manifest);

// Holds a project's lock file (<folder>/.<name>.penumbra.lock) while alive. Taking it is atomic
// (the file is written aside and hard-linked into place), a stale lock from a dead process is
// taken over, and the file is removed on destruction.
class ProjectLock {
  public:
    ProjectLock() = default;
    ~ProjectLock();
    ProjectLock(ProjectLock&& other) noexcept;
    ProjectLock& operator=(ProjectLock&& other) noexcept;
    ProjectLock(const ProjectLock&) = delete;
    ProjectLock& operator=(const ProjectLock&) = delete;

    // Takes the lock, or returns the live owner that holds it. Throws penumbra::Error when the
    // folder is not writable.
    static std::optional<LockOwner> acquire(const std::filesystem::path& manifest,
                                            ProjectLock& lock);

    bool held() const { return !path_.empty(); }
    void release();

  private:
    std::filesystem::path path_;
};

// This process as a lock owner.
LockOwner currentProcessOwner();

}  // namespace penumbra
