// Implements another interface than Greeter: the loader must refuse it where a Greeter is needed.
#include "Greeter.hpp"
#include "star/Plugin.hpp"

namespace startest {
class PluginOther final : public Other {};
}  // namespace startest

STAR_EXPORT_PLUGIN(startest::PluginOther, startest::Other)
