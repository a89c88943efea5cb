// PluginArmProb3Ros: the ArmInterface over roscpp to the P-Rob 3's onboard node (myP), see
// docs/ros.md ("The robot's node"). Degrees and actuator ids 1..6 on the wire; each joint's sign
// and offset between myP and the URDF are properties. Any failed call (success false, no answer
// within the timeout, the service or the master gone) is an error the driver sees.
//
// Stop has a way of its own to the robot: its own service connection, made at connect (so that
// it needs no master later: a master that died or restarted does not keep a stop from the node),
// on its own thread (a call that never returned blocks only itself), retried until the node
// acknowledges it or is known gone. Setpoints (move_joint) go on a thread of their own too and
// the control loop never waits for them: one unanswered for SetpointDeadlinePeriods driver
// periods is a fault, and the driver stops the arm.
#include <fp_core_msgs/Calibrate.h>
#include <fp_core_msgs/GetListFloat.h>
#include <fp_core_msgs/GetStatus.h>
#include <fp_core_msgs/Initialize.h>
#include <fp_core_msgs/MoveJoint.h>
#include <fp_core_msgs/RequestData.h>
#include <fp_core_msgs/SimplePath.h>
#include <ros/network.h>
#include <sensor_msgs/JointState.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstdlib>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "RosSession.hpp"
#include "star/ArmInterface.hpp"
#include "star/Plugin.hpp"
#include "star/ros/MasterUri.hpp"

namespace star {

namespace {
constexpr double kDeg = 180.0 / M_PI;

const char* statusName(uint32_t s) {
  static const char* names[] = {"NONE",   "CONNECT",   "DISCONNECT", "READY",  "STOP",
                                "ERROR",  "BUSY",      "RUN",        "PAUSE",  "RELEASE",
                                "RECORD", "CALIBRATE", "PROCESS",    "CHARGE", "LISTEN"};
  return s < 15 ? names[s] : "UNKNOWN";
}

// The persistent client for `service` kept in `clients`, made again once its connection broke
// (one TCP connection per service, no master lookup per call).
template <class Srv>
ros::ServiceClient persistentClient(ros::NodeHandle& nh,
                                    std::map<std::string, ros::ServiceClient>& clients,
                                    const std::string& service) {
  const std::string name = nh.resolveName(service);
  auto it = clients.find(name);
  if (it == clients.end() || !it->second.isValid())
    it = clients.insert_or_assign(name, nh.serviceClient<Srv>(service, true)).first;
  return it->second;
}
}  // namespace

class PluginArmProb3Ros final : public ArmInterface {
 public:
  PluginArmProb3Ros() {
    for (PropertyBase* p : std::initializer_list<PropertyBase*>{
             &masterUri_, &namespace_, &robotKind_, &robotName_, &calibrate_, &signs_, &offsets_,
             &stateUnits_, &streamMode_, &callTimeout_, &stateTimeout_, &masterCheck_,
             &stopRetryTime_, &setpointDeadline_})
      properties().add(*p);
  }

  ArmResult connect(const ArmDescription& arm) override {
    const size_t n = arm.jointNames.size();
    if (signs_().size() != n || offsets_().size() != n)
      return fail(ArmResult::Code::Refused,
                  "JointSigns and JointOffsets need " + std::to_string(n) + " values each");
    for (double s : signs_())
      if (s != 1.0 && s != -1.0)
        return fail(ArmResult::Code::Refused, "JointSigns must be 1 or -1");
    arm_ = arm;
    // A call of the last session that never came back holds the old caller's thread: this
    // session gets a fresh one (the old one owns its state and ends on its own).
    if (caller_->broken()) caller_ = std::make_unique<ros_bridge::TimedCaller>();
    nh_ = std::make_unique<ros::NodeHandle>(namespace_());
    // One driver per robot: the robot's node serves any caller, so a second driver would
    // command the same arm. The lease on the master says who drives it.
    if (ArmResult r = takeLease(); !r.ok()) return r;
    ArmResult r = connectRobot();
    if (!r.ok()) releaseLease();
    return r;
  }

