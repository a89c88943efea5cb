#include "NodeGraph.hpp"

#include <cctype>

namespace star::dds_transport {

std::string rosNodeName(const std::string& text) {
  std::string name = text;
  for (char& c : name)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_') c = '_';
  if (name.empty()) return "star";
  if (std::isdigit(static_cast<unsigned char>(name[0]))) name.insert(0, "_");
  return name;
}

NodeGraph::~NodeGraph() {
  // The topic with its writer: the participant may stay (other graphs are not ours to end).
  if (writer_ > 0) dds_delete(writer_);
  if (topic_ > 0) dds_delete(topic_);
}

Status NodeGraph::open(dds_entity_t participant, const std::string& node) {
  std::lock_guard<std::mutex> lock(mutex_);
  topic_ = dds_create_topic(participant, &rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc,
                            kDiscoveryInfoTopic, nullptr, nullptr);
  if (topic_ < 0)
    return Status::Failure(std::string(kDiscoveryInfoTopic) +
                           ": creating the topic: " + dds_strretcode(topic_));
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
  writer_ = dds_create_writer(participant, topic_, q, nullptr);
  dds_delete_qos(q);
  if (writer_ < 0)
    return Status::Failure(std::string(kDiscoveryInfoTopic) +
                           ": creating the writer: " + dds_strretcode(writer_));
  dds_get_guid(participant, &graph_.participant);
  graph_.node_name = rosNodeName(node);
  publish();
  return Status::Ok();
}

void NodeGraph::add(dds_entity_t entity, bool isReader) {
  std::lock_guard<std::mutex> lock(mutex_);
  dds_guid_t guid{};
  if (writer_ <= 0 || dds_get_guid(entity, &guid) < 0) return;
  (isReader ? readers_ : writers_)[entity] = guid;
  publish();
}

void NodeGraph::remove(dds_entity_t entity) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (readers_.erase(entity) + writers_.erase(entity) > 0 && writer_ > 0) publish();
}

void NodeGraph::publish() {
  graph_.readers.clear(), graph_.writers.clear();
  for (const auto& [e, guid] : readers_) graph_.readers.push_back(guid);
  for (const auto& [e, guid] : writers_) graph_.writers.push_back(guid);
  ParticipantEntitiesInfoDds m{};
  toDds(graph_, out_, m);
  dds_write(writer_, &m);
}

}  // namespace star::dds_transport
