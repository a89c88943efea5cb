#include "star/PluginSetup.hpp"

#include <exception>

#include "Configurator.hpp"

namespace star {

Status setUpPlugin(Functionality& f, const std::vector<PropertyEntry>& properties,
                   FunctionalityContext context, const std::string& owner, const Source& namedAt) {
  if (Status s = applyProperties(f.properties(), properties, owner); !s) return s;
  if (Status s = detail::checkRequired(f.properties(), owner, namedAt); !s) return s;
  Status s = Status::Ok();
  try {
    s = f.start(std::move(context));
  } catch (const std::exception& e) {
    s = Status::Failure(std::string("threw: ") + e.what());
  }
  if (s) return s;
  // A plugin that fails without a reason is a plugin bug; the message must still say something.
  return Status::Failure(owner + ": setup failed: " +
                         (s.reason().empty() ? "(the plugin gave no reason)" : s.reason()));
}

}  // namespace star