  ArmResult connectRobot() {
    if (!ros::service::waitForService(nh_->resolveName("core/connect"),
                                      int32_t(callTimeout_() * 1000)))
      return fail(ArmResult::Code::NotConnected, "service " + nh_->resolveName("core/connect") +
                                                     " is not offered (is the "
                                                     "robot's node running, and Namespace right?)");
    fp_core_msgs::Initialize init;
    init.request.robot_kind = robotKind_();
    init.request.robot_name = robotName_();
    if (ArmResult r = call("core/connect", init); !r.ok()) return r;
    if (calibrate_()) {
      fp_core_msgs::Calibrate cal;
      if (ArmResult r = call("core/calibrate", cal); !r.ok()) return r;
    }
    fp_core_msgs::GetStatus status;
    if (ArmResult r = call("core/get_status", status); !r.ok()) return r;
    if (status.response.status != fp_core_msgs::GetStatus::Response::READY)
      return fail(ArmResult::Code::Refused, std::string("after connect the robot is ") +
                                                statusName(status.response.status) + ", not READY");
    jointStates_ = nh_->subscribe<sensor_msgs::JointState>(
        "joint_states", 1, [this](const sensor_msgs::JointState::ConstPtr& m) { onState(*m); });
    // roscpp keeps its open connections when the master dies, so nothing would fail until a new
    // one is needed: watch the master, and report its loss at the next read.
    masterAlive_ = true;
    masterWatch_ = nh_->createWallTimer(
        ros::WallDuration(masterCheck_()),
        [this](const ros::WallTimerEvent&) { masterAlive_ = ros::master::check(); });
    spinner_ = std::make_unique<ros::AsyncSpinner>(1);
    spinner_->start();
    // The robot publishes joint_states once connected: the first one (within StateTimeout)
    // is checked before anything can move, so that wrong units are refused at connect.
    {
      std::unique_lock<std::mutex> lock(stateMutex_);
      if (stateCv_.wait_for(lock, std::chrono::duration<double>(stateTimeout_()),
                            [this] { return haveState_; })) {
        std::vector<double> q(arm_.jointNames.size());
        for (size_t j = 0; j < q.size(); ++j) q[j] = toUrdf(j, statePositions_[j]);
        lock.unlock();
        if (ArmResult r = checkStateUnits(q); !r.ok()) {
          fp_core_msgs::RequestData disconnect;
          call("core/disconnect", disconnect);
          return r;
        }
      }
    }
    // The robot may still run a path of an earlier session: it is stopped before anything
    // moves, and that call makes the stop's own connection, which later stops need.
    stopLine_ = std::make_unique<StopLine>();
    sentSinceStop_ = true;
    connected_ = true;
    if (ArmResult r = stop(); !r.ok()) {
      connected_ = false;
      return fail(r.code, "the first stop at connect: " + r.message);
    }
    setpoints_.reset();
    status_ = ArmStatusCode::Ready;
    if (logger()) logger()->info("connected to {} (READY)", nh_->resolveName("core"));
    return ArmResult::success();
  }

