#include "sift/coupling/lammps/lammps_process.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <thread>
#include <chrono>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace sift::coupling::lammps {

namespace {

}  // namespace

std::optional<std::string> find_on_path(const std::string& name) {
  if (name.find('/') != std::string::npos)
    return ::access(name.c_str(), X_OK) == 0 ? std::optional<std::string>(name) : std::nullopt;
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string f = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(f.c_str(), X_OK) == 0 && !std::filesystem::is_directory(f)) return f;
  }
  return std::nullopt;
}

namespace {

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

}  // namespace

std::optional<std::string> find_lmp() {
  if (const char* e = std::getenv("SIFT_LMP"); e && *e) return find_on_path(e);
  return find_on_path("lmp");
}

std::vector<std::string> lmp_command(const std::string& lmp, int ranks, const std::string& deck,
                                     const std::string& log) {
  std::vector<std::string> argv;
  if (ranks > 1) {
    const char* launcher = std::getenv("SIFT_LAMMPS_LAUNCHER");
    if (launcher && *launcher) argv = words(launcher);
    else if (std::getenv("SLURM_JOB_ID")) argv = {"srun"};
    else argv = {"mpirun"};
    argv.push_back("-n");
    argv.push_back(std::to_string(ranks));
  }
  // The screen output goes to the caller's file (every rank's errors, not only rank 0's log).
  argv.insert(argv.end(), {lmp, "-in", deck, "-log", log, "-nocite"});
  return argv;
}

std::string version_from_log(const std::string& log) {
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("LAMMPS (", 0) == 0) return line;
  return "";
}

std::string error_from_log(const std::string& log) {
  std::ifstream in(log);
  std::deque<std::string> tail;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("ERROR", 0) == 0) {
      std::string next;
      std::getline(in, next);
      return next.empty() ? line : line + " (" + next + ")";
    }
    tail.push_back(line);
    if (tail.size() > 3) tail.pop_front();
  }
  std::string out;
  for (const auto& l : tail) out += (out.empty() ? "" : " / ") + l;
  return out.empty() ? "(no LAMMPS log)" : out;
}

std::string launcher_refusal(const std::string& output) {
  std::ifstream in(output);
  for (std::string line; std::getline(in, line);) {
    if (line.find("mpirun has detected an attempt to run as root") != std::string::npos)
      return "mpirun (OpenMPI) refuses to run as root: set OMPI_ALLOW_RUN_AS_ROOT=1 and "
             "OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 in the environment, or run sift as another user";
    // More ranks than Open MPI counts slots (cores) on this machine.
    if (line.find("There are not enough slots available") != std::string::npos)
      return "mpirun (OpenMPI) has fewer slots (cores) than --ranks asks for: fewer --ranks, or "
             "SIFT_LAMMPS_LAUNCHER=\"mpirun --oversubscribe\" to run more ranks than cores; then "
             "continue with --resume";
  }
  return {};
}

int run_process(const std::vector<std::string>& argv, const std::string& dir,
                const std::string& output, const std::atomic<int>* stop) {
  const auto exe = find_on_path(argv.at(0));
  if (!exe) throw std::runtime_error("cannot find " + argv[0] + " on PATH");
  // The child works in `dir`: restart and dump names in the deck are relative to it.
  const std::string cd_script = "cd \"$0\" && exec \"$@\"";
  std::vector<std::string> full = {"/bin/sh", "-c", cd_script, dir, *exe};
  full.insert(full.end(), argv.begin() + 1, argv.end());
  std::vector<char*> args;
  for (auto& a : full) args.push_back(a.data());
  args.push_back(nullptr);
  // Forked by hand (posix_spawn cannot do the second point): the child gets its own process
  // group, so that a stop is sent to LAMMPS and its launcher alike and never to sift; and it is
  // sent SIGTERM when sift dies (PR_SET_PDEATHSIG, kept across exec): a sift killed outright
  // left lmp running and writing into the work folder. Only async-signal-safe calls after fork
  // (sift has OpenMP threads).
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("cannot fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(127);  // sift died before the line above
    const int in = ::open("/dev/null", O_RDONLY);
    const int out = ::open(output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || out < 0 || ::dup2(in, STDIN_FILENO) < 0 || ::dup2(out, STDOUT_FILENO) < 0 ||
        ::dup2(out, STDERR_FILENO) < 0)
      ::_exit(126);
    ::execve("/bin/sh", args.data(), environ);
    ::_exit(127);
  }
  ::setpgid(pid, pid);  // also here, so that a stop before the child ran reaches its group
  // Polled, not blocking: a stop request (SIGINT/SIGTERM to sift) is passed on to the child.
  // SIGTERM first, SIGKILL if it is still there 20 s later.
  int status = 0;
  int waited_after_stop = -1;  // polls since the SIGTERM
  for (;;) {
    const pid_t r = ::waitpid(pid, &status, WNOHANG);
    if (r == pid) break;
    if (r < 0 && errno != EINTR)
      throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    if (stop && *stop && waited_after_stop < 0) {
      ::kill(-pid, SIGTERM);
      waited_after_stop = 0;
    } else if (waited_after_stop >= 0 && ++waited_after_stop == 1000) {
      ::kill(-pid, SIGKILL);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return 255;
}

}  // namespace sift::coupling::lammps
