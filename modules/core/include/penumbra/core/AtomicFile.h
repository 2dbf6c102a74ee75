#pragma once

#include "penumbra/data/Export.h"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <span>
#include <string>

namespace penumbra {

// Writes a file so that a crash, a kill or a full disk at any moment leaves either the old file or
// the complete new one: the data goes to a temporary file in the same folder, is flushed with
// fsync, renamed over the target, and the folder itself is fsynced. Throws penumbra::Error naming
// the file and the problem (e.g. "No space left on device"); the old file is then untouched.
class PENUMBRA_DATA_EXPORT AtomicFileWriter {
  public:
    explicit AtomicFileWriter(std::filesystem::path target);
    ~AtomicFileWriter();  // removes the temporary file unless commit() succeeded
    AtomicFileWriter(const AtomicFileWriter&) = delete;
    AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

    void write(const void* data, std::size_t bytes);
    void write(std::string_view text) { write(text.data(), text.size()); }
    // Pre-sizes the file (posix_fallocate) so that a full disk is detected before any work.
    void reserve(std::size_t bytes);
    void commit();

    const std::filesystem::path& temporaryPath() const { return temporary_; }

  private:
    std::filesystem::path target_;
    std::filesystem::path temporary_;
    int fd_ = -1;
    bool committed_ = false;
};

// Convenience: atomically replaces `target` with `contents`.
PENUMBRA_DATA_EXPORT void writeFileAtomically(const std::filesystem::path& target,
                                              std::string_view contents);

// Reads a whole (small) file; throws penumbra::Error naming the file when it cannot, or when it
// holds more than `limit` bytes (checked before reading: a sparse 10 GB file costs nothing).
PENUMBRA_DATA_EXPORT std::string readTextFile(const std::filesystem::path& path,
                                              std::size_t limit = std::size_t(-1));

// A text document (a manifest, JSON): readTextFile with `limit`, and refused when it holds a
// NUL byte, which is damage (or padding), never text.
PENUMBRA_DATA_EXPORT std::string readTextDocument(const std::filesystem::path& path,
                                                  std::size_t limit);

// fsyncs a folder so that a rename inside it is durable.
PENUMBRA_DATA_EXPORT void syncDirectory(const std::filesystem::path& folder);

// For files that a library writes by name (images, SEG-Y): flushes `temporary` to disk, renames it
// over `target` and syncs the folder, so that `target` is the old file or the whole new one.
// Throws penumbra::Error naming the target; `temporary` is then removed.
PENUMBRA_DATA_EXPORT void replaceFileWith(const std::filesystem::path& temporary,
                                          const std::filesystem::path& target);

// A unique hidden name beside `target` for a file being written: .<name>.<tag>-<pid>-<random>.
PENUMBRA_DATA_EXPORT std::filesystem::path temporaryPathFor(const std::filesystem::path& target,
                                                            std::string_view tag);

// Removes the temporary files (tags "tmp" and "partial") that processes no longer running left
// in `folder`, e.g. after a kill mid-write. Best effort: errors are ignored.
PENUMBRA_DATA_EXPORT void removeStaleTemporaryFiles(const std::filesystem::path& folder);

}  // namespace penumbra