  ArmResult readJointState(manipulation_msgs::JointState& state) override {
    if (!connected_) return fail(ArmResult::Code::NotConnected, "not connected");
    if (!masterAlive_)
      return fail(ArmResult::Code::CommunicationError,
                  "the ROS master at " + ros::master::getURI() + " is gone");
    const size_t n = arm_.jointNames.size();
    state.positions.resize(n);
    state.velocities.assign(n, 0.0);
    {
      std::lock_guard<std::mutex> lock(stateMutex_);
      const double age =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - lastState_).count();
      if (haveState_ && age <= stateTimeout_()) {
        for (size_t j = 0; j < n; ++j) {
          state.positions[j] = toUrdf(j, statePositions_[j]);
          state.velocities[j] = signs_()[j] * stateVelocities_[j];
        }
        if (ArmResult r = checkStateUnits(state.positions); !r.ok()) return r;
        state.names = arm_.jointNames;
        state.stamp = toSeconds(clock().now());
        return ArmResult::success();
      }
    }
    // No joint_states within StateTimeout: ask the robot directly (degrees), but the control
    // loop waits for the answer no longer than for a setpoint's (SetpointDeadlinePeriods): a
    // node that is slow as well as quiet is a fault that stops the arm, not a loop running at
    // the node's pace.
    fp_core_msgs::GetListFloat read;
    if (ArmResult r = call("core/read_actuator_position", read, loopDeadline()); !r.ok()) {
      if (r.code == ArmResult::Code::Timeout)
        return fail(r.code, "joint_states is older than StateTimeout (" +
                                std::to_string(stateTimeout_()) +
                                " s) and core/read_actuator_position did not answer within " +
                                std::to_string(loopDeadline().count()) +
                                " ms (SetpointDeadlinePeriods): " + r.message);
      return r;
    }
    if (read.response.values.size() < n)
      return fail(ArmResult::Code::CommunicationError,
                  "read_actuator_position gave " + std::to_string(read.response.values.size()) +
                      " values, the arm has " + std::to_string(n));
    for (size_t j = 0; j < n; ++j) state.positions[j] = toUrdf(j, read.response.values[j] / kDeg);
    state.names = arm_.jointNames;
    state.stamp = toSeconds(clock().now());
    return ArmResult::success();
  }

  // move_joint takes positions, with one speed and one acceleration limit for all joints: the
  // accelerations (as the per-joint velocities) only inform those, they are not sent.
  ArmResult sendJointSetpoint(const std::vector<double>& positions,
                              const std::vector<double>& velocities,
                              const std::vector<double>& /*accelerations*/) override {
    if (!connected_) return fail(ArmResult::Code::NotConnected, "not connected");
    const size_t n = arm_.jointNames.size();
    if (JointLimitCheck c = checkJointLimits(arm_.limits, positions); !c.ok())
      return fail(ArmResult::Code::InvalidSetpoint, "setpoint " + describe(c, arm_.limits));
    if (JointLimitCheck c = checkJointValues(velocities, n); !c.ok())
      return fail(ArmResult::Code::InvalidSetpoint, "setpoint velocities: " + describe(c));
    // The robot runs the path startTrajectory sent: the driver watches it against this setpoint
    // (its tracking check), nothing goes to the robot.
    if (pathRunning_) return ArmResult::success();
    fp_core_msgs::MoveJoint mj;
    double speed = 1.0, acceleration = 0;  // deg/s, deg/s^2: one value for all joints
    for (size_t j = 0; j < n; ++j) {
      mj.request.actuator_ids.push_back(int64_t(j + 1));
      mj.request.position.push_back(toMyp(j, positions[j]) * kDeg);
      speed = std::max(speed, std::fabs(velocities[j]) * kDeg);
      acceleration = std::max(acceleration, arm_.limits.maxAcceleration[j] * kDeg);
    }
    mj.request.velocity = speed;
    mj.request.acceleration = acceleration;
    mj.request.block = false;
    mj.request.relative = false;
    sentSinceStop_ = true;  // a call that timed out may still have reached the robot
    if (Status s = postSetpoint(std::move(mj)); !s)
      return fail(s.message().find("no answer for") != std::string::npos ? ArmResult::Code::Timeout
                                                                         : ArmResult::Code::Refused,
                  s.message());
    status_ = ArmStatusCode::Moving;
    return ArmResult::success();
  }

