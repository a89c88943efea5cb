#pragma once
// ROS 2's node graph for a deployment's participant. ROS 2 nodes do not learn each other's names
// from DDS discovery: every rmw layer publishes rmw_dds_common/msg/ParticipantEntitiesInfo on
// the topic ros_discovery_info (reliable, transient-local, keep-last 1), the participant's GUID
// with its nodes and the GUIDs of each node's readers and writers; `ros2 node list` and
// `ros2 topic info -v` read it. Here one node, named after the deployment, owns every reader and
// writer of the participant, and the sample is sent again whenever one comes or goes.
#include <dds/dds.h>

#include <map>
#include <mutex>
#include <string>

#include "DdsMessages.hpp"
#include "star/Status.hpp"

namespace star::dds_transport {

inline constexpr const char* kDiscoveryInfoTopic = "ros_discovery_info";

// A ROS 2 node name from any text (a deployment's name): letters, digits and '_' only, not
// starting with a digit; what else there is becomes '_', and empty text "star".
std::string rosNodeName(const std::string& text);

class NodeGraph {
 public:
  NodeGraph() = default;
  NodeGraph(const NodeGraph&) = delete;
  NodeGraph& operator=(const NodeGraph&) = delete;
  ~NodeGraph();

  // The writer on `participant` (which must outlive this), and the first sample (no endpoints).
  Status open(dds_entity_t participant, const std::string& node);
  // A reader or writer of the node, by entity; sends the graph again.
  void add(dds_entity_t entity, bool isReader);
  // One that goes (unknown ones are ignored); sends the graph again.
  void remove(dds_entity_t entity);

 private:
  void publish();  // under mutex_

  std::mutex mutex_;
  dds_entity_t topic_ = 0, writer_ = 0;
  ParticipantNodes graph_;
  std::map<dds_entity_t, dds_guid_t> readers_, writers_;
  Outgoing out_;
};

}  // namespace star::dds_transport
