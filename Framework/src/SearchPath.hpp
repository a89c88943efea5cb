#pragma once
// The folders a file is looked for in: the ':'-separated lists of STAR_PLUGIN_PATH and
// STAR_CFG_PATH, and the paths printed for them.
#include <string>
#include <vector>

namespace star::detail {

// The folders of environment variable `variable`, in order; empty entries are skipped.
std::vector<std::string> searchPathFromEnvironment(const char* variable);

// `dir`/`name` with one slash between them, also when `dir` ends with one.
std::string joinPath(const std::string& dir, const std::string& name);

}  // namespace star::detail