  // Brakes; the session and the lease stay (disconnect lets them go).
  // A stop after a stop with nothing sent in between is not repeated: the robot already brakes.
  ArmResult stop() override {
    pathRunning_ = false;
    if (!connected_ || !sentSinceStop_ || !stopLine_) return ArmResult::success();
    // A setpoint still on its way may reach the robot after the stop: none is started from now
    // on, and if one was in flight the robot is told to stop again once it has come back.
    const auto callTimeout = std::chrono::milliseconds(int64_t(callTimeout_() * 1000));
    const bool setpointInFlight = setpoints_.cancelAndWait(std::chrono::milliseconds(0));
    ArmResult r = stopLine_->call("core/stop", *this);
    if (r.ok() && setpointInFlight && setpoints_.cancelAndWait(callTimeout))
      r = stopLine_->call("core/stop", *this);
    if (r.ok()) {
      status_ = ArmStatusCode::Stopped;
      sentSinceStop_ = false;
    }
    return r;
  }

  void disconnect() override {
    if (connected_) {
      stop();
      if (ArmResult d = stopLine_ ? stopLine_->call("core/disconnect", *this)
                                  : ArmResult::failure(ArmResult::Code::NotConnected, "no line");
          !d.ok() && logger())
        logger()->warn("disconnect: {}", d.message);
    }
    connected_ = false;
    pathRunning_ = false;
    releaseLease();
    status_ = ArmStatusCode::Disconnected;
  }

  ArmStatusCode status() const override { return status_; }

  // In StreamMode run_simple_path the whole trajectory goes as one run_simple_path(block=false):
  // poses in degrees, and for each the speed (deg/s, the fastest joint) that reaches it on time
  // from the previous one. In move_joint mode each setpoint goes on its own.
  ArmResult startTrajectory(const manipulation_msgs::JointTrajectory& t) override {
    if (!connected_) return fail(ArmResult::Code::NotConnected, "not connected");
    pathRunning_ = false;
    if (streamMode_() != "run_simple_path") return ArmResult::success();
    const size_t n = arm_.jointNames.size();
    fp_core_msgs::SimplePath sp;
    double acceleration = 0;
    for (size_t j = 0; j < n; ++j)
      acceleration = std::max(acceleration, arm_.limits.maxAcceleration[j] * kDeg);
    for (size_t i = 0; i < t.points.size(); ++i) {
      const auto& p = t.points[i];
      if (p.positions.size() != n)
        return fail(ArmResult::Code::InvalidSetpoint, "trajectory point has the wrong size");
      fp_core_msgs::JointAngles pose;
      double speed = 1.0;
      for (size_t j = 0; j < n; ++j) {
        pose.positions.push_back(float(toMyp(j, p.positions[j]) * kDeg));
        if (i > 0) {
          const double dt = p.time_from_start - t.points[i - 1].time_from_start;
          speed = std::max(speed, std::fabs(p.positions[j] - t.points[i - 1].positions[j]) /
                                      std::max(dt, 1e-6) * kDeg);
        }
      }
      sp.request.path_poses.push_back(pose);
      sp.request.velocity.push_back(float(speed));
      sp.request.acceleration.push_back(float(acceleration));
    }
    sp.request.block = false;
    sentSinceStop_ = true;
    if (ArmResult r = call("core/run_simple_path", sp); !r.ok()) return r;
    status_ = ArmStatusCode::Moving;
    pathRunning_ = true;
    return ArmResult::success();
  }

  void cleanupHook() override {
    disconnect();
    stopLine_.reset();
    if (spinner_) spinner_->stop();
    jointStates_.shutdown();
    masterWatch_.stop();
    clients_.clear();
    spinner_.reset();
    nh_.reset();
  }

 protected:
  Status configureHook() override {
    // The robot moves in real time; on a simulated clock the driver would race through its
    // periods, streaming setpoints far faster than the arm can follow.
    if (!clock().isRealTime())
      return Status::Failure(std::string("the robot's node runs in real time: the ") +
                             clock().name() + " clock cannot drive it (use --clock realtime)");
    const char* env = std::getenv("ROS_MASTER_URI");
    const std::string master = !masterUri_().empty() ? masterUri_() : (env ? env : "");
    if (master.empty()) return Status::Failure("no ROS master: set MasterUri or ROS_MASTER_URI");
    if (const Status bad = ros_master::checkMasterUri(master); !bad)
      return bad.prefixed(!masterUri_().empty() ? "property MasterUri"
                                                : "environment variable ROS_MASTER_URI");
    return ros_bridge::startRos("star_arm_bridge", master);
  }

