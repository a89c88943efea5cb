// myp-sim-node: a stand-in for the P-Rob 3's onboard node (myP 1.4), for tests and for users
// without a robot. It offers the services and the joint_states topic of docs/ros.md
// under the namespace (degrees on the wire, actuator ids 1..6, READY only after connect), with
// the simulated arm (plugin arm_simulated, limits from arm_prob3_kinematics) behind them.
// It also publishes what move_joint received (~received_move_joint, degrees) and how many
// move_joint calls came (~move_joint_calls, latched), for tests and for watching. Each stop and
// disconnect call is logged on stdout with its count and the move_joint calls before it
// ("myp-sim-node: core/stop call 1 (after 57 move_joint calls)"), and the totals when the node
// ends ("myp-sim-node: ending after 57 move_joint, 1 stop, 1 disconnect calls"): tests read
// them to check that the robot was stopped and nothing was sent after it.
//
// Private parameters (~name): namespace (/PRob2R), joint_state_units (rad), joint_signs
// (six 1/-1: myP angle = sign * simulated angle), rate (100 Hz), and fault injection:
// refuse_calls (bool: every call fails at the transport), fail_after (int: move_joint answers
// success=false after N calls), delay (s: every answer is late), die_after (int: the node exits
// after N move_joint calls, as a robot that dies mid-motion), fail_path (bool: run_simple_path
// answers success=false), freeze_path_after (int: a path stops moving after N ticks of the
// loop, as a robot whose drives stop following, and answers nothing about it).
#include <fp_core_msgs/Calibrate.h>
#include <fp_core_msgs/ForwardKinematics.h>
#include <fp_core_msgs/GetListFloat.h>
#include <fp_core_msgs/GetStatus.h>
#include <fp_core_msgs/Initialize.h>
#include <fp_core_msgs/IsMotorMoving.h>
#include <fp_core_msgs/JointAngles.h>
#include <fp_core_msgs/MoveJoint.h>
#include <fp_core_msgs/RequestData.h>
#include <fp_core_msgs/SimplePath.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/UInt64.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "star/ArmInterface.hpp"
#include "star/ArmKinematicsInterface.hpp"
#include "star/Config.hpp"
#include "star/PluginSetup.hpp"
#include "star/ros/MasterUri.hpp"

