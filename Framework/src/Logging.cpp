#include "star/Logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>

namespace star {

namespace {
// spdlog's registry is the library's own process-wide state; STAR keeps no other.
std::shared_ptr<spdlog::sinks::sink> sharedSink() {
  static auto sink = [] {
    auto s = std::make_shared<spdlog::sinks::stderr_color_sink_mt>();
    s->set_pattern("[%H:%M:%S.%e] [%^%l%$] [%n] %v");
    return s;
  }();
  return sink;
}
}  // namespace

Logger makeLogger(const std::string& name) {
  auto logger = std::make_shared<spdlog::logger>(name, sharedSink());
  logger->set_level(spdlog::get_level());
  return logger;
}

void setLogLevel(const std::string& level) { spdlog::set_level(spdlog::level::from_str(level)); }

}  // namespace star
