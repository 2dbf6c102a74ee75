#pragma once

#include "penumbra/data/Export.h"

#include <filesystem>
#include <functional>

namespace penumbra {

// Builds a folder beside its final place and swaps it in whole, so that a crash, a kill or a full
// disk at any moment leaves at `target` either the old folder or the complete new one, never a
// mix. The files go into a hidden sibling (.<name>.staging-<host>-<pid>-<random>); commit() syncs
// it and exchanges it with the target in one rename (renameat2 RENAME_EXCHANGE, or
// RENAME_NOREPLACE when there is no target yet), then removes the old folder. On file systems
// without renameat2 flags it renames the old folder aside first; cleanUpStagedFolders() puts it
// back if a kill fell between the two renames.
class PENUMBRA_DATA_EXPORT StagedFolder {
  public:
    // The steps of commit(), reported to an optional observer (the kill test stops at each).
    enum class Step { Synced, Swapped, OldRemoved };
    using Observer = std::function<void(Step)>;

    // Creates the staging folder (and the target's parent). Throws penumbra::Error naming the
    // target when it cannot.
    explicit StagedFolder(std::filesystem::path target);
    ~StagedFolder();  // removes the staging folder unless commit() succeeded
    StagedFolder(const StagedFolder&) = delete;
    StagedFolder& operator=(const StagedFolder&) = delete;

    // Where the new folder's files are written until commit().
    const std::filesystem::path& path() const { return staging_; }
    const std::filesystem::path& target() const { return target_; }

    void commit(const Observer& observer = {});

  private:
    std::filesystem::path target_;
    std::filesystem::path staging_;
    bool committed_ = false;
};

// Removes what interrupted writes left beside `target`: staging and replaced folders of processes
// of this host that no longer run. A replaced folder whose target is missing is the old folder of
// a fallback swap killed half-way, and is renamed back instead. Best effort: errors (read-only
// media) are ignored.
PENUMBRA_DATA_EXPORT void cleanUpStagedFolders(const std::filesystem::path& target);

}  // namespace penumbra
