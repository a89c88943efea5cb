// A second DDS implementation on the arm's topics: a Fast DDS participant (the default of ROS 2
// Humble and Jazzy) whose types fastddsgen generated from the ROS 2 message definitions in
// test/dds/ros2_msgs and Transports/dds/star_msgs (through msg_to_idl.py), not from the
// transport's IDL. It listens to rt/joint_states and rt/arm_status, may publish one goal on
// rt/goal_pose, may jog (star_msgs/msg/JogCommand on rt/jog_command, joint 1 at 0.2 rad/s, 50
// times a second for JOG seconds, then silence), may read ROS 2's node graph
// (rmw_dds_common/msg/ParticipantEntitiesInfo on ros_discovery_info), and prints what it saw as
// one JSON line.
//   dds_fastdds_peer SECONDS [--goal x y z qx qy qz qw] [--frame F] [--malformed] [--wrong-type]
//                    [--jog JOG] [--graph]
// On loopback only (UDPv4 on 127.0.0.1, the Cyclone participants' unicast discovery ports as
// initial peers), for the tests' network namespace.
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "MalformedPosePubSubTypes.h"
#include "geometry_msgs/msg/PoseStampedPubSubTypes.h"
#include "rmw_dds_common/msg/ParticipantEntitiesInfoPubSubTypes.h"
#include "sensor_msgs/msg/JointStatePubSubTypes.h"
#include "star_msgs/msg/ArmStatusPubSubTypes.h"
#include "star_msgs/msg/JogCommandPubSubTypes.h"

using namespace eprosima::fastdds::dds;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;