 private:
  // Stop's and disconnect's own way to the robot (the file's head comment says why): a client
  // per service, persistent (its connection, once made, needs no master), and a caller thread.
  // A call that never came back leaves its caller and its client to the stuck thread: the next
  // attempt makes new ones. Each call is tried again until the node acknowledges it, refuses
  // it (it answered: no retry helps), or StopRetryTime has passed.
  struct StopLine {
    std::unique_ptr<ros_bridge::TimedCaller> caller = std::make_unique<ros_bridge::TimedCaller>();
    std::map<std::string, ros::ServiceClient> clients;

    ArmResult call(const std::string& service, PluginArmProb3Ros& arm) {
      const auto until = std::chrono::steady_clock::now() +
                         std::chrono::milliseconds(int64_t(arm.stopRetryTime_() * 1000));
      int fastFailures = 0;
      for (int attempt = 1;; ++attempt) {
        const ArmResult r = once(service, arm);
        if (r.ok() || r.code == ArmResult::Code::Refused) {
          if (r.ok() && attempt > 1 && arm.logger())
            arm.logger()->warn("{} acknowledged at attempt {}", service, attempt);
          return r;
        }
        // A call that fails at once (nothing listens at the node's address, or no master to
        // look it up) twice in a row: the node is known gone, or not to be found. Only one
        // that goes unanswered (a node that stalls) is worth waiting for.
        fastFailures = r.code == ArmResult::Code::Timeout ? 0 : fastFailures + 1;
        if (fastFailures >= 2)
          return ArmResult::failure(r.code, service +
                                                " not delivered: the robot's node cannot be "
                                                "reached (" +
                                                r.message + ")");
        if (std::chrono::steady_clock::now() >= until)
          return ArmResult::failure(r.code, service + " not acknowledged within StopRetryTime (" +
                                                std::to_string(arm.stopRetryTime_()) + " s, " +
                                                std::to_string(attempt) +
                                                " attempts): " + r.message);
        if (arm.logger() && (attempt == 1 || attempt % 20 == 0))  // not 20 lines a second
          arm.logger()->warn("{} attempt {} failed ({}); trying again until StopRetryTime", service,
                             attempt, r.message);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }

    ArmResult once(const std::string& service, PluginArmProb3Ros& arm) {
      if (caller->broken()) {  // its thread is stuck in an earlier call: a fresh one
        caller = std::make_unique<ros_bridge::TimedCaller>();
        clients.clear();
      }
      const std::string name = arm.nh_->resolveName(service);
      ros::ServiceClient client =
          persistentClient<fp_core_msgs::RequestData>(*arm.nh_, clients, service);
      auto box = std::make_shared<fp_core_msgs::RequestData>();
      const Status s =
          caller->run(name, std::chrono::milliseconds(int64_t(arm.callTimeout_() * 1000)),
                      [box, client]() mutable { return client.call(*box); });
      if (!s) {
        clients.erase(name);  // a broken connection is made again on the next attempt
        return ArmResult::failure(
            caller->broken() ? ArmResult::Code::Timeout : ArmResult::Code::CommunicationError,
            s.message());
      }
      if (!box->response.success)
        return ArmResult::failure(ArmResult::Code::Refused,
                                  name + " answered success=false: " + box->response.message);
      return ArmResult::success();
    }
  };

  // The longest the control loop lets a call to the robot go unanswered.
  std::chrono::milliseconds loopDeadline() const {
    return std::chrono::milliseconds(int64_t(1000 * arm_.setpointPeriod_s * setpointDeadline_()) +
                                     1);
  }