namespace {

using fp_core_msgs::GetStatus;
constexpr double kDeg = 180.0 / M_PI;

template <class T>
std::shared_ptr<T> loadPlugin(star::PluginLoader& loader, const std::string& name,
                              star::Clock& clock) {
  auto made = star::startPlugin<T>(loader, name, {},
                                   {&clock, star::makeLogger("myp-sim-node." + name), name});
  if (!made) throw std::runtime_error(made.message());
  return made.value();
}

class SimNode {
 public:
  SimNode() : priv_("~") {
    // Every parameter is checked before anything starts: a wrong one is named, never replaced
    // by its default in silence.
    param<std::string>("namespace", ns_, "/PRob2R", "a string");
    param<std::string>("joint_state_units", units_, "rad", "a string");
    if (units_ != "rad" && units_ != "deg")
      bad("joint_state_units", "must be rad or deg, not '" + units_ + "'");
    param("refuse_calls", refuse_, false, "true or false");
    param("fail_after", failAfter_, -1, "an integer");
    param("die_after", dieAfter_, -1, "an integer");
    if (failAfter_ < -1) bad("fail_after", "must be -1 (never) or a number of calls");
    if (dieAfter_ < -1) bad("die_after", "must be -1 (never) or a number of calls");
    param("delay", delay_, 0.0, "a number of seconds");
    if (!(delay_ >= 0 && delay_ <= 3600)) bad("delay", "must be 0..3600 s");
    param("read_delay", readDelay_, 0.0, "a number of seconds");
    if (!(readDelay_ >= 0 && readDelay_ <= 3600)) bad("read_delay", "must be 0..3600 s");
    param("quiet_states_after", quietStatesAfter_, -1, "an integer");
    if (quietStatesAfter_ < -1)
      bad("quiet_states_after", "must be -1 (never) or a number of joint_states messages");
    param("fail_path", failPath_, false, "true or false");
    param("freeze_path_after", freezePathAfter_, -1, "an integer");
    if (freezePathAfter_ < -1) bad("freeze_path_after", "must be -1 (never) or a number of cycles");
    param("rate", rate_, 100.0, "a number (Hz)");
    if (!(rate_ > 0 && rate_ <= 10000)) bad("rate", "must be > 0 and at most 10000 Hz");
    signs_ = numberList("joint_signs", std::vector<double>(6, 1.0));
    if (signs_.size() != 6)
      bad("joint_signs", "needs six values (one per joint), got " + std::to_string(signs_.size()));
    for (double sign : signs_)
      if (sign != 1.0 && sign != -1.0) bad("joint_signs", "every value must be 1 or -1");

    star::PluginLoader loader(star::PluginLoader::searchPathFromEnvironment());
    kinematics_ = loadPlugin<star::ArmKinematicsInterface>(loader, "arm_prob3_kinematics", clock_);
    arm_ = loadPlugin<star::ArmInterface>(loader, "arm_simulated", clock_);
    if (auto r = arm_->connect({kinematics_->jointNames(), kinematics_->limits()}); !r.ok())
      throw std::runtime_error(r.message);

    ros::NodeHandle nh(ns_);
    services_ = {
        nh.advertiseService("core/connect", &SimNode::onConnect, this),
        nh.advertiseService("core/calibrate", &SimNode::onCalibrate, this),
        nh.advertiseService("core/disconnect", &SimNode::onDisconnect, this),
        nh.advertiseService("core/stop", &SimNode::onStop, this),
        nh.advertiseService("core/pause", &SimNode::onAccept, this),
        nh.advertiseService("core/resume", &SimNode::onAccept, this),
        nh.advertiseService("core/hold", &SimNode::onAccept, this),
        nh.advertiseService("core/release", &SimNode::onAccept, this),
        nh.advertiseService("core/move_joint", &SimNode::onMoveJoint, this),
        nh.advertiseService("core/run_simple_path", &SimNode::onSimplePath, this),
        nh.advertiseService("core/get_status", &SimNode::onGetStatus, this),
        nh.advertiseService("core/read_actuator_position", &SimNode::onReadPosition, this),
        nh.advertiseService("core/is_motor_moving", &SimNode::onIsMoving, this),
        nh.advertiseService("core/forward_kinematics", &SimNode::onForwardKinematics, this)};
    jointStates_ = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
    // What move_joint received, in degrees as on the wire: for tests and for watching.
    received_ = priv_.advertise<fp_core_msgs::JointAngles>("received_move_joint", 100);
    calls_ = priv_.advertise<std_msgs::UInt64>("move_joint_calls", 100, true);
  }

  void run() {
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::Rate rate(rate_);
    std::printf("myp-sim-node: serving %s/core/* (%s on joint_states)\n", ns_.c_str(),
                units_.c_str());
    std::fflush(stdout);
    while (ros::ok()) {
      publishState();
      rate.sleep();
    }
    std::lock_guard<std::mutex> lock(mutex_);
    std::printf("myp-sim-node: ending after %d move_joint, %d stop, %d disconnect calls\n", moves_,
                stops_, disconnects_);
    std::fflush(stdout);
  }

 private:
  [[noreturn]] static void bad(const std::string& name, const std::string& why) {
    throw std::runtime_error("parameter ~" + name + ": " + why);
  }
  // ~name if it is set (then it must have the right type), `fallback` otherwise.
  template <class T>
  void param(const std::string& name, T& out, const T& fallback, const char* type) {
    if (!priv_.hasParam(name)) {
      out = fallback;
      return;
    }
    if (!priv_.getParam(name, out)) bad(name, std::string("must be ") + type);
  }

