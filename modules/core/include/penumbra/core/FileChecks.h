#pragma once

#include "penumbra/data/Export.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace penumbra {

// What is wrong with `path` as an input file, or nothing when it is a regular file: "file not
// found", "is a folder, not a file", "is a FIFO (named pipe), not a regular file", ... Uses stat
// only, so it never blocks: open() on a FIFO waits for a writer, forever if none comes.
PENUMBRA_DATA_EXPORT std::optional<std::string> notARegularFile(const std::filesystem::path& path);

// Throws penumbra::Error("<path>: <problem>") unless `path` is a regular file.
PENUMBRA_DATA_EXPORT void requireRegularFile(const std::filesystem::path& path);

// Opens a regular file read-only without ever blocking (O_NONBLOCK, then fstat: a FIFO swapped in
// after a check is refused too). Returns the descriptor; throws penumbra::Error naming the file.
PENUMBRA_DATA_EXPORT int openRegularFileForReading(const std::filesystem::path& path);

// True while a process with this PID runs on this machine. A zombie (exited, not yet reaped) has
// released everything it held and counts as gone.
PENUMBRA_DATA_EXPORT bool processRunning(int64_t pid);

// This machine's host name, as lock files and temporary names record it.
PENUMBRA_DATA_EXPORT std::string hostName();

}  // namespace penumbra
