#include "penumbra/core/AtomicFile.h"

#include <sys/stat.h>

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <random>
#include <sstream>
#include <vector>

#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"

namespace penumbra {
namespace {

std::string errnoText() {
    return std::strerror(errno);
}

// The PID in ".<name>.<tag>-<pid>-<random>" for the tags temporaryPathFor() writes, or 0.
int64_t temporaryFileOwner(const std::string& name) {
    if (name.size() < 2 || name[0] != '.') return 0;
    for (const char* tag : {".tmp-", ".partial-"}) {
        const auto at = name.rfind(tag);
        if (at == std::string::npos || at == 0) continue;
        const std::string rest = name.substr(at + std::strlen(tag));
        const auto dash = rest.find('-');
        if (dash == std::string::npos || dash == 0 || dash > 10) continue;
        if (rest.find_first_not_of("0123456789") != dash) continue;
        return std::stoll(rest.substr(0, dash));
    }
    return 0;
}

}  // namespace

std::filesystem::path temporaryPathFor(const std::filesystem::path& target, std::string_view tag) {
    std::random_device entropy;
    std::ostringstream name;
    name << "." << target.filename().string() << "." << tag << "-" << ::getpid() << "-" << std::hex
         << entropy();
    return (target.parent_path().empty() ? std::filesystem::path(".") : target.parent_path()) /
           name.str();
}

void removeStaleTemporaryFiles(const std::filesystem::path& folder) {
    std::vector<std::filesystem::path> stale;
    std::error_code ec;
    for (std::filesystem::directory_iterator it(folder, ec), end; !ec && it != end;
         it.increment(ec)) {
        const int64_t pid = temporaryFileOwner(it->path().filename().string());
        if (pid > 0 && !processRunning(pid)) stale.push_back(it->path());
    }
    for (const auto& file : stale) {
        std::error_code ignored;
        std::filesystem::remove(file, ignored);
    }
}

AtomicFileWriter::AtomicFileWriter(std::filesystem::path target) : target_(std::move(target)) {
    temporary_ = temporaryPathFor(target_, "tmp");
    fd_ = ::open(temporary_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
    if (fd_ < 0) throw Error(target_.string(), "cannot create file: " + errnoText());
}

AtomicFileWriter::~AtomicFileWriter() {
    if (fd_ >= 0) ::close(fd_);
    if (!committed_) {
        std::error_code ignored;
        std::filesystem::remove(temporary_, ignored);
    }
}

void AtomicFileWriter::write(const void* data, std::size_t bytes) {
    const char* cursor = static_cast<const char*>(data);
    while (bytes > 0) {
        const ssize_t written = ::write(fd_, cursor, bytes);
        if (written < 0) {
            if (errno == EINTR) continue;
            throw Error(target_.string(), "cannot write: " + errnoText());
        }
        cursor += written;
        bytes -= static_cast<std::size_t>(written);
    }
}

void AtomicFileWriter::reserve(std::size_t bytes) {
    if (bytes == 0) return;
    const int rc = ::posix_fallocate(fd_, 0, static_cast<off_t>(bytes));
    // Some file systems do not support fallocate; the writes then report a full disk instead.
    if (rc != 0 && rc != EOPNOTSUPP && rc != EINVAL)
        throw Error(target_.string(), "cannot reserve space: " + std::string(std::strerror(rc)));
}

void AtomicFileWriter::commit() {
    if (::fsync(fd_) != 0) throw Error(target_.string(), "cannot flush to disk: " + errnoText());
    if (::close(fd_) != 0) {
        fd_ = -1;
        throw Error(target_.string(), "cannot close: " + errnoText());
    }
    fd_ = -1;
    if (::rename(temporary_.c_str(), target_.c_str()) != 0)
        throw Error(target_.string(), "cannot replace file: " + errnoText());
    committed_ = true;
    syncDirectory(target_.parent_path());
}

void replaceFileWith(const std::filesystem::path& temporary, const std::filesystem::path& target) {
    auto fail = [&](const std::string& problem) {
        std::error_code ignored;
        std::filesystem::remove(temporary, ignored);
        throw Error(target.string(), problem);
    };
    const int fd = ::open(temporary.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) fail("cannot reopen the new file: " + errnoText());
    const bool synced = ::fsync(fd) == 0;
    const std::string syncError = synced ? std::string() : errnoText();
    ::close(fd);
    if (!synced) fail("cannot flush to disk: " + syncError);
    if (::rename(temporary.c_str(), target.c_str()) != 0)
        fail("cannot replace file: " + errnoText());
    syncDirectory(target.parent_path());
}

void writeFileAtomically(const std::filesystem::path& target, std::string_view contents) {
    AtomicFileWriter writer(target);
    writer.write(contents);
    writer.commit();
}

std::string readTextFile(const std::filesystem::path& path, std::size_t limit) {
    // Never blocks: a FIFO or a folder is refused before anything is read.
    const int fd = openRegularFileForReading(path);
    struct stat st {};
    if (::fstat(fd, &st) == 0 && static_cast<uintmax_t>(st.st_size) > limit) {
        ::close(fd);
        throw Error(path.string(), "is " + std::to_string(st.st_size) + " bytes, larger than the " +
                                       std::to_string(limit) + " bytes allowed for it");
    }
    std::string contents;
    char buffer[65536];
    for (;;) {
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const std::string problem = "read error: " + errnoText();
            ::close(fd);
            throw Error(path.string(), problem);
        }
        if (n == 0) break;
        if (contents.size() + static_cast<std::size_t>(n) > limit) {  // grew while being read
            ::close(fd);
            throw Error(path.string(), "grew past the " + std::to_string(limit) +
                                           " bytes allowed for it while being read");
        }
        contents.append(buffer, static_cast<std::size_t>(n));
    }
    ::close(fd);
    return contents;
}

std::string readTextDocument(const std::filesystem::path& path, std::size_t limit) {
    std::string text = readTextFile(path, limit);
    if (text.find('\0') != std::string::npos)
        throw Error(path.string(), "holds NUL bytes: not a text file (damaged?)");
    return text;
}

void syncDirectory(const std::filesystem::path& folder) {
    const int fd =
        ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // best effort: the rename itself already happened
    ::fsync(fd);
    ::close(fd);
}

}  // namespace penumbra