  // A list of numbers, from the parameter server (a list, set by rosparam or a launch file) or
  // from the command line, where roscpp stores `_x:=[1,-1]` as the string "[1,-1]" (it parses
  // no YAML): that string was once ignored in silence, the default used instead.
  std::vector<double> numberList(const std::string& name, const std::vector<double>& fallback) {
    if (!priv_.hasParam(name)) return fallback;
    const char* expected = "must be a list of numbers, e.g. [1,1,1,1,1,1]";
    XmlRpc::XmlRpcValue v;
    if (!priv_.getParam(name, v)) bad(name, expected);
    std::vector<double> out;
    if (v.getType() == XmlRpc::XmlRpcValue::TypeString) {
      std::string text = static_cast<std::string>(v);
      for (char& c : text)
        if (c == '[' || c == ']' || c == ',') c = ' ';
      std::istringstream is(text);
      for (std::string tok; is >> tok;) {
        size_t used = 0;
        double d = 0;
        try {
          d = std::stod(tok, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != tok.size() || !std::isfinite(d)) bad(name, expected);
        out.push_back(d);
      }
      return out;
    }
    if (v.getType() != XmlRpc::XmlRpcValue::TypeArray) bad(name, expected);
    for (int i = 0; i < v.size(); ++i) {
      if (v[i].getType() == XmlRpc::XmlRpcValue::TypeInt)
        out.push_back(static_cast<int>(v[i]));
      else if (v[i].getType() == XmlRpc::XmlRpcValue::TypeDouble)
        out.push_back(static_cast<double>(v[i]));
      else
        bad(name, expected);
    }
    return out;
  }

  // Fault injection common to every service; false = fail at the transport level.
  bool enter() {
    if (delay_ > 0) ros::WallDuration(delay_).sleep();
    return !refuse_;
  }
  // With the mutex held.
  void logCall(const char* service, int count) {
    std::printf("myp-sim-node: %s call %d (after %d move_joint calls)\n", service, count, moves_);
    std::fflush(stdout);
  }
  template <class Res>
  bool answer(Res& res, bool ok, const std::string& message) {
    res.success = ok;
    res.message = message;
    return true;
  }

  bool onConnect(fp_core_msgs::Initialize::Request& req, fp_core_msgs::Initialize::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    connected_ = true;
    status_ = GetStatus::Response::READY;
    return answer(res, true, "connected: " + req.robot_kind + " / " + req.robot_name);
  }
  bool onCalibrate(fp_core_msgs::Calibrate::Request&, fp_core_msgs::Calibrate::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    return answer(res, connected_, connected_ ? "calibrated" : "not connected");
  }
  bool onDisconnect(fp_core_msgs::RequestData::Request&, fp_core_msgs::RequestData::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    logCall("core/disconnect", ++disconnects_);
    connected_ = false;
    status_ = GetStatus::Response::DISCONNECT;
    return answer(res, true, "disconnected");
  }
  bool onStop(fp_core_msgs::RequestData::Request&, fp_core_msgs::RequestData::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    logCall("core/stop", ++stops_);
    arm_->stop();
    path_.clear();
    pathIndex_ = 0;
    if (connected_) status_ = GetStatus::Response::STOP;
    return answer(res, true, "stopped");
  }
  bool onAccept(fp_core_msgs::RequestData::Request&, fp_core_msgs::RequestData::Response& res) {
    if (!enter()) return false;
    return answer(res, true, "ok");
  }
  bool onMoveJoint(fp_core_msgs::MoveJoint::Request& req, fp_core_msgs::MoveJoint::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    ++moves_;
    std_msgs::UInt64 count;
    count.data = uint64_t(moves_);
    calls_.publish(count);  // every move_joint call, accepted or not
    if (dieAfter_ >= 0 && moves_ > dieAfter_) {
      std::fprintf(stderr, "myp-sim-node: dying after %d move_joint calls (fault injection)\n",
                   dieAfter_);
      std::_Exit(1);
    }
    if (failAfter_ >= 0 && moves_ > failAfter_) return answer(res, false, "fault injection");
    if (!connected_ || status_ == GetStatus::Response::DISCONNECT)
      return answer(res, false, "not connected");
    if (req.relative) return answer(res, false, "relative moves are not simulated");
    if (req.actuator_ids.size() != req.position.size()) return answer(res, false, "size mismatch");
    std::vector<double> target = current();
    for (size_t i = 0; i < req.actuator_ids.size(); ++i) {
      const int64_t id = req.actuator_ids[i];
      if (id < 1 || id > 6) return answer(res, false, "actuator id " + std::to_string(id));
      target[size_t(id - 1)] = signs_[size_t(id - 1)] * req.position[i] / kDeg;
    }
    fp_core_msgs::JointAngles seen;
    for (double d : req.position) seen.positions.push_back(float(d));
    received_.publish(seen);
    // Feed-forward from consecutive targets, as the simulated arm expects.
    const ros::WallTime now = ros::WallTime::now();
    std::vector<double> velocity(6, 0.0);
    const double dt = (now - lastMove_).toSec();
    // Over the averaged call period: one call that comes early or late (a loaded machine)
    // would make the velocity of that step wrong by the same factor.
    if (!lastTarget_.empty() && dt > 1e-4 && dt < 0.2) {
      movePeriod_ += 0.2 * (dt - movePeriod_);
      for (size_t j = 0; j < 6; ++j) velocity[j] = (target[j] - lastTarget_[j]) / movePeriod_;
    }
    lastTarget_ = target;
    lastMove_ = now;
    const star::ArmResult r =
        arm_->sendJointSetpoint(target, velocity, std::vector<double>(target.size(), 0.0));
    if (r.ok()) status_ = GetStatus::Response::RUN;
    return answer(res, r.ok(), r.ok() ? "moving" : r.message);
  }
  // The path is run by the node's loop: a reference moves from pose to pose, each at its
  // speed (deg/s of the fastest joint), and the simulated arm follows it.
  bool onSimplePath(fp_core_msgs::SimplePath::Request& req,
                    fp_core_msgs::SimplePath::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    if (!connected_) return answer(res, false, "not connected");
    if (failPath_) return answer(res, false, "fault injection");
    if (req.path_poses.empty() || req.velocity.size() != req.path_poses.size())
      return answer(res, false, "path_poses and velocity must have the same, non-zero size");
    path_.clear();
    pathSpeed_.clear();
    for (size_t i = 0; i < req.path_poses.size(); ++i) {
      const auto& p = req.path_poses[i].positions;
      if (p.size() != 6) return answer(res, false, "a path pose needs 6 angles");
      std::vector<double> q(6);
      for (size_t j = 0; j < 6; ++j) q[j] = signs_[j] * double(p[j]) / kDeg;
      path_.push_back(q);
      pathSpeed_.push_back(std::max(1e-3, double(req.velocity[i]) / kDeg));
    }
    reference_ = current();
    pathIndex_ = 0;
    status_ = GetStatus::Response::RUN;
    return answer(res, true, "running path of " + std::to_string(path_.size()) + " poses");
  }

  // Called by the loop with the mutex held: one tick of the path.
  void stepPath(double dt) {
    if (pathIndex_ >= path_.size()) return;
    if (freezePathAfter_ >= 0 && pathTicks_++ >= freezePathAfter_) return;
    double budget = pathSpeed_[pathIndex_] * dt;  // rad the fastest joint may move this tick
    std::vector<double> velocity(6, 0.0);
    while (pathIndex_ < path_.size() && budget > 0) {
      const auto& goal = path_[pathIndex_];
      double far = 0;
      for (size_t j = 0; j < 6; ++j) far = std::max(far, std::fabs(goal[j] - reference_[j]));
      if (far <= budget) {
        reference_ = goal;
        budget -= far;
        if (++pathIndex_ < path_.size())
          budget *= pathSpeed_[pathIndex_] / pathSpeed_[pathIndex_ - 1];
        continue;
      }
      for (size_t j = 0; j < 6; ++j) {
        const double step = (goal[j] - reference_[j]) * budget / far;
        reference_[j] += step;
        velocity[j] = step / dt;
      }
      budget = 0;
    }
    // The robot's controller takes no acceleration from a path: none is fed forward.
    arm_->sendJointSetpoint(reference_, velocity, std::vector<double>(6, 0.0));
  }
  bool onGetStatus(GetStatus::Request&, GetStatus::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    // Moving under move_joint(block=false) still accepts commands: READY.
    res.status = status_ == uint32_t(GetStatus::Response::RUN)
                     ? uint32_t(GetStatus::Response::READY)
                     : status_;
    return answer(res, true, "");
  }
  bool onReadPosition(fp_core_msgs::GetListFloat::Request&,
                      fp_core_msgs::GetListFloat::Response& res) {
    if (!enter()) return false;
    if (readDelay_ > 0) ros::WallDuration(readDelay_).sleep();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!connected_) return answer(res, false, "not connected");
    for (size_t j = 0; j < 6; ++j) res.values.push_back(signs_[j] * current()[j] * kDeg);
    return answer(res, true, "");
  }
  bool onIsMoving(fp_core_msgs::IsMotorMoving::Request& req,
                  fp_core_msgs::IsMotorMoving::Response& res) {
    if (!enter()) return false;
    std::lock_guard<std::mutex> lock(mutex_);
    star::manipulation_msgs::JointState s;
    arm_->readJointState(s);
    for (int64_t id : req.actuator_ids)
      res.moving.push_back(id >= 1 && id <= 6 && std::fabs(s.velocities[size_t(id - 1)]) > 1e-3);
    return answer(res, true, "");
  }
  bool onForwardKinematics(fp_core_msgs::ForwardKinematics::Request&,
                           fp_core_msgs::ForwardKinematics::Response& res) {
    if (!enter()) return false;
    return answer(res, false, "forward_kinematics is not simulated");
  }

