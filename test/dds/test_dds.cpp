// The DDS transport between real processes, confined to this machine (run-confined.sh): the
// two-process deployment, a Fast DDS peer whose types come from the ROS 2 message definitions,
// the CDR of every type against an independent serializer (@foxglove/rosmsg2-serialization),
// bad input from a peer, a second driver, and the domain id.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include "ChildProcess.hpp"
#include "CycloneLog.hpp"
#include "DdsMessages.hpp"
#include "star/Transform3D.hpp"

namespace {

using startest::ChildProcess;
using testing::HasSubstr;
using testing::Not;
namespace fs = std::filesystem;
namespace dt = star::dds_transport;
namespace mm = star::manipulation_msgs;

const std::string kBin = STAR_BIN_DIR;
const std::string kSrc = STAR_SOURCE_DIR;
constexpr uint64_t kFirstGoalId = uint64_t(1) << 32;

std::string logFile(const std::string& name) {
  return testing::TempDir() + "/dds_" + std::to_string(getpid()) + "_" + name + ".log";
}

// `file` in cfg/deployments, or a path; `env` more NAME=value for the process.
std::vector<std::string> deploy(const std::string& file, const std::string& domain = "0",
                                const std::vector<std::string>& env = {}) {
  // This build's plugins and the tree's cfg, whatever the environment says.
  std::vector<std::string> argv = {"/usr/bin/env", "ROS_DOMAIN_ID=" + domain,
                                   "STAR_PLUGIN_PATH=" STAR_BUILD_LIB_DIR,
                                   "STAR_CFG_PATH=" + kSrc + "/cfg:" + kSrc + "/urdf"};
  argv.insert(argv.end(), env.begin(), env.end());
  argv.push_back(kBin + "/star-deploy");
  argv.push_back(file.find('/') == std::string::npos ? kSrc + "/cfg/deployments/" + file : file);
  return argv;
}

std::string readFile(const std::string& path);

// The driver deployment with `transport` (a <transport> element) in it, written beside the logs.
std::string driverDeploymentWith(const std::string& name, const std::string& transport) {
  std::string xml = readFile(kSrc + "/cfg/deployments/prob3_dds_driver.xml");
  const std::string root = "<deployment name=\"prob3_dds_driver\">";
  xml.insert(xml.find(root) + root.size(), "\n  " + transport);
  const std::string path = logFile(name + ".xml");
  std::ofstream(path) << xml;
  return path;
}

std::string domainIdTransport(const std::string& value) {
  return "<transport name=\"dds\"><property name=\"DomainId\">" + value + "</property></transport>";
}

// The driver deployment, started and its components running.
std::unique_ptr<ChildProcess> startDriver(const std::string& name,
                                          const std::string& domain = "0") {
  auto d = std::make_unique<ChildProcess>(deploy("prob3_dds_driver.xml", domain), logFile(name));
  EXPECT_TRUE(d->waitForOutput("started ArmDriver", std::chrono::seconds(20))) << d->output();
  return d;
}

// The Fast DDS peer's report: the last line of its output that is a JSON object.
nlohmann::json runPeer(const std::string& name, std::vector<std::string> args,
                       const std::string& domain = "0") {
  std::vector<std::string> argv = {"/usr/bin/env", "ROS_DOMAIN_ID=" + domain, STAR_DDS_PEER};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildProcess peer(argv, logFile(name));
  EXPECT_EQ(peer.wait(std::chrono::seconds(30)), 0) << peer.output();
  std::istringstream lines(peer.output());
  nlohmann::json report;
  for (std::string line; std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') report = nlohmann::json::parse(line);
  EXPECT_FALSE(report.is_null()) << peer.output();
  return report;
}

bool moved(const nlohmann::json& peer) {
  const auto& s = peer["joint_states"];
  if (s.size() < 2) return false;
  const auto first = s.front()["position"].get<std::vector<double>>();
  const auto last = s.back()["position"].get<std::vector<double>>();
  for (size_t i = 0; i < first.size() && i < last.size(); ++i)
    if (std::abs(first[i] - last[i]) > 1e-9) return true;
  return first.size() != last.size();
}

std::string readFile(const std::string& path) {
  std::ifstream f(path);
  return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
}

// --- confinement -----------------------------------------------------------------------------
// The interfaces of the namespace this process is in (sysfs may still show the machine's).
TEST(Confinement, TheTestRunsInANetworkNamespaceOfItsOwnWithOnlyLoopback) {
  std::set<std::string> interfaces;
  if (struct if_nameindex* all = if_nameindex()) {
    for (struct if_nameindex* i = all; i->if_index != 0; ++i) interfaces.insert(i->if_name);
    if_freenameindex(all);
  }
  EXPECT_EQ(interfaces, std::set<std::string>{"lo"});
  const char* outer = std::getenv("STAR_DDS_OUTER_NETNS");
  ASSERT_NE(outer, nullptr) << "not started by run-confined.sh";
  EXPECT_NE(fs::read_symlink("/proc/self/ns/net").string(), outer)
      << "the test shares the network namespace it was started from";
  const int s = socket(AF_INET, SOCK_DGRAM, 0);
  ifreq lo{};
  std::strncpy(lo.ifr_name, "lo", IFNAMSIZ - 1);
  ASSERT_EQ(ioctl(s, SIOCGIFFLAGS, &lo), 0);
  close(s);
  EXPECT_TRUE(lo.ifr_flags & IFF_UP) << "loopback is down";
}

TEST(Confinement, CycloneIsOnLoopbackWithoutMulticast) {
  const char* uri = std::getenv("CYCLONEDDS_URI");
  ASSERT_NE(uri, nullptr);
  const std::string path = std::string(uri).substr(std::string("file://").size());
  const std::string xml = readFile(path);
  EXPECT_THAT(xml, HasSubstr("<NetworkInterface name=\"lo\"/>")) << path;
  EXPECT_THAT(xml, HasSubstr("<AllowMulticast>false</AllowMulticast>")) << path;
  EXPECT_THAT(xml, HasSubstr("<Peer address=\"127.0.0.1\"/>")) << path;
}

// --- the two deployments ---------------------------------------------------------------------
TEST(TwoProcess, TheInputInAnotherProcessReachesItsGoalOverDds) {
  auto driver = startDriver("two_driver");
  ChildProcess input(deploy("prob3_dds_input.xml"), logFile("two_input"));
  ASSERT_EQ(input.wait(std::chrono::seconds(40)), 0) << input.output() << driver->output();
  EXPECT_THAT(input.output(), HasSubstr("\"goal_reached\":true"));
  EXPECT_THAT(driver->output(), HasSubstr("command 1: done"));
  driver->interrupt();
  EXPECT_EQ(driver->wait(std::chrono::seconds(10)), 130) << driver->output();
}

// --- a view in another process: what RViz 2 draws ------------------------------------------
// The last sample of a transient-local topic, read by a reader that joins after it was sent
// (what `initial="last"` and ROS's latching promise), or nothing within 5 s.
template <class D, class F>
bool lastSample(dds_entity_t participant, const dds_topic_descriptor_t& desc, const char* name,
                F use) {
  const dds_entity_t topic = dds_create_topic(participant, &desc, name, nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  const dds_entity_t reader = dds_create_reader(participant, topic, q, nullptr);
  dds_delete_qos(q);
  void* samples[1] = {};
  dds_sample_info_t info;
  bool got = false;
  for (int i = 0; i < 500 && !got; ++i) {
    if (dds_take(reader, samples, &info, 1, 1) == 1) {
      if (info.valid_data) got = true, use(*static_cast<const D*>(samples[0]));
      dds_return_loan(reader, samples, 1);
      samples[0] = nullptr;  // null: loan again
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }
  dds_delete(reader);
  return got;
}

TEST(View, PathsGoalAndRobotDescriptionReachALateReaderInRos2Types) {
  auto driver = startDriver("view_driver");
  ChildProcess view(deploy("prob3_dds_view.xml"), logFile("view"));
  ASSERT_TRUE(view.waitForOutput("started TcpView", std::chrono::seconds(20))) << view.output();
  ChildProcess input(deploy("prob3_dds_input.xml"), logFile("view_input"));
  ASSERT_EQ(input.wait(std::chrono::seconds(40)), 0) << input.output();

  const dds_entity_t p = dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr);
  std::string frame;
  size_t poses = 0;
  double x = 0, y = 0, z = 0;
  EXPECT_TRUE(lastSample<dt::PathDds>(p, nav_msgs_msg_dds__Path__desc, "rt/tcp_planned_path",
                                      [&](const dt::PathDds& m) {
                                        frame = m.header.frame_id;
                                        poses = m.poses._length;
                                        const auto& last = m.poses._buffer[poses - 1].pose;
                                        x = last.position.x, y = last.position.y;
                                        z = last.position.z;
                                      }));
  EXPECT_EQ(frame, "base_link");
  EXPECT_GT(poses, 2u);
  // The planned line ends at ToolInput.xml's goal.
  EXPECT_NEAR(x, 0.30, 1e-3);
  EXPECT_NEAR(y, 0.20, 1e-3);
  EXPECT_NEAR(z, 0.25, 1e-3);
  size_t executed = 0;
  EXPECT_TRUE(lastSample<dt::PathDds>(p, nav_msgs_msg_dds__Path__desc, "rt/tcp_executed_path",
                                      [&](const dt::PathDds& m) { executed = m.poses._length; }));
  EXPECT_GT(executed, 2u);
  double gz = 0;
  EXPECT_TRUE(
      lastSample<dt::PoseStampedDds>(p, geometry_msgs_msg_dds__PoseStamped__desc, "rt/tcp_goal",
                                     [&](const dt::PoseStampedDds& m) { gz = m.pose.position.z; }));
  EXPECT_NEAR(gz, 0.25, 1e-9);
  std::string urdf;
  EXPECT_TRUE(lastSample<dt::StringDds>(p, std_msgs_msg_dds__String__desc, "rt/robot_description",
                                        [&](const dt::StringDds& m) { urdf = m.data; }));
  EXPECT_THAT(urdf, HasSubstr("<robot"));
  dds_delete(p);
}

// --- a second DDS implementation ------------------------------------------------------------
TEST(FastDdsPeer, SeesTheJointStatesAndItsGoalPoseIsExecuted) {
  auto driver = startDriver("peer_driver");
  // The default goal of ToolInput.xml: 0.30 0.20 0.25, tool down (rpy pi 0 pi: q = (0, 1, 0, 0)).
  const nlohmann::json peer =
      runPeer("peer", {"6", "--goal", "0.30", "0.20", "0.25", "0", "1", "0", "0"});
  EXPECT_TRUE(peer["goal_matched"].get<bool>());
  ASSERT_GT(peer["joint_state_count"].get<int>(), 100) << peer.dump();
  EXPECT_THAT(peer["joint_states"][0]["name"].get<std::vector<std::string>>(),
              testing::ElementsAre("prob3_joint1", "prob3_joint2", "prob3_joint3", "prob3_joint4",
                                   "prob3_joint5", "prob3_joint6"));
  EXPECT_GT(peer["joint_states"][0]["stamp"].get<double>(), 1.6e9) << "stamped with wall time";
  EXPECT_TRUE(moved(peer)) << peer.dump();
  bool done = false;
  for (const auto& s : peer["arm_status"])
    done |= s["state"] == 2 && s["command_id"] == kFirstGoalId;
  EXPECT_TRUE(done) << peer.dump();
  EXPECT_THAT(driver->output(), HasSubstr("command " + std::to_string(kFirstGoalId) + ": done"));
}

// --- bad input --------------------------------------------------------------------------------
struct BadGoal {
  std::string name;
  std::vector<std::string> args;
  std::vector<std::string> logged;  // what the driver's log says about it
  bool matched;  // the peer's writer reached the driver's reader: the bytes got there
};

void PrintTo(const BadGoal& b, std::ostream* os) { *os << b.name; }

class BadInput : public testing::TestWithParam<BadGoal> {};

TEST_P(BadInput, IsRefusedOrIgnoredAndNothingMoves) {
  const BadGoal& bad = GetParam();
  auto driver = startDriver("bad_driver_" + bad.name);
  std::vector<std::string> args = {"3"};
  args.insert(args.end(), bad.args.begin(), bad.args.end());
  const nlohmann::json peer = runPeer("bad_peer_" + bad.name, args);
  ASSERT_GT(peer["joint_state_count"].get<int>(), 50) << peer.dump();
  EXPECT_EQ(peer["goal_matched"].get<bool>(), bad.matched) << peer.dump();
  EXPECT_FALSE(moved(peer)) << peer.dump();
  for (const auto& s : peer["arm_status"]) EXPECT_NE(s["state"], 1) << "moving: " << peer.dump();
  const std::string log = driver->output();
  for (const std::string& words : bad.logged) EXPECT_THAT(log, HasSubstr(words)) << log;
  EXPECT_THAT(log, Not(HasSubstr(": done"))) << log;
  driver->interrupt();
  EXPECT_EQ(driver->wait(std::chrono::seconds(10)), 130) << log;
}

INSTANTIATE_TEST_SUITE_P(
    Goals, BadInput,
    testing::Values(BadGoal{"OtherFrame",
                            {"--goal", "0.30", "0.20", "0.25", "0", "1", "0", "0", "--frame",
                             "map"},
                            {"rt/goal_pose: refused a sample: goal pose in frame 'map'"},
                            true},
                    BadGoal{"NoRotation",
                            {"--goal", "0.30", "0.20", "0.25", "0", "0", "0", "0"},
                            {"rt/goal_pose: refused a sample: goal pose: the orientation"},
                            true},
                    BadGoal{"NotAPose",
                            {"--goal", "nan", "0.20", "0.25", "0", "1", "0", "0"},
                            {"the target pose is not finite (NaN or inf); nothing sent to the arm"},
                            true},
                    // Dropped by Cyclone's deserializer, which checks every length against the
                    // bytes received; its log line, reworded, says what arrived where.
                    BadGoal{"Malformed",
                            {"--malformed"},
                            {"[dds] rt/goal_pose: dropped a sample from writer ",
                             "(vendor 1.15, eProsima Fast DDS): its bytes are no "
                             "geometry_msgs::msg::dds_::PoseStamped_",
                             "nothing was delivered"},
                            true},
                    BadGoal{"WrongType",
                            {"--wrong-type"},
                            {"publishes rt/goal_pose as sensor_msgs::msg::dds_::JointState_"},
                            false}),
    [](const testing::TestParamInfo<BadGoal>& i) { return i.param.name; });

TEST(SecondDriver, OnTheSameDomainIsRefusedAndNothingMoves) {
  auto first = startDriver("first_driver");
  ChildProcess second(deploy("prob3_dds_driver.xml"), logFile("second_driver"));
  EXPECT_EQ(second.wait(std::chrono::seconds(20)), 2) << second.output();  // not started
  EXPECT_THAT(second.output(), HasSubstr("already publishes rt/joint_states"));
  EXPECT_THAT(second.output(), HasSubstr("nothing was started"));
  const nlohmann::json peer = runPeer("second_peer", {"2"});
  EXPECT_GT(peer["joint_state_count"].get<int>(), 50);
  EXPECT_FALSE(moved(peer));
  EXPECT_TRUE(first->alive()) << first->output();
}

// A driver that appears while the first runs, and finds it only after it began to publish: the
// late one's Cyclone uses other ports (base 7600) where the first's discovery does not look, and
// does not look before it publishes (DiscoveryWait 0); the first announces itself to the late
// one's discovery port every 5 s. So the DCPSPublication watch finds the first one, after the
// late one claimed the topic (while it still configures, or after its start).
TEST(SecondDriver, FoundOnlyAfterItBeganToPublishRefusesAndOnlyTheFirstMoves) {
  const std::string base = std::getenv("CYCLONEDDS_URI");
  auto first = std::make_unique<ChildProcess>(
      deploy("prob3_dds_driver.xml", "0",
             {"CYCLONEDDS_URI=" + base +
              ",<Discovery><Peers><Peer address=\"127.0.0.1:7610\"/></Peers>"
              "<SPDPInterval>5s</SPDPInterval></Discovery>"}),
      logFile("late_first"));
  ASSERT_TRUE(first->waitForOutput("started ArmDriver", std::chrono::seconds(20)))
      << first->output();
  const std::string late = driverDeploymentWith(
      "late", "<transport name=\"dds\"><property name=\"DiscoveryWait\">0</property></transport>");
  ChildProcess second(deploy(late, "0",
                             {"CYCLONEDDS_URI=" + base +
                              ",<Discovery><Ports><Base>7600</Base></Ports></Discovery>"}),
                      logFile("late_second"));
  EXPECT_EQ(second.wait(std::chrono::seconds(30)), 1) << second.output();  // failed
  EXPECT_THAT(second.output(),
              HasSubstr("another driver has published rt/joint_states on DDS domain 0 since"));
  EXPECT_THAT(second.output(), HasSubstr("this one refuses to go on and takes no more commands"));
  EXPECT_THAT(second.output(), Not(HasSubstr("already publishes"))) << "found by the probe";
  EXPECT_THAT(first->output(), HasSubstr("a second driver appeared: it publishes rt/joint_states "
                                         "on DDS domain 0"));
  ASSERT_TRUE(first->alive()) << first->output();
  // The first goes on alone: a goal from a peer is executed once, by it.
  const nlohmann::json peer =
      runPeer("late_peer", {"6", "--goal", "0.30", "0.20", "0.25", "0", "1", "0", "0"});
  EXPECT_TRUE(moved(peer)) << peer.dump();
  EXPECT_EQ(peer["joint_state_writers"].size(), 1u) << peer.dump();
  EXPECT_THAT(first->output(), HasSubstr("command " + std::to_string(kFirstGoalId) + ": done"));
  EXPECT_THAT(second.output(), Not(HasSubstr(": done")));
}

// --- jogging over DDS ------------------------------------------------------------------------
TEST(Jog, AFastDdsPeerJogsJointOneAndTheDeadmanStopsTheArm) {
  auto driver = startDriver("jog_driver");
  // Joint 1 at 0.2 rad/s for 1 s, then 3 s of silence.
  const nlohmann::json peer = runPeer("jog_peer", {"3", "--jog", "1"});
  ASSERT_GT(peer["jogs_sent"].get<int>(), 30) << peer.dump();
  ASSERT_TRUE(moved(peer)) << peer.dump();
  const auto first = peer["joint_states"].front()["position"].get<std::vector<double>>();
  const auto last = peer["joint_states"].back()["position"].get<std::vector<double>>();
  ASSERT_EQ(first.size(), 6u);
  ASSERT_EQ(last.size(), 6u);
  EXPECT_GT(last[0] - first[0], 0.1) << peer.dump();  // about 0.2 rad less the ramps
  EXPECT_LT(last[0] - first[0], 0.25) << peer.dump();
  for (size_t j = 1; j < 6; ++j) EXPECT_NEAR(last[j], first[j], 1e-6) << "joint " << j + 1;
  for (double v : peer["joint_states"].back()["velocity"].get<std::vector<double>>())
    EXPECT_NEAR(v, 0.0, 1e-9) << "still moving: " << peer.dump();
  bool stopped = false;
  for (const auto& s : peer["arm_status"])
    stopped |=
        s["state"] == 0 && s["reason"].get<std::string>().find("deadman") != std::string::npos;
  EXPECT_TRUE(stopped) << peer.dump();
  EXPECT_THAT(driver->output(), HasSubstr("jog stopped: deadman"));
}

// --- ROS 2's node graph ------------------------------------------------------------------------
bool contains(const nlohmann::json& list, const std::string& s) {
  for (const auto& x : list)
    if (x == s) return true;
  return false;
}

TEST(Ros2Graph, AFastDdsPeerReadsTheDriverNodeWithItsReadersAndWriters) {
  auto driver = startDriver("graph_driver");
  const nlohmann::json peer = runPeer("graph_peer", {"2", "--graph"});
  const nlohmann::json& graph = peer["graph"];
  ASSERT_FALSE(graph.is_null()) << peer.dump();
  ASSERT_EQ(graph["nodes"].size(), 1u) << peer.dump();
  const nlohmann::json& node = graph["nodes"][0];
  EXPECT_EQ(node["name"], "prob3_dds_driver");
  EXPECT_EQ(node["namespace"], "/");
  // stop, recover, jog_command, tool_command and goal_pose; joint_states, two arm_status (one
  // per activity), planned_trajectory and joint_trajectory.
  EXPECT_EQ(node["readers"].size(), 5u) << peer.dump();
  EXPECT_EQ(node["writers"].size(), 5u) << peer.dump();
  ASSERT_EQ(peer["joint_state_writers"].size(), 1u) << peer.dump();
  const std::string writer = peer["joint_state_writers"][0];
  EXPECT_TRUE(contains(node["writers"], writer)) << writer << " in " << peer.dump();
  // A gid is the GUID: the participant's and its writer's share the 12-byte prefix.
  EXPECT_EQ(graph["gid"].get<std::string>().substr(0, 24), writer.substr(0, 24));
  EXPECT_EQ(graph["gid"].get<std::string>().substr(24), "000001c1");  // the participant entity
}

// --- the transport's properties in a deployment ----------------------------------------------
TEST(TransportProperties, DomainIdIsTakenAtItsEdgesAndWinsOverTheEnvironment) {
  for (const std::string id : {"0", "232"}) {
    const std::string file = driverDeploymentWith("domain_prop_" + id, domainIdTransport(id));
    ChildProcess d(deploy(file, "5"), logFile("domain_prop_" + id));
    ASSERT_TRUE(d.waitForOutput("started ArmDriver", std::chrono::seconds(20))) << d.output();
    EXPECT_THAT(d.output(), HasSubstr("DDS participant on domain " + id + ","));
    EXPECT_GT(runPeer("domain_prop_peer" + id, {"2"}, id)["joint_state_count"].get<int>(), 50);
    EXPECT_EQ(runPeer("domain_prop_env" + id, {"1"}, "5")["joint_state_count"], 0);
  }
}

TEST(TransportProperties, ADomainIdOutsideItsBoundsOrNoNumberStartsNothing) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"-1", "-1 is out of range [0, 232]"},
      {"233", "233 is out of range [0, 232]"},
      {"7x", "expected an integer, got '7x'"},
      {"", "expected an integer, got ''"}};
  for (const auto& [bad, why] : cases) {
    const std::string file = driverDeploymentWith("domain_bad_prop", domainIdTransport(bad));
    ChildProcess d(deploy(file), logFile("domain_bad_prop"));
    EXPECT_EQ(d.wait(std::chrono::seconds(20)), 2) << d.output();
    // Where (the file and the <property>'s line), what, its type, and why.
    const std::string xml = readFile(file);
    const auto line = 1 + std::count(xml.begin(), xml.begin() + xml.find("<property"), '\n');
    EXPECT_THAT(d.output(), HasSubstr(file + ":" + std::to_string(line) +
                                      ": property 'DomainId' of transport 'dds' (int): " + why))
        << bad;
    EXPECT_THAT(d.output(), HasSubstr("nothing was started"));
    EXPECT_THAT(d.output(), Not(HasSubstr("DDS participant"))) << bad;
    EXPECT_THAT(d.output(), Not(HasSubstr("configured ArmDriver"))) << bad;
  }
  const std::string file = driverDeploymentWith(
      "unknown_prop", "<transport name=\"dds\"><property name=\"Domain\">1</property></transport>");
  ChildProcess d(deploy(file), logFile("unknown_prop"));
  EXPECT_EQ(d.wait(std::chrono::seconds(20)), 2) << d.output();
  EXPECT_THAT(d.output(), HasSubstr("unknown property 'Domain' of transport 'dds' (known: "
                                    "DomainId, DiscoveryWait)"));
}

