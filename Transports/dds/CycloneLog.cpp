#include "CycloneLog.hpp"

#include <regex>

namespace star::dds_transport {

std::string_view vendorName(std::string_view id) {
  // The RTPS vendor ids of the implementations a ROS 2 machine runs (the OMG's list).
  if (id == "1.1") return "RTI Connext DDS";
  if (id == "1.15") return "eProsima Fast DDS";
  if (id == "1.16") return "Eclipse Cyclone DDS";
  if (id == "1.2") return "OpenSplice DDS";
  return "";
}

std::optional<std::string> describeDroppedSample(std::string_view cycloneLine) {
  static const std::regex kDropped(
      R"(data\(application, vendor ([0-9.]+)\): (\S+) #(\d+): deserialization (\S*)/([^/\s]+) )"
      R"(failed \((.*)\)\s*)");
  std::match_results<std::string_view::const_iterator> m;
  if (!std::regex_match(cycloneLine.begin(), cycloneLine.end(), m, kDropped)) return std::nullopt;
  const std::string vendor = m[1].str();
  const std::string_view name = vendorName(vendor);
  const std::string topic = m[4].length() > 0 ? m[4].str() : "a topic";
  return topic + ": dropped a sample from writer " + m[2].str() + " (vendor " + vendor +
         (name.empty() ? "" : ", " + std::string(name)) + "): its bytes are no " + m[5].str() +
         " (sample #" + m[3].str() + ", " + m[6].str() + "); nothing was delivered";
}

CycloneLog::CycloneLog(Logger logger) : logger_(std::move(logger)) {
  dds_set_log_sink(&CycloneLog::write, this);
}

// Synchronous: once it returns, no Cyclone thread is in write().
CycloneLog::~CycloneLog() { dds_set_log_sink(nullptr, nullptr); }

void CycloneLog::write(void* self, const dds_log_data_t* data) {
  const Logger& log = static_cast<CycloneLog*>(self)->logger_;
  std::string_view line(data->message, data->size);
  while (!line.empty() && (line.back() == '\n' || line.back() == '\r')) line.remove_suffix(1);
  if (line.empty()) return;
  if (auto dropped = describeDroppedSample(line)) {
    log->warn("{}", *dropped);
  } else if (data->priority & (DDS_LC_FATAL | DDS_LC_ERROR)) {
    log->error("cyclone: {}", line);
  } else if (data->priority & DDS_LC_WARNING) {
    log->warn("cyclone: {}", line);
  } else {
    log->info("cyclone: {}", line);
  }
}

}  // namespace star::dds_transport
