#pragma once
// Logging through spdlog: one shared sink on stderr (stdout stays for results), one logger per
// component or activity, so that each line names who wrote it.
#include <spdlog/spdlog.h>

#include <memory>
#include <string>

namespace star {

using Logger = std::shared_ptr<spdlog::logger>;

// A logger whose lines carry `name` (e.g. "ArmDriver.JointControlActivity").
Logger makeLogger(const std::string& name);

// Sets the level of the STAR loggers made from now on
// ("trace", "debug", "info", "warn", "error", "off").
void setLogLevel(const std::string& level);

}  // namespace star
