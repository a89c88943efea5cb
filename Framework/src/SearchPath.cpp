#include "SearchPath.hpp"

#include <cstdlib>
#include <sstream>

namespace star::detail {

std::vector<std::string> searchPathFromEnvironment(const char* variable) {
  std::vector<std::string> dirs;
  const char* value = std::getenv(variable);
  if (!value) return dirs;
  std::stringstream ss(value);
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty()) dirs.push_back(dir);
  return dirs;
}

std::string joinPath(const std::string& dir, const std::string& name) {
  if (dir.empty()) return name;
  return dir.back() == '/' ? dir + name : dir + "/" + name;
}

}  // namespace star::detail
