#include "star/Topic.hpp"

#include <algorithm>
#include <cstdlib>

namespace star {

Expected<Semantics> Semantics::parse(const std::string& text) {
  if (text == "latest") return Semantics::latest();
  const std::string prefix = "queue(";
  if (text.rfind(prefix, 0) == 0 && text.size() > prefix.size() + 1 && text.back() == ')') {
    const std::string n = text.substr(prefix.size(), text.size() - prefix.size() - 1);
    char* end = nullptr;
    const long depth = std::strtol(n.c_str(), &end, 10);
    if (!n.empty() && end == n.c_str() + n.size() && depth >= 1 && depth <= 100000)
      return Semantics::queue(static_cast<size_t>(depth));
  }
  return Status::Failure("semantics must be 'latest' or 'queue(N)' with 1 <= N <= 100000, got '" +
                         text + "'");
}

Expected<Initial> parseInitial(const std::string& text) {
  if (text == "none") return Initial::None;
  if (text == "last") return Initial::Last;
  return Status::Failure("initial must be 'none' or 'last', got '" + text + "'");
}

Status InProcessTransport::connect(PortBase& port) {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = std::find_if(topics_.begin(), topics_.end(),
                         [&](const auto& e) { return e.first == port.topic(); });
  if (it == topics_.end()) {
    topics_.push_back({port.topic(), TopicEntry{port.type(), port.typeName(), {}}});
    it = topics_.end() - 1;
  }
  TopicEntry& entry = it->second;
  if (!entry.ports.empty() && entry.type != port.type()) {
    return Status::Failure("topic '" + port.topic() + "': port '" + port.path() + "' carries " +
                           port.typeName() + " but port '" + entry.ports.front()->path() +
                           "' carries " + entry.typeName +
                           "; the ports of one topic carry one type (a message header names its "
                           "type in errors by specialising star::TopicTypeName<T>)");
  }
  entry.type = port.type();
  entry.typeName = port.typeName();
  for (PortBase* other : entry.ports) {
    if (other->direction() == port.direction()) continue;
    PortBase& pub = port.direction() == PortBase::Direction::Publisher ? port : *other;
    PortBase& sub = port.direction() == PortBase::Direction::Publisher ? *other : port;
    pub.linkSubscriber(sub, true);
  }
  entry.ports.push_back(&port);
  return Status::Ok();
}

void InProcessTransport::disconnect(PortBase& port) {
  std::lock_guard<std::mutex> lock(mutex_);
  for (auto& [topic, entry] : topics_) {
    auto self = std::find(entry.ports.begin(), entry.ports.end(), &port);
    if (self == entry.ports.end()) continue;
    entry.ports.erase(self);
    for (PortBase* other : entry.ports) {
      if (other->direction() == port.direction()) continue;
      if (port.direction() == PortBase::Direction::Publisher)
        port.linkSubscriber(*other, false);
      else
        other->linkSubscriber(port, false);
    }
  }
}

}  // namespace star
