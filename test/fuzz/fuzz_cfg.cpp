// Fuzz target: a component cfg file (XML) and a --set override, as a user could write them.
// The parser and configure() must turn anything into a configured component or an error that
// says where; never a crash, a hang or a leak.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "ConfigComponent.hpp"
#include "FuzzInput.hpp"
#include "star/Component.hpp"

namespace {

// "fuzz.xml:N" with N > 0, or the --set override.
bool saysWhere(const std::string& reason) {
  for (size_t at = reason.find("fuzz.xml:"); at != std::string::npos;
       at = reason.find("fuzz.xml:", at + 1)) {
    const char next = at + 9 < reason.size() ? reason[at + 9] : '\0';
    if (next >= '1' && next <= '9') return true;
  }
  return reason.find("--set") != std::string::npos;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The first line may be a --set override; the rest is the cfg.
  const size_t eol = text.find('\n');
  const std::string set = eol == std::string::npos ? "" : text.substr(0, eol);
  const std::string xml = eol == std::string::npos ? text : text.substr(eol + 1);

  std::vector<star::Override> overrides;
  if (auto o = star::parseOverride(set))
    overrides.push_back(o.value());
  else if (o.message().empty())
    starfuzz::contractBroken("fuzz_cfg", "an override error without a message");
  if (auto s = star::Semantics::parse(set); !s && s.message().empty())
    starfuzz::contractBroken("fuzz_cfg", "a semantics error without a message");

  auto cfg = star::parseComponentConfigText(xml, "fuzz.xml");
  if (!cfg) {
    if (!saysWhere(cfg.message())) {
      std::fprintf(stderr, "%s\n", cfg.message().c_str());
      starfuzz::contractBroken("fuzz_cfg", "a cfg error that does not say where");
    }
    return 0;
  }
  star::SimulatedClock clock;
  // No plugin directory: a functionality or transport named in the input is not found, cleanly.
  star::Runtime runtime(clock, star::PluginLoader({}));
  startest::ConfigComponent c;
  const star::Status s = c.configure(cfg.value(), overrides, runtime);
  if (s) {
    if (c.state() != star::State::Configured)
      starfuzz::contractBroken("fuzz_cfg",
                               "configure() succeeded but the component is not Configured");
  } else if (!saysWhere(s.message())) {
    // docs/testing.md: every refusal names the file and line, or the --set it came from.
    std::fprintf(stderr, "%s\n", s.message().c_str());
    starfuzz::contractBroken("fuzz_cfg",
                             "a configure error that names neither file:line nor --set");
  }
  c.cleanup();
  return 0;
}
