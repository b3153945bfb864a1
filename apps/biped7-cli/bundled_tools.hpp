#pragma once
// The scripts and assets that `plot` and `animate` ship in tools/ (tools/plot, tools/animate):
// found in the source tree when run from a build, else in the install (share/biped7/tools),
// the same rule as the bundled URDF.
#include <string>
#include <vector>

namespace biped7::cli {

/// Absolute path of `relative` (e.g. "plot/plot_gait.py") under the source tree's tools/ or,
/// failing that, the installed share/biped7/tools/. Throws biped7::Error naming both places.
std::string bundled_tool(const std::string& relative);

/// The whole content of a bundled file. Throws biped7::Error when it cannot be read.
std::string read_bundled_tool(const std::string& relative);

/// Runs `script` with the first Python 3 that has `module` (the interpreter in $BIPED7_PYTHON
/// if set, else `python3` on the PATH, then /usr/bin/python3: Debian's python3-matplotlib is
/// only seen by the system interpreter), passing `arguments`. The script's protocol: exit 0
/// done, 3 invalid input with the one-line message as the last line of its standard error,
/// 5 a module is missing (try the next interpreter). Throws biped7::Error (exit 3) for invalid
/// input and for a missing interpreter or module, saying how to install it.
void run_python_tool(const std::string& script, const std::vector<std::string>& arguments,
                     const std::string& module, const std::string& debian_package);

}  // namespace biped7::cli
