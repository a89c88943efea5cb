#pragma once
// The check of a ROS master URI before roscpp sees it: roscpp's init ends the process with
// ROS_BREAK (SIGTRAP) on a URI it cannot split into host and port, or when none is set, so a
// typo in a property or in ROS_MASTER_URI would otherwise kill a deployment without a word.
#include <cctype>
#include <string>

#include "star/Status.hpp"

namespace star::ros_master {

// Ok when `uri` is http://HOST:PORT (PORT 1..65535, an optional trailing '/'); otherwise what
// is wrong, for a message that names the property or variable it came from.
inline Status checkMasterUri(const std::string& uri) {
  const std::string scheme = "http://";
  if (uri.empty()) return Status::Failure("it is empty");
  if (uri.compare(0, scheme.size(), scheme) != 0)
    return Status::Failure("'" + uri + "' does not start with http:// (expected http://HOST:PORT)");
  std::string rest = uri.substr(scheme.size());
  if (!rest.empty() && rest.back() == '/') rest.pop_back();
  const size_t colon = rest.find(':');
  if (colon == std::string::npos)
    return Status::Failure(
        "'" + uri + "' has no port (expected http://HOST:PORT, e.g. http://localhost:11311)");
  const std::string host = rest.substr(0, colon), port = rest.substr(colon + 1);
  if (host.empty()) return Status::Failure("'" + uri + "' has no host name");
  for (unsigned char c : host)
    if (!(std::isalnum(c) || c == '.' || c == '-' || c == '_'))
      return Status::Failure("'" + uri +
                             "': the host name holds a character that is not allowed there");
  if (port.empty() || port.size() > 5)
    return Status::Failure("'" + uri + "': the port must be 1..65535");
  long value = 0;
  for (unsigned char c : port) {
    if (!std::isdigit(c))
      return Status::Failure("'" + uri + "': the port must be a number 1..65535");
    value = value * 10 + (c - '0');
  }
  if (value < 1 || value > 65535)
    return Status::Failure("'" + uri + "': the port must be 1..65535");
  return Status::Ok();
}

}  // namespace star::ros_master