  // move_joint on the setpoint thread: the control loop hands it over and goes on.
  Status postSetpoint(fp_core_msgs::MoveJoint mj) {
    const std::string name = nh_->resolveName("core/move_joint");
    ros::ServiceClient client =
        persistentClient<fp_core_msgs::MoveJoint>(*nh_, clients_, "core/move_joint");
    auto box = std::make_shared<fp_core_msgs::MoveJoint>(std::move(mj));
    const auto deadline = loopDeadline();
    return setpoints_.post(
        name,
        [box, client]() mutable -> std::string {
          if (!client.call(*box)) return "the call failed (service gone?)";
          if (!box->response.success) return "answered success=false: " + box->response.message;
          return {};
        },
        deadline);
  }

  // The lease: a parameter <Namespace>/star_driver_lease on the master holding the driving
  // node's name. A lease whose node no longer answers (killed, even with SIGKILL, which leaves
  // its registrations on the master) is taken over.
  std::string leaseKey() const { return nh_->resolveName("star_driver_lease"); }

  ArmResult takeLease() {
    const std::string key = leaseKey(), me = ros::this_node::getName();
    std::string holder;
    if (ros::param::get(key, holder) && !holder.empty() && holder != me) {
      std::string why;
      if (nodeAnswers(holder, why))
        return fail(ArmResult::Code::Refused,
                    "another driver holds the robot at " + nh_->resolveName("core") + ": node " +
                        holder + " (lease " + key +
                        " on the ROS master); one driver at a time: stop that one first");
      if (logger()) logger()->warn("taking over the lease {} of {}: {}", key, holder, why);
    }
    ros::param::set(key, me);
    // Two drivers starting at the same moment may both have found it free: the later write
    // wins, and the one that reads back another name after a moment gives way.
    ros::WallDuration(0.1).sleep();
    std::string now;
    if (!ros::param::get(key, now) || now != me)
      return fail(ArmResult::Code::Refused, "another driver took the robot at " +
                                                nh_->resolveName("core") +
                                                " at the same time: "
                                                "node " +
                                                now + " (lease " + key + ")");
    leaseHeld_ = true;
    return ArmResult::success();
  }

  void releaseLease() {
    if (!leaseHeld_ || !nh_) return;
    leaseHeld_ = false;
    std::string holder;
    const std::string key = leaseKey();
    if (ros::param::get(key, holder) && holder == ros::this_node::getName()) ros::param::del(key);
  }

  // Whether node `name` is registered on the master and its XML-RPC server answers.
  bool nodeAnswers(const std::string& name, std::string& why) {
    XmlRpc::XmlRpcValue request, response, payload;
    request[0] = ros::this_node::getName();
    request[1] = name;
    if (!ros::master::execute("lookupNode", request, response, payload, false)) {
      why = "it is not registered on the master";
      return false;
    }
    std::string host;
    uint32_t port = 0;
    if (payload.getType() != XmlRpc::XmlRpcValue::TypeString ||
        !ros::network::splitURI(std::string(payload), host, port)) {
      why = "the master gives no usable address for it";
      return false;
    }
    // getPid on its own server, bounded by CallTimeout (the probe's thread owns its state).
    auto client = std::make_shared<XmlRpc::XmlRpcClient>(host.c_str(), int(port), "/");
    auto result = std::make_shared<XmlRpc::XmlRpcValue>();
    XmlRpc::XmlRpcValue params;
    params[0] = ros::this_node::getName();
    ros_bridge::TimedCaller probe;
    const Status s =
        probe.run("getPid of " + name, std::chrono::milliseconds(int64_t(callTimeout_() * 1000)),
                  [client, result, params] {
                    return client->execute("getPid", params, *result) && !client->isFault();
                  });
    if (!s) {
      why = "it is registered at " + std::string(payload) + " but does not answer (" + s.message() +
            ")";
      return false;
    }
    return true;
  }

