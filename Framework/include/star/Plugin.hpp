#pragma once
// Plugins are shared libraries exporting one C symbol, `star_plugin_export`, that describes
// them: the ABI version they were built for, the interface they implement and a factory.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "star/Status.hpp"

namespace star {

// Bumped whenever a change to Framework/ or Interfaces/ breaks binary compatibility, and the
// package version with it (0.N.0 for ABI N); CHANGELOG.md says what each version changed.
inline constexpr uint32_t kPluginAbiVersion = 13;

extern "C" {
struct StarPluginExport {
  uint32_t abiVersion;
  const char* interfaceName;  // e.g. "star::ArmKinematicsInterface"
  const char* className;
  void* (*create)();  // returns a pointer to the interface type, as void*
  void (*destroy)(void*);
};
}

class PluginLibrary;

class PluginLoader {
 public:
  // Directories to search, in order; by default STAR_PLUGIN_PATH (':'-separated).
  explicit PluginLoader(std::vector<std::string> searchPath);
  static std::vector<std::string> searchPathFromEnvironment();
  const std::vector<std::string>& searchPath() const { return searchPath_; }

  // Loads lib<name>.so and makes one object of interface `interfaceName`. The object keeps
  // its library loaded. The returned pointer is to the interface type I (see create<I>).
  Expected<std::shared_ptr<void>> createRaw(const std::string& name,
                                            const std::string& interfaceName);

  template <class I>
  Expected<std::shared_ptr<I>> create(const std::string& name) {
    auto raw = createRaw(name, I::kInterfaceName);
    if (!raw) return raw.status();
    return std::shared_ptr<I>(raw.value(), static_cast<I*>(raw.value().get()));
  }

 private:
  Expected<std::shared_ptr<PluginLibrary>> open(const std::string& name);
  std::vector<std::string> searchPath_;
  std::vector<std::pair<std::string, std::weak_ptr<PluginLibrary>>> open_;
};

}  // namespace star

// Exports Class as a plugin implementing Interface (which names itself in kInterfaceName).
// `extern "C"` without braces gives the const object external linkage.
#define STAR_EXPORT_PLUGIN_ABI(Class, Interface, Abi)                 \
  extern "C" const ::star::StarPluginExport star_plugin_export;       \
  const ::star::StarPluginExport star_plugin_export = {               \
      Abi, Interface::kInterfaceName, #Class,                         \
      []() -> void* { return static_cast<Interface*>(new Class()); }, \
      [](void* p) { delete static_cast<Interface*>(p); }};
#define STAR_EXPORT_PLUGIN(Class, Interface) \
  STAR_EXPORT_PLUGIN_ABI(Class, Interface, ::star::kPluginAbiVersion)
