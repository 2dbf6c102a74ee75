#include "penumbra/core/FileChecks.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>

#include "penumbra/core/Error.h"

namespace penumbra {
namespace {

std::string kindProblem(mode_t mode) {
    if (S_ISDIR(mode)) return "is a folder, not a file";
    if (S_ISFIFO(mode)) return "is a FIFO (named pipe), not a regular file";
    if (S_ISSOCK(mode)) return "is a socket, not a regular file";
    if (S_ISCHR(mode) || S_ISBLK(mode)) return "is a device, not a regular file";
    return "is not a regular file";
}

}  // namespace

std::optional<std::string> notARegularFile(const std::filesystem::path& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (errno == ENOENT || errno == ENOTDIR) return std::string("file not found");
        return std::string("cannot read: ") + std::strerror(errno);
    }
    if (S_ISREG(st.st_mode)) return std::nullopt;
    return kindProblem(st.st_mode);
}

void requireRegularFile(const std::filesystem::path& path) {
    if (const auto problem = notARegularFile(path)) throw Error(path.string(), *problem);
}

int openRegularFileForReading(const std::filesystem::path& path) {
    requireRegularFile(path);
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) {
        if (errno == ENOENT) throw Error(path.string(), "file not found");
        throw Error(path.string(), std::string("cannot open: ") + std::strerror(errno));
    }
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        const std::string problem =
            ::fstat(fd, &st) != 0 ? std::string("cannot stat") : kindProblem(st.st_mode);
        ::close(fd);
        throw Error(path.string(), problem);
    }
    // Regular files ignore O_NONBLOCK for reads; clear it anyway so that nothing is surprised.
    ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) & ~O_NONBLOCK);
    return fd;
}

bool processRunning(int64_t pid) {
    if (pid <= 0 || pid > INT32_MAX) return false;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) return false;
    // Field 3 of /proc/<pid>/stat is the state; Z (zombie) and X (dead) hold nothing any more.
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat;
    if (!std::getline(in, stat)) return true;  // no /proc: trust kill()
    const auto close = stat.rfind(')');        // the command name may hold spaces and parentheses
    if (close == std::string::npos || close + 2 >= stat.size()) return true;
    const char state = stat[close + 2];
    return state != 'Z' && state != 'X';
}

std::string hostName() {
    char name[256] = {};
    if (::gethostname(name, sizeof name - 1) != 0 || !name[0]) return "unknown-host";
    return name;
}

}  // namespace penumbra