  std::vector<double> current() {
    star::manipulation_msgs::JointState s;
    arm_->readJointState(s);
    return s.positions;
  }

  void publishState() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!connected_) return;  // the robot publishes only after connect
    stepPath(1.0 / rate_);
    star::manipulation_msgs::JointState s;
    if (!arm_->readJointState(s).ok()) return;
    sensor_msgs::JointState m;
    m.header.stamp = ros::Time::now();
    const double unit = units_ == "deg" ? kDeg : 1.0;
    for (size_t j = 0; j < 6; ++j) {
      m.name.push_back("joint" + std::to_string(j + 1));
      m.position.push_back(signs_[j] * s.positions[j] * unit);
      m.velocity.push_back(signs_[j] * s.velocities[j] * unit);
    }
    // Gone quiet (a robot whose state publisher died while its services still answer): the
    // arm still moves, only joint_states stops.
    if (quietStatesAfter_ >= 0 && statesPublished_ >= quietStatesAfter_) return;
    ++statesPublished_;
    jointStates_.publish(m);
  }

  ros::NodeHandle priv_;
  std::string ns_, units_;
  bool refuse_ = false;
  bool failPath_ = false;
  int freezePathAfter_ = -1, pathTicks_ = 0;
  int quietStatesAfter_ = -1, statesPublished_ = 0;
  int failAfter_ = -1, dieAfter_ = -1, moves_ = 0, stops_ = 0, disconnects_ = 0;
  double delay_ = 0, readDelay_ = 0, rate_ = 100;
  std::vector<double> signs_;
  star::RealtimeClock clock_;
  std::shared_ptr<star::ArmKinematicsInterface> kinematics_;
  std::shared_ptr<star::ArmInterface> arm_;
  std::vector<ros::ServiceServer> services_;
  ros::Publisher jointStates_, received_, calls_;
  std::mutex mutex_;
  bool connected_ = false;
  uint32_t status_ = GetStatus::Response::CONNECT;
  std::vector<double> lastTarget_;
  std::vector<std::vector<double>> path_;
  std::vector<double> pathSpeed_, reference_;
  size_t pathIndex_ = 0;
  ros::WallTime lastMove_;
  double movePeriod_ = 0.01;  // s, the averaged time between move_joint calls
};

}  // namespace

