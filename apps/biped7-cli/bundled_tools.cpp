#include "bundled_tools.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "biped7/core/error.hpp"

extern char** environ;

namespace biped7::cli {
namespace {

constexpr int tool_invalid_input = 3;
constexpr int tool_missing_module = 5;

struct ToolRun {
  bool started = false;  ///< false: the interpreter could not be executed (not found)
  int status = 0;        ///< exit status, or 128 + signal
  std::string errors;    ///< its standard error
};

// posix_spawnp rather than system(): no shell, so paths with spaces or quotes pass unharmed.
ToolRun run(const std::vector<std::string>& command) {
  ToolRun result;
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  std::vector<char*> argv;
  for (const std::string& a : command) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int spawn_error = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (spawn_error != 0) {
    close(pipe_fds[0]);
    return result;
  }
  char buffer[4096];
  for (;;) {
    const ssize_t n = read(pipe_fds[0], buffer, sizeof buffer);
    if (n > 0) result.errors.append(buffer, static_cast<std::size_t>(n));
    else if (n == 0 || errno != EINTR) break;
  }
  close(pipe_fds[0]);
  int wait_status = 0;
  while (waitpid(pid, &wait_status, 0) < 0 && errno == EINTR) {
  }
  result.started = true;
  result.status = WIFEXITED(wait_status) ? WEXITSTATUS(wait_status) : 128 + WTERMSIG(wait_status);
  // Exit 127 from the child is posix_spawnp's "could not exec" on systems that report it late.
  if (result.status == 127 && result.errors.empty()) result.started = false;
  return result;
}

std::string last_line(const std::string& text, std::string& before) {
  std::string t = text;
  while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
  const std::size_t cut = t.rfind('\n');
  before = cut == std::string::npos ? "" : t.substr(0, cut + 1);
  return cut == std::string::npos ? t : t.substr(cut + 1);
}

}  // namespace

std::string bundled_tool(const std::string& relative) {
  const std::string source = std::string(BIPED7_SOURCE_TOOLS) + "/" + relative;
  if (std::ifstream(source).good()) return source;
  const std::string installed = std::string(BIPED7_INSTALLED_TOOLS) + "/" + relative;
  if (std::ifstream(installed).good()) return installed;
  throw Error("tools", relative,
              "bundled tool " + relative + " is missing: looked in " + BIPED7_SOURCE_TOOLS +
                  " and " + BIPED7_INSTALLED_TOOLS + " (reinstall biped7)");
}

std::string read_bundled_tool(const std::string& relative) {
  const std::string path = bundled_tool(relative);
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw Error("tools", path, "bundled tool " + path + ": cannot read it");
  return text.str();
}

void run_python_tool(const std::string& script, const std::vector<std::string>& arguments,
                     const std::string& module, const std::string& debian_package) {
  std::vector<std::string> interpreters;
  if (const char* chosen = std::getenv("BIPED7_PYTHON"); chosen && *chosen)
    interpreters.emplace_back(chosen);
  else
    interpreters = {"python3", "/usr/bin/python3"};

  std::string tried_without_module, not_found;
  for (const std::string& python : interpreters) {
    std::vector<std::string> command{python, script};
    command.insert(command.end(), arguments.begin(), arguments.end());
    const ToolRun r = run(command);
    if (!r.started) {
      not_found += (not_found.empty() ? "" : ", ") + python;
      continue;
    }
    if (r.status == tool_missing_module) {
      tried_without_module += (tried_without_module.empty() ? "" : ", ") + python;
      continue;
    }
    std::string before;
    const std::string message = last_line(r.errors, before);
    if (r.status == 0) {
      std::fputs(r.errors.c_str(), stderr);  // warnings, if any
      return;
    }
    std::fputs(before.c_str(), stderr);
    if (r.status == tool_invalid_input) throw Error("input", "", message);
    throw std::runtime_error(script + " failed with status " + std::to_string(r.status) + ": " +
                             message);
  }
  const std::string install = "install Debian's " + debian_package + " (apt-get install " +
                              debian_package + ") or pip install " + module +
                              ", or set BIPED7_PYTHON to a Python 3 that has it";
  if (tried_without_module.empty())
    throw Error("python3", not_found,
                "python3 = not found (tried " + not_found + "): this subcommand needs Python 3 "
                "with " + module + ": " + install);
  throw Error(module, "missing",
              module + " = not installed for " + tried_without_module +
                  ": this subcommand needs it: " + install);
}

}  // namespace biped7::cli
