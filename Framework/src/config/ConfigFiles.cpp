// Finding the files a cfg names: the working directory, STAR_CFG_PATH, the folders around.
#include <sys/stat.h>

#include <filesystem>

#include "SearchPath.hpp"
#include "star/Config.hpp"
#include "star/XmlFile.hpp"

namespace star {

std::vector<std::string> foldersAround(const std::string& file) {
  const std::string dir = file.substr(0, file.find_last_of('/') + 1);
  return {dir.empty() ? "." : dir, dir + ".."};
}

Expected<std::string> findConfigFile(const std::string& name,
                                     const std::vector<std::string>& extraDirs) {
  // Only a regular file counts: a folder of the same name is not a cfg file.
  auto isFile = [](const std::string& p) {
    struct stat st {};
    return stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
  };
  struct stat st {};
  if (!name.empty() && name[0] == '/') {
    if (isFile(name)) return name;
    if (stat(name.c_str(), &st) == 0)
      return Status::Failure("'" + name + "' is not a file (" + fileTypeName(st.st_mode) +
                             ", not a regular file)");
    return Status::Failure("file '" + name + "' does not exist");
  }
  // The working directory first, as a shell would, then STAR_CFG_PATH, then the folders
  // around the file that names this one.
  if (isFile(name)) return name;
  std::error_code noCwd;
  const std::filesystem::path cwd = std::filesystem::current_path(noCwd);
  std::string searched =
      noCwd ? name + " (in the working directory)" : detail::joinPath(cwd.string(), name);
  const std::vector<std::string> cfgPath = detail::searchPathFromEnvironment("STAR_CFG_PATH");
  std::vector<std::string> dirs = cfgPath;
  dirs.insert(dirs.end(), extraDirs.begin(), extraDirs.end());
  for (const std::string& d : dirs) {
    const std::string p = detail::joinPath(d, name);
    searched += ", " + p;
    if (isFile(p)) return p;
  }
  return Status::Failure("file '" + name + "' not found (searched " + searched +
                         (cfgPath.empty() ? "; STAR_CFG_PATH is empty: source env-star.sh" : "") +
                         ")");
}

}  // namespace star
