#include <dlfcn.h>
#include <sys/stat.h>

#include <cstdlib>
#include <sstream>

#include "star/Plugin.hpp"

namespace star {

// One dlopen handle; closed when the last object made from it is gone.
class PluginLibrary {
 public:
  PluginLibrary(void* handle, std::string path, const StarPluginExport* exp)
      : handle_(handle), path_(std::move(path)), export_(exp) {}
  ~PluginLibrary() { dlclose(handle_); }
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  const std::string& path() const { return path_; }
  const StarPluginExport& descriptor() const { return *export_; }

 private:
  void* handle_;
  std::string path_;
  const StarPluginExport* export_;
};

PluginLoader::PluginLoader(std::vector<std::string> searchPath)
    : searchPath_(std::move(searchPath)) {}

std::vector<std::string> PluginLoader::searchPathFromEnvironment() {
  std::vector<std::string> dirs;
  const char* env = std::getenv("STAR_PLUGIN_PATH");
  if (!env) return dirs;
  std::stringstream ss(env);
  std::string dir;
  while (std::getline(ss, dir, ':'))
    if (!dir.empty()) dirs.push_back(dir);
  return dirs;
}

Expected<std::shared_ptr<PluginLibrary>> PluginLoader::open(const std::string& name) {
  for (auto it = open_.begin(); it != open_.end();) {
    if (auto lib = it->second.lock()) {
      if (it->first == name) return lib;
      ++it;
    } else {
      it = open_.erase(it);
    }
  }
  if (name.empty() || name.find('/') != std::string::npos)
    return Status::Failure("plugin name '" + name + "' is not a plain library name");
  const std::string file = "lib" + name + ".so";
  std::string searched;
  for (const std::string& dir : searchPath_) {
    const std::string path = dir + "/" + file;
    searched += (searched.empty() ? "" : ", ") + path;
    struct stat st {};
    if (stat(path.c_str(), &st) != 0) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle) {
      const char* err = dlerror();
      return Status::Failure("plugin '" + name + "': cannot load " + path + ": " +
                             (err ? err : "unknown dlopen error"));
    }
    dlerror();
    auto* exp = static_cast<const StarPluginExport*>(dlsym(handle, "star_plugin_export"));
    if (!exp) {
      dlclose(handle);
      return Status::Failure("plugin '" + name + "': " + path +
                             " has no symbol 'star_plugin_export' (not a STAR plugin; export "
                             "it with STAR_EXPORT_PLUGIN)");
    }
    if (exp->abiVersion != kPluginAbiVersion) {
      const uint32_t abi = exp->abiVersion;
      dlclose(handle);
      return Status::Failure("plugin '" + name + "': " + path + " was built for plugin ABI " +
                             std::to_string(abi) + ", this runtime has ABI " +
                             std::to_string(kPluginAbiVersion) + "; rebuild the plugin");
    }
    auto lib = std::make_shared<PluginLibrary>(handle, path, exp);
    open_.emplace_back(name, lib);
    return lib;
  }
  return Status::Failure("plugin '" + name + "': " + file + " not found on STAR_PLUGIN_PATH (" +
                         (searched.empty() ? std::string("STAR_PLUGIN_PATH is empty; source "
                                                         "env-star.sh")
                                           : "searched " + searched) +
                         ")");
}

Expected<std::shared_ptr<void>> PluginLoader::createRaw(const std::string& name,
                                                        const std::string& interfaceName) {
  auto lib = open(name);
  if (!lib) return lib.status();
  const StarPluginExport& d = lib.value()->descriptor();
  if (interfaceName != d.interfaceName)
    return Status::Failure("plugin '" + name + "': " + lib.value()->path() + " implements '" +
                           d.interfaceName + "', but '" + interfaceName + "' is needed here");
  void* object = d.create();
  if (!object) return Status::Failure("plugin '" + name + "': its factory returned no object");
  // The deleter owns the library: it stays mapped while the object lives.
  std::shared_ptr<PluginLibrary> keep = lib.value();
  return std::shared_ptr<void>(object, [keep](void* p) { keep->descriptor().destroy(p); });
}

}  // namespace star
