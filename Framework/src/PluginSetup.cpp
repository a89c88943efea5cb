#include "star/PluginSetup.hpp"

#include <exception>

#include "config/Configurator.hpp"

namespace star::detail {

Status setUp(Functionality& f, const std::vector<PropertyEntry>& properties,
             FunctionalityContext context, const std::string& owner, const Source& namedAt) {
  if (Status s = applyProperties(f.properties(), properties, owner); !s) return s;
  if (Status s = checkRequired(f.properties(), owner, namedAt); !s) return s;
  Status s = Status::Ok();
  try {
    s = f.configure(std::move(context));
  } catch (const std::exception& e) {
    s = Status::Failure(std::string("threw: ") + e.what());
  }
  if (s) return s;
  // A plugin that fails without a reason is a plugin bug; the message must still say something.
  return Status::Failure(owner + ": configureHook failed: " +
                         (s.message().empty() ? "(the plugin gave no reason)" : s.message()));
}

Status setUpPlugin(Functionality& f, const std::string& plugin, const PluginSettings& settings,
                   FunctionalityContext context) {
  std::string file = settings.cfgFile;
  if (file.empty())
    if (auto shipped = findConfigFile("plugins/" + plugin + ".xml")) file = shipped.value();
  std::vector<PropertyEntry> properties;
  if (!file.empty()) {
    auto cfg = parseFunctionalityConfig(file);
    if (!cfg) return cfg.status();
    properties = cfg->properties;
  }
  properties.insert(properties.end(), settings.properties.begin(), settings.properties.end());
  return setUp(f, properties, std::move(context), "plugin " + plugin, Source{file, 0});
}

}  // namespace star::detail
