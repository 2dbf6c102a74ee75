#pragma once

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
class AtomicFileWriter {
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
void writeFileAtomically(const std::filesystem::path& target, std::string_view contents);

// Reads a whole (small) file; throws penumbra::Error naming the file when it cannot.
std::string readTextFile(const std::filesystem::path& path);

// fsyncs a folder so that a rename inside it is durable.
void syncDirectory(const std::filesystem::path& folder);

}  // namespace penumbra
