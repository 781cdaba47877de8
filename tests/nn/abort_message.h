// Runs a function that should abort in a forked child and returns what it wrote to stderr, so a test
// can check the message of an always-on check (P2M_NN_CHECK, layout checks).
#pragma once

#include <doctest/doctest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <functional>
#include <string>

namespace p2m::nn::test {

// What f wrote to stderr if it aborted, "" if it returned.
inline std::string abort_message(const std::function<void()>& f) {
  int fds[2];
  REQUIRE(pipe(fds) == 0);
  pid_t pid = fork();
  if (pid == 0) {
    std::signal(SIGABRT, SIG_DFL);  // the test framework's crash handler must not run in the child
    dup2(fds[1], 2);
    close(fds[0]);
    f();
    _exit(0);
  }
  close(fds[1]);
  std::string out;
  char buf[512];
  for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) out.append(buf, static_cast<size_t>(n));
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFSIGNALED(status) && WTERMSIG(status) == SIGABRT ? out : std::string();
}

}  // namespace p2m::nn::test