int main(int argc, char** argv) {
  // roscpp ends the process (ROS_BREAK) on a missing or malformed master URI: check it first,
  // where roscpp takes it from (a __master:= argument before ROS_MASTER_URI).
  std::string master, from = "argument __master";
  for (int i = 1; i < argc; ++i)
    if (std::string a = argv[i]; a.rfind("__master:=", 0) == 0) master = a.substr(10);
  if (master.empty()) {
    from = "environment variable ROS_MASTER_URI";
    const char* env = std::getenv("ROS_MASTER_URI");
    if (!env) {
      std::fprintf(stderr, "myp-sim-node: no ROS master: set %s (e.g. http://localhost:11311)\n",
                   from.c_str());
      return 2;
    }
    master = env;
  }
  if (const star::Status bad = star::ros_master::checkMasterUri(master); !bad) {
    std::fprintf(stderr, "myp-sim-node: %s: %s\n", from.c_str(), bad.message().c_str());
    return 2;
  }
  ros::init(argc, argv, "myp_sim_node");
  // roscpp waits for its master without end, retrying (also when what answers at that address
  // is no ROS master): a node that cannot start says so and ends instead.
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() >= until) {
      std::fprintf(stderr, "myp-sim-node: no ROS master answers at %s (%s; waited 10 s)\n",
                   ros::master::getURI().c_str(), from.c_str());
      return 2;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  try {
    SimNode node;
    node.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "myp-sim-node: %s\n", e.what());
    return 1;
  }
  return 0;
}
