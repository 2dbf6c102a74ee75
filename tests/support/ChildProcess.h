#pragma once

// Runs a test body in a forked child (where it may set resource limits that must not touch the
// test process) and returns the message of the penumbra::Error it threw, or "no error".
#include <sys/wait.h>
#include <unistd.h>

#include <functional>
#include <string>

#include "penumbra/core/Error.h"

namespace penumbra::test {

inline std::string errorInChild(const std::function<void()>& body) {
    int fds[2];
    if (::pipe(fds) != 0) return "pipe failed";
    const pid_t child = ::fork();
    if (child == 0) {
        ::close(fds[0]);
        std::string message = "no error";
        try {
            body();
        } catch (const Error& e) {
            message = e.what();
        } catch (const std::exception& e) {
            message = std::string("not a penumbra::Error: ") + e.what();
        }
        [[maybe_unused]] const auto written = ::write(fds[1], message.data(), message.size());
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string message;
    char buffer[512];
    for (ssize_t n; (n = ::read(fds[0], buffer, sizeof buffer)) > 0;) message.append(buffer, n);
    ::close(fds[0]);
    int status = 0;
    ::waitpid(child, &status, 0);
    return message;
}

}  // namespace penumbra::test
