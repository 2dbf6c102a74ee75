#include "penumbra/project/ProjectLock.h"

#include <fcntl.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <ctime>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include <nlohmann/json.hpp>

#include "penumbra/core/Error.h"
#include "penumbra/core/FileChecks.h"
#include "penumbra/project/Project.h"

namespace penumbra {
namespace fs = std::filesystem;

struct ProjectLock::Handle {
    fs::path path;
    int fd = -1;
    ~Handle() {
        // Remove the file while still holding the lock, and only if it is still ours; a process
        // that opened it meanwhile sees it unlinked after locking and opens afresh.
        struct stat held {
        }, named{};
        if (::fstat(fd, &held) == 0 && ::stat(path.c_str(), &named) == 0 &&
            held.st_ino == named.st_ino && held.st_dev == named.st_dev)
            ::unlink(path.c_str());
        ::close(fd);  // releases the lock
    }
};

namespace {

std::string userName() {
    if (const passwd* pw = ::getpwuid(::geteuid())) return pw->pw_name;
    return std::to_string(::geteuid());
}

// Field 22 of /proc/<pid>/stat: the process's start time in clock ticks after boot; 0 if unknown.
int64_t processStartTime(int64_t pid) {
    std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
    std::string stat;
    if (!std::getline(in, stat)) return 0;
    const auto close = stat.rfind(')');  // the command name may hold spaces and parentheses
    if (close == std::string::npos) return 0;
    std::istringstream fields(stat.substr(close + 2));
    std::string field;
    for (int i = 3; i <= 22 && fields >> field; ++i)
        if (i == 22) return std::atoll(field.c_str());
    return 0;
}

std::string encode(const LockOwner& o) {
    return nlohmann::json{{"host", o.host},
                          {"user", o.user},
                          {"pid", o.pid},
                          {"process_start", o.processStart},
                          {"since", o.since}}
               .dump(2) +
           "\n";
}

std::optional<LockOwner> decode(const std::string& text) {
    try {
        const auto j = nlohmann::json::parse(text);
        LockOwner o;
        o.host = j.at("host").get<std::string>();
        o.user = j.value("user", std::string());
        if (!j.at("pid").is_number_integer()) return std::nullopt;
        o.pid = j.at("pid").get<int64_t>();
        if (j.contains("process_start") && j["process_start"].is_number_integer())
            o.processStart = j["process_start"].get<int64_t>();
        o.since = j.value("since", std::string());
        return o;
    } catch (...) {
        return std::nullopt;
    }
}

std::string readAll(int fd) {
    std::string text;
    char buffer[4096];
    for (off_t at = 0;;) {
        const ssize_t n = ::pread(fd, buffer, sizeof buffer, at);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0 || text.size() > 65536) break;
        text.append(buffer, static_cast<std::size_t>(n));
        at += n;
    }
    return text;
}

// Who the lock file says holds it. A holder that has locked but not yet written its name (or a
// damaged file) is still a holder: only the OS lock decides.
LockOwner ownerIn(int fd) {
    if (auto owner = decode(readAll(fd))) return *owner;
    LockOwner unknown;
    unknown.host = "another process";
    return unknown;
}

struct flock wholeFile(short type) {
    struct flock lock {};
    lock.l_type = type;
    lock.l_whence = SEEK_SET;
    lock.l_start = 0;
    lock.l_len = 0;  // to the end, whatever it grows to
    lock.l_pid = 0;  // must be 0 for open-file-description locks
    return lock;
}

// The locks this process holds, by lock-file path: a second acquire() shares the first's.
std::mutex registryMutex;
std::map<fs::path, std::weak_ptr<ProjectLock::Handle>>& registry() {
    static std::map<fs::path, std::weak_ptr<ProjectLock::Handle>> locks;
    return locks;
}

}  // namespace

std::string LockOwner::describe() const {
    return (user.empty() ? std::string() : user + "@") + host + " (process " + std::to_string(pid) +
           ")" + (since.empty() ? std::string() : " since " + since);
}

LockOwner currentProcessOwner() {
    LockOwner o;
    o.host = hostName();
    o.user = userName();
    o.pid = ::getpid();
    o.processStart = processStartTime(o.pid);
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    gmtime_r(&now, &utc);
    char text[32];
    std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%SZ", &utc);
    o.since = text;
    return o;
}

std::optional<LockOwner> readProjectLock(const fs::path& manifest) {
    const fs::path path = lockPath(manifest);
    if (notARegularFile(path)) return std::nullopt;
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) return std::nullopt;  // removed meanwhile
    LockOwner owner = ownerIn(fd);
    struct flock probe = wholeFile(F_WRLCK);
    // F_OFD_GETLK reports a conflicting lock of any open file description, this process's too.
    owner.stale = ::fcntl(fd, F_OFD_GETLK, &probe) == 0 && probe.l_type == F_UNLCK;
    ::close(fd);
    return owner;
}

std::optional<LockOwner> ProjectLock::acquire(const fs::path& manifest, ProjectLock& lock) {
    lock.release();
    const fs::path path = lockPath(manifest);
    std::lock_guard<std::mutex> guard(registryMutex);
    if (auto shared = registry()[path].lock()) {
        lock.handle_ = std::move(shared);
        return std::nullopt;
    }
    const std::string content = encode(currentProcessOwner());
    for (int attempt = 0; attempt < 16; ++attempt) {
        const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
        if (fd < 0)
            throw Error(path.string(),
                        std::string("cannot create the lock file: ") + std::strerror(errno));
        struct flock request = wholeFile(F_WRLCK);
        if (::fcntl(fd, F_OFD_SETLK, &request) != 0) {
            const int error = errno;
            if (error == EAGAIN || error == EACCES) {
                LockOwner owner = ownerIn(fd);
                ::close(fd);
                return owner;
            }
            ::close(fd);
            throw Error(path.string(), std::string("cannot lock: ") + std::strerror(error));
        }
        // Locked, but the file may have been unlinked by a holder releasing it just before: then
        // this lock guards nothing, and the path must be opened again.
        struct stat held {
        }, named{};
        if (::fstat(fd, &held) != 0 || ::stat(path.c_str(), &named) != 0 ||
            held.st_ino != named.st_ino || held.st_dev != named.st_dev) {
            ::close(fd);
            continue;
        }
        auto handle = std::make_shared<Handle>();
        handle->path = path;
        handle->fd = fd;
        if (::ftruncate(fd, 0) != 0 ||
            ::pwrite(fd, content.data(), content.size(), 0) != static_cast<ssize_t>(content.size()))
            throw Error(path.string(),
                        std::string("cannot write the lock file: ") + std::strerror(errno));
        registry()[path] = handle;
        lock.handle_ = std::move(handle);
        return std::nullopt;
    }
    throw Error(path.string(), "cannot take the lock: the lock file keeps being replaced");
}

}  // namespace penumbra