// --- Cyclone's log --------------------------------------------------------------------------
TEST(CycloneLog, ADroppedSampleSaysWhatArrivedWhereAndOtherLinesPassAsTheyAre) {
  const auto said = dt::describeDroppedSample(
      "data(application, vendor 1.15): 10f7f01:833a6fdd:0:303 #1: deserialization "
      "rt/goal_pose/geometry_msgs::msg::dds_::PoseStamped_ failed (for reasons unknown)");
  ASSERT_TRUE(said.has_value());
  EXPECT_EQ(*said,
            "rt/goal_pose: dropped a sample from writer 10f7f01:833a6fdd:0:303 (vendor 1.15, "
            "eProsima Fast DDS): its bytes are no geometry_msgs::msg::dds_::PoseStamped_ (sample "
            "#1, for reasons unknown); nothing was delivered");
  EXPECT_FALSE(dt::describeDroppedSample("malformed packet received from vendor 1.15").has_value());
  EXPECT_EQ(dt::vendorName("1.16"), "Eclipse Cyclone DDS");
  EXPECT_EQ(dt::vendorName("9.9"), "");
}

// --- the domain ------------------------------------------------------------------------------
TEST(Domain, APeerOnAnotherDomainSeesNothingAndOneOnTheSameSeesTheArm) {
  auto driver = startDriver("domain_driver", "7");
  EXPECT_THAT(driver->output(), HasSubstr("DDS participant on domain 7"));
  EXPECT_EQ(runPeer("domain0", {"2"}, "0")["joint_state_count"], 0);
  const nlohmann::json peer7 = runPeer("domain7", {"2"}, "7");
  EXPECT_GT(peer7["joint_state_count"].get<int>(), 50);
  // The driver's first Idle, sent before the peer started: arm_status is transient-local.
  ASSERT_FALSE(peer7["arm_status"].empty()) << peer7.dump();
  EXPECT_EQ(peer7["arm_status"][0]["state"], 0);
}

