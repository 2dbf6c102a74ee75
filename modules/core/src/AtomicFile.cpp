#include "penumbra/core/AtomicFile.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "penumbra/core/Error.h"

namespace penumbra {
namespace {

std::string errnoText() {
    return std::strerror(errno);
}

std::filesystem::path uniqueTemporaryFor(const std::filesystem::path& target) {
    std::random_device entropy;
    std::ostringstream name;
    name << "." << target.filename().string() << ".tmp-" << ::getpid() << "-" << std::hex
         << entropy();
    return target.parent_path() / name.str();
}

}  // namespace

AtomicFileWriter::AtomicFileWriter(std::filesystem::path target) : target_(std::move(target)) {
    if (target_.parent_path().empty()) target_ = std::filesystem::path(".") / target_;
    temporary_ = uniqueTemporaryFor(target_);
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

void writeFileAtomically(const std::filesystem::path& target, std::string_view contents) {
    AtomicFileWriter writer(target);
    writer.write(contents);
    writer.commit();
}

std::string readTextFile(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::error_code ec;
        if (!std::filesystem::exists(path, ec)) throw Error(path.string(), "file not found");
        throw Error(path.string(), "cannot open file for reading");
    }
    std::ostringstream contents;
    contents << in.rdbuf();
    if (in.bad()) throw Error(path.string(), "read error");
    return contents.str();
}

void syncDirectory(const std::filesystem::path& folder) {
    const int fd =
        ::open(folder.empty() ? "." : folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return;  // best effort: the rename itself already happened
    ::fsync(fd);
    ::close(fd);
}

}  // namespace penumbra
