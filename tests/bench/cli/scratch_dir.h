// Test helper of the CLI tests: a scratch folder per test case and process
// (CTest may run cases in parallel) that runs a program with stdout and
// stderr captured into files inside it.
#pragma once

#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

extern char** environ;

namespace famc::test {

struct RunResult {
  int exit_status = -1;  // the program's exit status; -1 if it did not exit normally
  std::string out;       // its stdout
  std::string err;       // its stderr
};

class ScratchDir {
 public:
  // `prefix` names the folder under the system temp folder.
  explicit ScratchDir(const std::string& prefix) {
    dir_ = std::filesystem::temp_directory_path() /
           (prefix + "_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  // Writes `text` to <dir>/<name>; returns its path.
  std::string Write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return Path(name);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  static std::string Slurp(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Runs `'program' args` through the shell (args are shell text: quote paths).
  RunResult Exec(const std::string& program, const std::string& args) const {
    const std::string cmd =
        "'" + program + "' " + args + " > '" + Path("stdout.txt") + "' 2> '" + Path("stderr.txt") + "'";
    const int raw = std::system(cmd.c_str());
    RunResult r;
    r.exit_status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = Slurp(Path("stdout.txt"));
    r.err = Slurp(Path("stderr.txt"));
    return r;
  }
  // Starts `program args...` without waiting (no shell), stdout to /dev/null,
  // stderr to <dir>/<stderr_name>; returns its pid, -1 if it could not start.
  pid_t Spawn(const std::string& program, const std::vector<std::string>& args, const std::string& stderr_name) const {
    const std::string err_path = Path(stderr_name);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> words{program};
    words.insert(words.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& w : words) argv.push_back(w.data());
    argv.push_back(nullptr);
    pid_t pid = -1;
    if (posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ) != 0) pid = -1;
    posix_spawn_file_actions_destroy(&actions);
    return pid;
  }

 private:
  static inline int counter_ = 0;
  std::filesystem::path dir_;
};

}  // namespace famc::test