TEST(Domain, TheLastIdIsTakenAndEveryOtherIdIsRefused) {
  auto driver = startDriver("domain232", "232");
  EXPECT_THAT(driver->output(), HasSubstr("DDS participant on domain 232"));
  EXPECT_GT(runPeer("domain232_peer", {"2"}, "232")["joint_state_count"].get<int>(), 50);
  for (const std::string bad : {"233", "-1", "7x", "1e3"}) {
    ChildProcess d(deploy("prob3_dds_driver.xml", bad), logFile("domain_bad"));
    EXPECT_EQ(d.wait(std::chrono::seconds(20)), 2) << d.output();  // not started
    EXPECT_THAT(d.output(),
                HasSubstr("ROS_DOMAIN_ID='" + bad + "' is not a domain id from 0 to 232"));
  }
}

// --- CDR against an independent serializer ----------------------------------------------------
// The values of what the transport writes, as ROS 2 field names and JSON types.
nlohmann::json js(const dt::TimeDds& t) { return {{"sec", t.sec}, {"nanosec", t.nanosec}}; }
nlohmann::json js(const dt::DurationDds& t) { return {{"sec", t.sec}, {"nanosec", t.nanosec}}; }
nlohmann::json js(const dt::HeaderDds& h) {
  return {{"stamp", js(h.stamp)}, {"frame_id", h.frame_id}};
}
nlohmann::json js(const dt::PoseDds& p) {
  return {{"position", {{"x", p.position.x}, {"y", p.position.y}, {"z", p.position.z}}},
          {"orientation",
           {{"x", p.orientation.x},
            {"y", p.orientation.y},
            {"z", p.orientation.z},
            {"w", p.orientation.w}}}};
}
template <class Seq>
nlohmann::json doubles(const Seq& s) {
  return std::vector<double>(s._buffer, s._buffer + s._length);
}
nlohmann::json strings(const dds_sequence_string& s) {
  return std::vector<std::string>(s._buffer, s._buffer + s._length);
}
template <class Seq, class F>
nlohmann::json each(const Seq& s, F f) {
  nlohmann::json a = nlohmann::json::array();
  for (uint32_t i = 0; i < s._length; ++i) a.push_back(f(s._buffer[i]));
  return a;
}
nlohmann::json js(const dt::JointStateDds& m) {
  return {{"header", js(m.header)},
          {"name", strings(m.name)},
          {"position", doubles(m.position)},
          {"velocity", doubles(m.velocity)},
          {"effort", doubles(m.effort)}};
}
nlohmann::json js(const dt::JointTrajectoryDds& m) {
  return {{"header", js(m.header)},
          {"joint_names", strings(m.joint_names)},
          {"points", each(m.points, [](const dt::TrajectoryPointDds& p) -> nlohmann::json {
             return {{"positions", doubles(p.positions)},
                     {"velocities", doubles(p.velocities)},
                     {"accelerations", doubles(p.accelerations)},
                     {"effort", doubles(p.effort)},
                     {"time_from_start", js(p.time_from_start)}};
           })}};
}
nlohmann::json js(const dt::PoseStampedDds& m) {
  return {{"header", js(m.header)}, {"pose", js(m.pose)}};
}
nlohmann::json js(const dt::PathDds& m) {
  return {{"header", js(m.header)},
          {"poses", each(m.poses, [](const dt::PoseStampedDds& p) { return js(p); })}};
}
nlohmann::json js(const dt::StringDds& m) { return {{"data", m.data}}; }
nlohmann::json js(const dt::ToolMotionCommandDds& m) {
  return {{"id", m.id},         {"target", js(m.target)},
          {"motion", m.motion}, {"speed_scale", m.speed_scale},
          {"mode", m.mode},     {"issued_at", js(m.issued_at)}};
}
nlohmann::json js(const dt::ArmStatusDds& m) {
  return {{"state", m.state},
          {"command_id", m.command_id},
          {"waypoint", m.waypoint},
          {"waypoints", m.waypoints},
          {"progress", m.progress},
          {"tcp", js(m.tcp)},
          {"distance_to_goal_m", m.distance_to_goal_m},
          {"max_path_deviation_m", m.max_path_deviation_m},
          {"planned_max_path_deviation_m", m.planned_max_path_deviation_m},
          {"duration_s", m.duration_s},
          {"planned_duration_s", m.planned_duration_s},
          {"joints", doubles(m.joints)},
          {"reason", m.reason}};
}
nlohmann::json js(const dt::PlannedTrajectoryDds& m) {
  return {{"id", m.id},
          {"awaiting_execute", m.awaiting_execute},
          {"start_joints", doubles(m.start_joints)},
          {"trajectory", js(m.trajectory)},
          {"tcp_path", each(m.tcp_path, [](const dt::PoseDds& p) { return js(p); })}};
}
nlohmann::json js(const dt::StopCommandDds& m) {
  return {{"source", m.source}, {"issued_at", js(m.issued_at)}};
}
nlohmann::json js(const dt::RecoverCommandDds& m) { return {{"source", m.source}}; }
nlohmann::json js(const dt::JogCommandDds& m) {
  return {{"frame", m.frame},
          {"velocities", doubles(m.velocities)},
          {"twist", std::vector<double>(m.twist, m.twist + 6)},
          {"speed", m.speed},
          {"source", m.source},
          {"issued_at", js(m.issued_at)}};
}
nlohmann::json js(const dt::GidDds& g) {
  return {{"data", std::vector<int>(g.data, g.data + sizeof g.data)}};
}
nlohmann::json js(const dt::ParticipantEntitiesInfoDds& m) {
  auto gids = [](const auto& seq) { return each(seq, [](const dt::GidDds& g) { return js(g); }); };
  return {{"gid", js(m.gid)},
          {"node_entities_info_seq",
           each(m.node_entities_info_seq, [&](const dt::NodeEntitiesInfoDds& n) -> nlohmann::json {
             return {{"node_namespace", n.node_namespace},
                     {"node_name", n.node_name},
                     {"reader_gid_seq", gids(n.reader_gid_seq)},
                     {"writer_gid_seq", gids(n.writer_gid_seq)}};
           })}};
}

