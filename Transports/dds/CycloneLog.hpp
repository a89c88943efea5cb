#pragma once
// Cyclone DDS's own log lines (its warnings and errors, which it would print to stderr in its own
// format) in the transport's logger, so that they are in the deployment's output with the rest.
// One of them is a peer's sample that Cyclone could not deserialize (malformed, or of another
// type under the name of ours): Cyclone drops it before any reader sees it and gives no other
// hook, so that line is reworded to say what arrived where.
#include <dds/dds.h>

#include <optional>
#include <string>
#include <string_view>

#include "star/Logging.hpp"

namespace star::dds_transport {

// Cyclone's line for a dropped sample ("data(application, vendor 1.15): <writer guid> #<seq>:
// deserialization <topic>/<type> failed (<why>)") as "<topic>: dropped a sample from <writer>
// ...: its bytes are no <type> ..."; nullopt for any other line.
std::optional<std::string> describeDroppedSample(std::string_view cycloneLine);

// The name of an RTPS vendor id as Cyclone prints it ("1.15": eProsima Fast DDS), or "".
std::string_view vendorName(std::string_view id);

// Routes Cyclone's log into `logger` while it lives (Cyclone's sink is one per process: the
// last one made wins, and the default, stderr, comes back when it goes).
class CycloneLog {
 public:
  explicit CycloneLog(Logger logger);
  ~CycloneLog();
  CycloneLog(const CycloneLog&) = delete;
  CycloneLog& operator=(const CycloneLog&) = delete;

 private:
  static void write(void* self, const dds_log_data_t* data);
  Logger logger_;
};

}  // namespace star::dds_transport