  // Measured joints far outside the limits are no state to move from; in radians where the
  // values read as degrees would fit, it is a unit mismatch, and the message says so.
  ArmResult checkStateUnits(const std::vector<double>& q) {
    constexpr double kFar = 0.5;  // rad beyond a limit: no calibration error is that large
    for (size_t j = 0; j < q.size(); ++j) {
      const double lo = arm_.limits.lower[j], hi = arm_.limits.upper[j];
      if (q[j] >= lo - kFar && q[j] <= hi + kFar) continue;
      std::ostringstream os;
      os << "joint_states: joint " << j + 1 << " = " << q[j] << " rad is far outside its limits ["
         << lo << ", " << hi << "]";
      bool allFitAsDegrees = stateUnits_() == "rad";
      for (size_t i = 0; i < q.size() && allFitAsDegrees; ++i) {
        const double asRad = toUrdf(i, signs_()[i] * (q[i] - offsets_()[i]) / kDeg);
        allFitAsDegrees = asRad >= arm_.limits.lower[i] && asRad <= arm_.limits.upper[i];
      }
      if (allFitAsDegrees)
        os << ": probably a unit mismatch, the values read as degrees fit the limits "
              "(JointStateUnits is rad; set JointStateUnits=deg if the node publishes degrees)";
      else
        os << " (JointStateUnits is " << stateUnits_()
           << "; check it, JointSigns and JointOffsets)";
      return fail(ArmResult::Code::CommunicationError, os.str());
    }
    return ArmResult::success();
  }

  // myP joint angle (rad) = sign * (URDF angle - offset).
  double toMyp(size_t j, double urdf) const { return signs_()[j] * (urdf - offsets_()[j]); }
  double toUrdf(size_t j, double myp) const { return signs_()[j] * myp + offsets_()[j]; }

  void onState(const sensor_msgs::JointState& m) {
    const size_t n = arm_.jointNames.size();
    if (m.position.size() < n) return;  // not ours to use; the fallback read takes over
    const double unit = stateUnits_() == "deg" ? 1.0 / kDeg : 1.0;
    std::lock_guard<std::mutex> lock(stateMutex_);
    statePositions_.assign(m.position.begin(), m.position.begin() + long(n));
    stateVelocities_.assign(n, 0.0);
    for (size_t j = 0; j < n; ++j) {
      statePositions_[j] *= unit;
      if (m.velocity.size() >= n) stateVelocities_[j] = m.velocity[j] * unit;
    }
    lastState_ = std::chrono::steady_clock::now();
    haveState_ = true;
    stateCv_.notify_all();
  }

  // A persistent client per service (persistentClient); the call runs on the TimedCaller with
  // everything it touches owned by the task, since a call that times out keeps running there.
  template <class Srv>
  ArmResult call(const std::string& service, Srv& srv) {
    return call(service, srv, std::chrono::milliseconds(int64_t(callTimeout_() * 1000)));
  }
  template <class Srv>
  ArmResult call(const std::string& service, Srv& srv, std::chrono::milliseconds timeout) {
    const std::string name = nh_->resolveName(service);
    ros::ServiceClient client = persistentClient<Srv>(*nh_, clients_, service);
    auto box = std::make_shared<Srv>(srv);
    auto answered = std::make_shared<std::atomic<bool>>(false);
    Status s = caller_->run(name, timeout, [box, answered, client]() mutable {
      const bool ok = client.call(*box);
      answered->store(ok);
      return ok;
    });
    if (!s) {
      clients_.erase(name);
      return fail(answered->load() ? ArmResult::Code::CommunicationError : ArmResult::Code::Timeout,
                  s.message());
    }
    srv = *box;
    if (!srv.response.success)
      return fail(ArmResult::Code::Refused,
                  name + " answered success=false: " + srv.response.message);
    return ArmResult::success();
  }

  ArmResult fail(ArmResult::Code c, const std::string& why) {
    status_ = ArmStatusCode::Fault;
    return ArmResult::failure(c, why);
  }