// Cyclone's bytes for a sample: written and taken back as CDR in this process.
class CycloneCdr {
 public:
  CycloneCdr() : participant_(dds_create_participant(DDS_DOMAIN_DEFAULT, nullptr, nullptr)) {}
  ~CycloneCdr() { dds_delete(participant_); }

  template <class D>
  std::string hex(const dds_topic_descriptor_t& desc, const D& sample) {
    const std::string name = "rt/cdr_check_" + std::to_string(count_++);
    const dds_entity_t topic =
        dds_create_topic(participant_, &desc, name.c_str(), nullptr, nullptr);
    dds_qos_t* q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    const dds_entity_t reader = dds_create_reader(participant_, topic, q, nullptr);
    const dds_entity_t writer = dds_create_writer(participant_, topic, q, nullptr);
    dds_delete_qos(q);
    EXPECT_GE(dds_write(writer, &sample), 0);
    ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    for (int i = 0; i < 200 && dds_takecdr(reader, &sd, 1, &info, 0) != 1; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::string out;
    if (sd) {
      std::vector<unsigned char> bytes(ddsi_serdata_size(sd));
      ddsi_serdata_to_ser(sd, 0, bytes.size(), bytes.data());
      ddsi_serdata_unref(sd);
      static const char* kDigits = "0123456789abcdef";
      for (unsigned char b : bytes) out += {kDigits[b >> 4], kDigits[b & 15]};
    }
    dds_delete(topic);
    return out;
  }

 private:
  dds_entity_t participant_;
  int count_ = 0;
};

star::Transform3D pose(double x, double y, double z, double roll, double pitch, double yaw) {
  return star::Transform3D::fromXYZRPY(x, y, z, roll, pitch, yaw);
}

TEST(Cdr, EveryTypeMatchesAnIndependentSerializer) {
  CycloneCdr cyclone;
  nlohmann::json cases = nlohmann::json::array();
  dt::Outgoing out;
  auto add = [&](const char* type, const dds_topic_descriptor_t& desc, const auto& m) {
    cases.push_back({{"type", type}, {"values", js(m)}, {"hex", cyclone.hex(desc, m)}});
  };
  const mm::JointState state{0, {"prob3_joint1", "j2", ""}, {0.1, -2.5e-300, 3}, {1e300, 0, -0.0}};
  dt::JointStateDds jsd{};
  dt::toDds(state, out, jsd);
  add("sensor_msgs/msg/JointState", sensor_msgs_msg_dds__JointState__desc, jsd);

  mm::JointTrajectory traj;
  traj.command_id = 42, traj.straight_line = true, traj.issued_at = dt::steadyNow();
  traj.joint_names = {"a", "bc"};
  traj.points = {{{0, 1}, {0.5, -0.5}, 0}, {{0.25, 1.5}, {}, 1.999999999}};
  dt::Outgoing trajOut;
  dt::JointTrajectoryDds jt{};
  dt::toDds(traj, trajOut, jt);
  add("trajectory_msgs/msg/JointTrajectory", trajectory_msgs_msg_dds__JointTrajectory__desc, jt);

  dt::PoseStampedDds ps{};
  dt::Outgoing psOut;
  // Members set one by one: a brace-initialised Header makes GCC 12 at -O2 warn
  // (maybe-uninitialized, a false positive) where the string member is destroyed.
  star::view_msgs::PoseStamped goal;
  goal.header.frame = "base_link", goal.pose = pose(0.3, 0.2, 0.25, 3.14, 0, 3.14);
  dt::toDds(goal, psOut, ps);
  add("geometry_msgs/msg/PoseStamped", geometry_msgs_msg_dds__PoseStamped__desc, ps);

  star::view_msgs::Path toolPath;
  toolPath.header.frame = "base_link";
  toolPath.poses = {pose(0, 0, 0, 0, 0, 0), pose(1, 2, 3, 0.1, 0.2, 0.3)};
  dt::PathDds path{};
  dt::Outgoing pathOut;
  dt::toDds(toolPath, pathOut, path);
  add("nav_msgs/msg/Path", nav_msgs_msg_dds__Path__desc, path);

  dt::StringDds str{};
  dt::Outgoing strOut;
  const star::view_msgs::RobotDescription urdf{"<robot name=\"prob3\"/>\n"};
  dt::toDds(urdf, strOut, str);
  add("std_msgs/msg/String", std_msgs_msg_dds__String__desc, str);

  mm::ToolMotionCommand cmd;
  cmd.id = 9007199254740991ull, cmd.target = pose(0.3, 0.2, 0.25, 3.14, 0, 3.14);
  cmd.motion = mm::ToolMotionCommand::Motion::Joint, cmd.speed_scale = 0.01;
  cmd.mode = mm::ToolMotionCommand::Mode::Execute, cmd.issued_at = dt::steadyNow();
  dt::ToolMotionCommandDds tc{};
  dt::toDds(cmd, out, tc);
  add("star_msgs/msg/ToolMotionCommand", star_msgs_msg_dds__ToolMotionCommand__desc, tc);

  mm::ArmStatus status;
  status.state = mm::ArmStatus::State::Moving, status.command_id = 3, status.waypoint = 7;
  status.waypoints = 226, status.progress = 0.5, status.tcp = pose(0.1, 0.2, 0.3, 0, 0, 1);
  status.distance_to_goal_m = 0.01, status.duration_s = 0.75, status.planned_duration_s = 1.5;
  status.joints = {0, 0.3, 1.3, 0, 1.54, 0}, status.reason = "progress";
  dt::ArmStatusDds as{};
  dt::toDds(status, out, as);
  add("star_msgs/msg/ArmStatus", star_msgs_msg_dds__ArmStatus__desc, as);

  mm::PlannedTrajectory plan;
  plan.id = 5, plan.awaiting_execute = true, plan.start_joints = {0, 0.3, 1.3, 0, 1.54, 0};
  plan.trajectory = traj;
  plan.tcp_path = {pose(0.1, 0, 0.2, 0, 0, 0), pose(0.2, 0, 0.2, 0, 0, 0)};
  dt::Outgoing planOut;
  dt::PlannedTrajectoryDds pt{};
  dt::toDds(plan, planOut, pt);
  add("star_msgs/msg/PlannedTrajectory", star_msgs_msg_dds__PlannedTrajectory__desc, pt);

  dt::StopCommandDds sc{};
  dt::toDds(mm::StopCommand{"web view", dt::steadyNow()}, out, sc);
  add("star_msgs/msg/StopCommand", star_msgs_msg_dds__StopCommand__desc, sc);
  dt::RecoverCommandDds rc{};
  dt::toDds(mm::RecoverCommand{"web view"}, out, rc);
  add("star_msgs/msg/RecoverCommand", star_msgs_msg_dds__RecoverCommand__desc, rc);

  mm::JogCommand jog;
  jog.frame = mm::JogCommand::Frame::Tool, jog.twist = {0.1, -0.2, 0.3, 0, 0.5, -1e-9};
  jog.speed = 0.25, jog.source = "gamepad", jog.issued_at = dt::steadyNow();
  dt::JogCommandDds jc{};
  dt::toDds(jog, out, jc);
  add("star_msgs/msg/JogCommand", star_msgs_msg_dds__JogCommand__desc, jc);
  mm::JogCommand joints;
  joints.velocities = {0.2, 0, -0.1, 0, 0, 3};
  dt::JogCommandDds jj{};
  dt::toDds(joints, out, jj);
  add("star_msgs/msg/JogCommand", star_msgs_msg_dds__JogCommand__desc, jj);

  dt::ParticipantNodes graph;
  for (uint8_t i = 0; i < 16; ++i) graph.participant.v[i] = uint8_t(0xf0 + i);
  graph.node_name = "prob3_dds_driver";
  graph.readers = {graph.participant, graph.participant};
  graph.readers[1].v[15] = 0x04;
  graph.writers = {graph.participant};
  graph.writers[0].v[15] = 0x03;
  dt::Outgoing graphOut;
  dt::ParticipantEntitiesInfoDds pe{};
  dt::toDds(graph, graphOut, pe);
  add("rmw_dds_common/msg/ParticipantEntitiesInfo",
      rmw_dds_common_msg_dds__ParticipantEntitiesInfo__desc, pe);

  const std::string file = logFile("cdr_cases.json");
  std::ofstream(file) << cases.dump();
  ChildProcess node({"/usr/bin/env", "NODE_PATH=" STAR_NODE_MODULES, "/usr/bin/node",
                     kSrc + "/test/dds/cdr_check.js", file, kSrc + "/test/dds/ros2_msgs",
                     kSrc + "/Transports/dds"},
                    logFile("cdr_node"));
  EXPECT_EQ(node.wait(std::chrono::seconds(60)), 0) << node.output();
  const std::string report = node.output();
  EXPECT_EQ(std::count(report.begin(), report.end(), '\n'), 13) << report;
  std::cout << report;
}

}  // namespace
