// Built for a future ABI: the loader must refuse it.
#include "Greeter.hpp"
#include "star/Plugin.hpp"

namespace startest {
class FutureGreeter final : public Greeter {
 public:
  std::string greet(const std::string& who) const override { return who; }
};
}  // namespace startest

STAR_EXPORT_PLUGIN_ABI(startest::FutureGreeter, startest::Greeter, 999)
