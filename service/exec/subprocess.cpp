#include "service/exec/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>

extern char** environ;

namespace soilcal::service {
namespace {
using Clock = std::chrono::steady_clock;
using Deadline = std::chrono::time_point<Clock, std::chrono::duration<double>>;

CommandOutput not_started(std::string why) {
  CommandOutput out;
  out.status = 127;
  out.err = std::move(why);
  return out;
}

/// A started child: its pid and the read ends of its stdout and stderr pipes.
struct Child {
  pid_t pid = -1;
  int out_fd = -1, err_fd = -1;
};

/// posix_spawn, not fork: this process has threads, and the child only dup2s and execs.
/// Returns the child, or the reason it could not be started.
std::optional<Child> spawn(const std::vector<std::string>& argv, std::string& why) {
  int out_pipe[2], err_pipe[2];
  if (pipe2(out_pipe, O_CLOEXEC) != 0) {
    why = std::string("pipe: ") + std::strerror(errno);
    return std::nullopt;
  }
  if (pipe2(err_pipe, O_CLOEXEC) != 0) {
    why = std::string("pipe: ") + std::strerror(errno);
    close(out_pipe[0]);
    close(out_pipe[1]);
    return std::nullopt;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&actions, err_pipe[1], 2);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  Child child;
  const int rc = posix_spawnp(&child.pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    close(err_pipe[0]);
    why = argv[0] + ": " + std::strerror(rc);
    return std::nullopt;
  }
  child.out_fd = out_pipe[0];
  child.err_fd = err_pipe[0];
  return child;
}

/// Reads both pipes until they close or the deadline passes (then false). Closes the pipes.
bool drain(const Child& child, Deadline deadline, CommandOutput& out) {
  pollfd fds[2] = {{child.out_fd, POLLIN, 0}, {child.err_fd, POLLIN, 0}};
  int open_fds = 2;
  bool in_time = true;
  char buf[4096];
  while (open_fds > 0) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
    if (left <= 0) {
      in_time = false;
      break;
    }
    const int n = ::poll(fds, 2, static_cast<int>(std::min<long long>(left, 1000)));
    if (n < 0 && errno != EINTR) break;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t got = read(fds[i].fd, buf, sizeof buf);
      if (got > 0) {
        (i == 0 ? out.out : out.err).append(buf, static_cast<std::size_t>(got));
      } else if (got == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  return in_time;
}

}  // namespace

CommandOutput run_command(const std::vector<std::string>& argv, double timeout_s) {
  if (argv.empty()) return not_started("empty command");
  std::string why;
  const auto child = spawn(argv, why);
  if (!child) return not_started(why);
  CommandOutput out;
  const Deadline deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  const bool in_time = drain(*child, deadline, out);
  if (!in_time) kill(child->pid, SIGKILL);
  int status = 0;
  while (waitpid(child->pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!in_time) {
    out.status = 124;
    out.err += argv[0] + ": timed out after " + std::to_string(timeout_s) + " s";
  } else {
    out.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  return out;
}

}  // namespace soilcal::service
