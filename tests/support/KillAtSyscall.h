#pragma once

// Kill tests at chosen points, with no timing involved: the work runs in a child process traced
// with ptrace, which is killed (SIGKILL, so no clean-up runs) on entering its n-th system call.
// Every open, write, fsync, rename and unlink is a system call, so sweeping n over the count of
// one whole run kills the work at each of its file-system steps. The count is taken on the
// thread that runs the work; threads it starts run untraced.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/ptrace.h>
#include <sys/wait.h>
#include <unistd.h>

#include <functional>

namespace penumbra::test {

struct TracedRun {
    long syscalls = 0;    // system calls entered (up to the kill)
    bool killed = false;  // SIGKILLed at the requested call
    bool traced = true;   // false when ptrace was refused (then nothing ran)
};

// Runs `work` in a traced child and kills it on entering system call `killAt` (1-based; 0: never,
// the whole run is counted).
inline TracedRun runKilledAtSyscall(const std::function<void()>& work, long killAt) {
    TracedRun run;
    const pid_t child = ::fork();
    if (child == 0) {
        if (::ptrace(PTRACE_TRACEME, 0, nullptr, nullptr) != 0) ::_exit(99);
        ::raise(SIGSTOP);
        work();
        ::_exit(0);
    }
    int status = 0;
    ::waitpid(child, &status, 0);
    if (WIFEXITED(status)) {  // PTRACE_TRACEME refused
        run.traced = false;
        return run;
    }
    ::ptrace(PTRACE_SETOPTIONS, child, nullptr,
             reinterpret_cast<void*>(PTRACE_O_TRACESYSGOOD | PTRACE_O_EXITKILL));
    bool entering = true;
    int pending = 0;  // a signal to pass on to the child
    for (;;) {
        ::ptrace(PTRACE_SYSCALL, child, nullptr, reinterpret_cast<void*>(long(pending)));
        pending = 0;
        if (::waitpid(child, &status, 0) < 0 || WIFEXITED(status) || WIFSIGNALED(status)) break;
        if (!WIFSTOPPED(status)) continue;
        if (WSTOPSIG(status) == (SIGTRAP | 0x80)) {  // a system-call stop: entry, exit, entry...
            if (entering && ++run.syscalls == killAt) {
                ::kill(child, SIGKILL);
                ::waitpid(child, &status, 0);
                run.killed = true;
                break;
            }
            entering = !entering;
        } else {
            pending = WSTOPSIG(status);
        }
    }
    return run;
}

}  // namespace penumbra::test