  VProperty<std::string> masterUri_{"MasterUri", "", "",
                                    "the robot's ROS master (empty: ROS_MASTER_URI)"};
  VProperty<std::string> namespace_{"Namespace", "/PRob2R", "", "the robot node's namespace"};
  VProperty<std::string> robotKind_{"RobotKind", "Connect to Robot", "", "connect: robot_kind"};
  VProperty<std::string> robotName_{"RobotName", "PRob2R", "", "connect: robot_name"};
  VProperty<bool> calibrate_{"Calibrate", false, "", "calibrate after connecting"};
  VProperty<std::vector<double>> signs_{
      "JointSigns", {1, 1, 1, 1, 1, 1}, "", "per joint, myP angle = sign * (URDF angle - offset)"};
  VProperty<std::vector<double>> offsets_{
      "JointOffsets", {0, 0, 0, 0, 0, 0}, "rad", "per joint, see JointSigns"};
  VProperty<std::string> stateUnits_{"JointStateUnits", "rad", "",
                                     "units of the robot's joint_states topic: rad (the "
                                     "sensor_msgs/JointState convention, the default) or deg",
                                     valid::oneOf({"rad", "deg"})};
  VProperty<std::string> streamMode_{"StreamMode", "move_joint", "",
                                     "move_joint: one non-blocking move_joint per setpoint; "
                                     "run_simple_path: each trajectory at once",
                                     valid::oneOf({"move_joint", "run_simple_path"})};
  VProperty<double> callTimeout_{"CallTimeout", 1.0, "s", "longest wait for a service answer",
                                 valid::inRange(0.01, 60.0)};
  VProperty<double> masterCheck_{"MasterCheckPeriod", 0.5, "s",
                                 "how often the bridge checks that the ROS master is there",
                                 valid::inRange(0.05, 60.0)};
  VProperty<double> stateTimeout_{"StateTimeout", 0.2, "s",
                                  "joint_states older than this: read_actuator_position instead",
                                  valid::inRange(0.001, 10.0)};
  VProperty<double> stopRetryTime_{"StopRetryTime", 2.0, "s",
                                   "how long a stop (and a disconnect) is tried again until the "
                                   "robot's node acknowledges it",
                                   valid::inRange(0.0, 600.0)};
  VProperty<int> setpointDeadline_{"SetpointDeadlinePeriods", 5, "",
                                   "a move_joint (or, with joint_states stale, a "
                                   "read_actuator_position) unanswered for this many driver "
                                   "periods is a fault: the node is too slow for the loop",
                                   valid::inRange(1, 1000)};

  ArmDescription arm_;
  std::unique_ptr<ros::NodeHandle> nh_;
  std::unique_ptr<ros::AsyncSpinner> spinner_;
  ros::Subscriber jointStates_;
  ros::WallTimer masterWatch_;
  std::atomic<bool> masterAlive_{true};
  std::unique_ptr<ros_bridge::TimedCaller> caller_ = std::make_unique<ros_bridge::TimedCaller>();
  std::map<std::string, ros::ServiceClient> clients_;
  std::unique_ptr<StopLine> stopLine_;
  ros_bridge::LatestCaller setpoints_;
  std::mutex stateMutex_;
  std::condition_variable stateCv_;
  std::vector<double> statePositions_, stateVelocities_;
  std::chrono::steady_clock::time_point lastState_{};
  bool haveState_ = false;
  std::atomic<bool> connected_{false};
  bool leaseHeld_ = false;
  ArmStatusCode status_ = ArmStatusCode::Disconnected;
  bool pathRunning_ = false;  // run_simple_path has the robot: setpoints are only watched
  // Whether a motion went out since the last stop; true at connect (it may move already).
  bool sentSinceStop_ = true;
};

}  // namespace star

STAR_EXPORT_PLUGIN(star::PluginArmProb3Ros, star::ArmInterface)