namespace {

struct Seen {
  std::mutex mutex;
  nlohmann::json joint_states = nlohmann::json::array();  // first and last only
  int joint_state_count = 0;
  nlohmann::json arm_status = nlohmann::json::array();
  std::vector<std::string> joint_state_writers;  // the GUIDs the joint states came from
  nlohmann::json graph;                          // the last ros_discovery_info sample
};

template <class Bytes>
std::string hex(const Bytes& bytes, size_t n) {
  static const char* kDigits = "0123456789abcdef";
  std::string out;
  for (size_t i = 0; i < n; ++i)
    out += {kDigits[uint8_t(bytes[i]) >> 4], kDigits[uint8_t(bytes[i]) & 15]};
  return out;
}

std::string hex(const rmw_dds_common::msg::Gid& g) { return hex(g.data(), g.data().size()); }

// Takes every valid sample of a reader and hands it to `use`, under the mutex of what is seen.
template <class Msg>
class Listener : public DataReaderListener {
 public:
  using Use = std::function<void(const Msg&, const SampleInfo&)>;
  Listener(Seen& seen, Use use) : seen_(seen), use_(std::move(use)) {}
  void on_data_available(DataReader* reader) override {
    Msg m;
    SampleInfo info;
    while (reader->take_next_sample(&m, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      std::lock_guard<std::mutex> lock(seen_.mutex);
      use_(m, info);
    }
  }

 private:
  Seen& seen_;
  Use use_;
};

void sawJointState(Seen& seen, const sensor_msgs::msg::JointState& m, const SampleInfo& info) {
  nlohmann::json j = {{"stamp", m.header().stamp().sec() + m.header().stamp().nanosec() * 1e-9},
                      {"name", m.name()},
                      {"position", m.position()},
                      {"velocity", m.velocity()}};
  // A handle is the writer's GUID in Fast DDS.
  const std::string writer = hex(info.publication_handle.value, 16);
  auto& writers = seen.joint_state_writers;
  if (std::find(writers.begin(), writers.end(), writer) == writers.end()) writers.push_back(writer);
  if (seen.joint_states.size() == 2) seen.joint_states.erase(1);
  seen.joint_states.push_back(j);
  ++seen.joint_state_count;
}

void sawGraph(Seen& seen, const rmw_dds_common::msg::ParticipantEntitiesInfo& m) {
  nlohmann::json nodes = nlohmann::json::array();
  for (const auto& n : m.node_entities_info_seq()) {
    nlohmann::json readers = nlohmann::json::array(), writers = nlohmann::json::array();
    for (const auto& g : n.reader_gid_seq()) readers.push_back(hex(g));
    for (const auto& g : n.writer_gid_seq()) writers.push_back(hex(g));
    nodes.push_back({{"namespace", n.node_namespace()},
                     {"name", n.node_name()},
                     {"readers", readers},
                     {"writers", writers}});
  }
  seen.graph = {{"gid", hex(m.gid())}, {"nodes", nodes}};
}

DomainParticipant* participantOnLoopback(int domain) {
  DomainParticipantQos q = PARTICIPANT_QOS_DEFAULT;
  q.name("star_fastdds_peer");
  q.transport().use_builtin_transports = false;
  auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
  udp->interfaceWhiteList.push_back("127.0.0.1");
  q.transport().user_transports.push_back(udp);
  // The RTPS unicast discovery ports of participants 0 to 31 on this domain.
  for (int i = 0; i < 32; ++i) {
    Locator_t peer;
    IPLocator::setIPv4(peer, 127, 0, 0, 1);
    peer.port = uint32_t(7400 + 250 * domain + 10 + 2 * i);
    q.wire_protocol().builtin.initialPeersList.push_back(peer);
  }
  return DomainParticipantFactory::get_instance()->create_participant(domain, q);
}

template <class PubSub>
Topic* topic(DomainParticipant* p, const char* name, const char* typeName = nullptr) {
  TypeSupport t(new PubSub());
  if (typeName) t->setName(typeName);
  t.register_type(p);
  return p->create_topic(name, t.get_type_name(), TOPIC_QOS_DEFAULT);
}

DataReaderQos readerQos(bool latched) {
  DataReaderQos q = DATAREADER_QOS_DEFAULT;
  q.reliability().kind = RELIABLE_RELIABILITY_QOS;
  q.durability().kind = latched ? TRANSIENT_LOCAL_DURABILITY_QOS : VOLATILE_DURABILITY_QOS;
  q.history().kind = KEEP_LAST_HISTORY_QOS;
  q.history().depth = latched ? 1 : 10;
  return q;
}

// A command's writer: reliable and volatile, as the driver's readers of commands are.
DataWriterQos commandQos() {
  DataWriterQos q = DATAWRITER_QOS_DEFAULT;
  q.reliability().kind = RELIABLE_RELIABILITY_QOS;
  q.durability().kind = VOLATILE_DURABILITY_QOS;
  return q;
}

// The goal's writer: a PoseStamped, or under that type's name 4 bytes that are none, or a
// JointState (another type on the topic, which no reader of PoseStamped matches).
DataWriter* goalWriter(DomainParticipant* p, Publisher* pub, bool malformed, bool wrongType) {
  Topic* t = malformed   ? topic<MalformedPosePubSubType>(p, "rt/goal_pose",
                                                        "geometry_msgs::msg::dds_::PoseStamped_")
             : wrongType ? topic<sensor_msgs::msg::JointStatePubSubType>(p, "rt/goal_pose")
                         : topic<geometry_msgs::msg::PoseStampedPubSubType>(p, "rt/goal_pose");
  return pub->create_datawriter(t, commandQos());
}

// Waits until the writer reaches a reader (the driver's), at most 5 s.
bool matched(DataWriter* w) {
  for (int i = 0; i < 100; ++i) {
    PublicationMatchedStatus s;
    w->get_publication_matched_status(s);
    if (s.current_count > 0) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

// Jogs joint 1 at 0.2 rad/s, 50 commands a second, for `seconds`; then sends nothing more, so
// that the driver's deadman stops the arm.
int jog(DomainParticipant* p, Publisher* pub, double seconds) {
  DataWriter* w = pub->create_datawriter(
      topic<star_msgs::msg::JogCommandPubSubType>(p, "rt/jog_command"), commandQos());
  if (!matched(w)) return 0;
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // as for the goal, below
  star_msgs::msg::JogCommand m;
  m.frame(star_msgs::msg::JogCommand_Constants::JOINT);
  m.velocities({0.2, 0, 0, 0, 0, 0});
  m.speed(1.0);
  m.source("fastdds peer");
  int sent = 0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  for (; std::chrono::steady_clock::now() < end; ++sent) {
    w->write(&m);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return sent;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: dds_fastdds_peer SECONDS [--goal x y z qx qy qz qw] [--frame F] "
                 "[--malformed] [--wrong-type] [--jog JOG] [--graph]\n";
    return 2;
  }
  const double seconds = std::atof(argv[1]);
  std::vector<double> goal;
  std::string frame = "base_link";
  bool malformed = false, wrongType = false, graph = false;
  double jogSeconds = 0;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--goal" && i + 7 < argc)
      for (int k = 0; k < 7; ++k) goal.push_back(std::atof(argv[++i]));
    else if (a == "--frame" && i + 1 < argc)
      frame = argv[++i];
    else if (a == "--malformed")
      malformed = true;
    else if (a == "--wrong-type")
      wrongType = true;
    else if (a == "--jog" && i + 1 < argc)
      jogSeconds = std::atof(argv[++i]);
    else if (a == "--graph")
      graph = true;
  }
  const char* env = std::getenv("ROS_DOMAIN_ID");
  DomainParticipant* p = participantOnLoopback(env ? std::atoi(env) : 0);
  if (!p) return 1;
  Seen seen;
  Listener<sensor_msgs::msg::JointState> jsl(
      seen, [&](const auto& m, const SampleInfo& info) { sawJointState(seen, m, info); });
  Listener<star_msgs::msg::ArmStatus> asl(seen, [&](const auto& m, const SampleInfo&) {
    seen.arm_status.push_back(
        {{"state", m.state()}, {"command_id", m.command_id()}, {"reason", m.reason()}});
  });
  Listener<rmw_dds_common::msg::ParticipantEntitiesInfo> gl(
      seen, [&](const auto& m, const SampleInfo&) { sawGraph(seen, m); });
  Subscriber* sub = p->create_subscriber(SUBSCRIBER_QOS_DEFAULT);
  sub->create_datareader(topic<sensor_msgs::msg::JointStatePubSubType>(p, "rt/joint_states"),
                         readerQos(false), &jsl);
  sub->create_datareader(topic<star_msgs::msg::ArmStatusPubSubType>(p, "rt/arm_status"),
                         readerQos(true), &asl);
  if (graph) {
    // As rmw layers read it: reliable, transient-local, keep-last 1 (the last sample at once).
    sub->create_datareader(
        topic<rmw_dds_common::msg::ParticipantEntitiesInfoPubSubType>(p, "ros_discovery_info"),
        readerQos(true), &gl);
  }
  Publisher* pub = p->create_publisher(PUBLISHER_QOS_DEFAULT);
  const int jogsSent = jogSeconds > 0 ? jog(p, pub, jogSeconds) : 0;
  bool goalMatched = false;
  if (!goal.empty() || malformed || wrongType) {
    DataWriter* w = goalWriter(p, pub, malformed, wrongType);
    goalMatched = matched(w);
    // The writer has found the driver's reader; the reader may not have found the writer yet,
    // and a volatile reader drops samples of a writer it does not know.
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    if (malformed) {
      MalformedPose m;
      m.count(7);
      w->write(&m);
    } else if (wrongType) {
      sensor_msgs::msg::JointState m;
      m.name({"a"});
      m.position({1.0});
      w->write(&m);
    } else {
      geometry_msgs::msg::PoseStamped m;
      m.header().frame_id(frame);
      m.pose().position().x(goal[0]);
      m.pose().position().y(goal[1]);
      m.pose().position().z(goal[2]);
      m.pose().orientation().x(goal[3]);
      m.pose().orientation().y(goal[4]);
      m.pose().orientation().z(goal[5]);
      m.pose().orientation().w(goal[6]);
      w->write(&m);
    }
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  nlohmann::json out;
  {
    std::lock_guard<std::mutex> lock(seen.mutex);
    out = {{"joint_state_count", seen.joint_state_count},
           {"joint_states", seen.joint_states},
           {"arm_status", seen.arm_status},
           {"goal_matched", goalMatched},
           {"jogs_sent", jogsSent},
           {"joint_state_writers", seen.joint_state_writers},
           {"graph", seen.graph}};
  }
  std::cout << out.dump() << std::endl;
  p->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(p);
  return 0;
}
