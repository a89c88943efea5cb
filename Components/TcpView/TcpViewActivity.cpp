#include "TcpViewActivity.hpp"

#include "star/XmlFile.hpp"

#include <fstream>
#include <sstream>

namespace star::tcp_view {

TcpViewActivity::TcpViewActivity(StarComponent& owner)
    : SporadicActivity(owner, "TcpViewActivity") {
  registerProperty(urdf_, frame_, traceStep_, tracePoints_, tracePeriod_, halfSpaceSide_,
                   obstacleColour_, halfSpaceColour_);
  registerFunctionality(kinematics_, collision_);
  registerSubscriber(
      jointState_, [](VariantActivity* va) { static_cast<TcpViewActivity*>(va)->onJointState(); });
  registerSubscriber(
      trajectory_, [](VariantActivity* va) { static_cast<TcpViewActivity*>(va)->onTrajectory(); });
  registerSubscriber(
      command_, [](VariantActivity* va) { static_cast<TcpViewActivity*>(va)->onToolCommand(); });
  registerPublisher(jointStates_, description_, plannedPath_, executedPath_, goal_, scene_);
}

Validator<std::vector<double>> TcpViewActivity::unitColour() {
  return [](const std::vector<double>& c) -> Status {
    if (c.size() != 4)
      return Status::Failure("expected 4 values (r g b a), got " + std::to_string(c.size()));
    for (double v : c)
      if (!(v >= 0 && v <= 1)) return Status::Failure("each of r g b a must be in [0, 1]");
    return Status::Ok();
  };
}

Status TcpViewActivity::configureHook() {
  // The model drawn must be the one the poses come from: the same joints, in the same order.
  if (Status bad = chainMismatch(kinematics_.get(), collision_.get()); !bad)
    return bad.prefixed("functionality Collision");
  auto path = findConfigFile(urdf_());
  if (!path) return Status::Failure("property Urdf: " + path.message());
  // Opened without blocking: a FIFO in the URDF's place is refused, not waited on.
  auto text = readRegularFile(path.value(), "URDF");
  if (!text) return text.status().prefixed("property Urdf");
  if (text->empty()) return Status::Failure("property Urdf: " + path.value() + " is empty");
  urdfText_ = text.value();
  const size_t n = kinematics_->jointCount();
  q_.assign(n, 0.0);
  trace_.poses.reserve(size_t(tracePoints_()));
  planPath_.header.frame = trace_.header.frame = shapes_.header.frame = frame_();
  return Status::Ok();
}

Status TcpViewActivity::startHook() {
  trace_.poses.clear();
  traceChanged_ = false;
  plansShown_ = 0;
  description_.write(view_msgs::RobotDescription{urdfText_});
  publishScene();
  return Status::Ok();
}

void TcpViewActivity::publishScene() {
  SceneColours colours;
  for (size_t i = 0; i < 4; ++i) {
    colours.obstacle[i] = float(obstacleColour_()[i]);
    colours.halfSpace[i] = float(halfSpaceColour_()[i]);
  }
  sceneShapes(collision_->obstacles(), halfSpaceSide_(), colours, shapes_.shapes);
  shapes_.header.stamp = now();
  scene_.write(shapes_);
  shownCollision_ = collision_.base();
  logger()->info("scene: {} obstacle(s) on topic '{}'", shapes_.shapes.size(), scene_.topic());
}

Status TcpViewActivity::toKinematicsOrder(const std::vector<std::string>& names,
                                          const std::vector<double>& in,
                                          std::vector<double>& out) const {
  const std::vector<std::string>& want = kinematics_->jointNames();
  if (names.empty()) {
    if (in.size() != want.size())
      return Status::Failure(std::to_string(in.size()) + " positions without names, the arm has " +
                             std::to_string(want.size()) + " joints");
    std::copy(in.begin(), in.end(), out.begin());
    return Status::Ok();
  }
  if (names.size() != in.size())
    return Status::Failure(std::to_string(names.size()) + " names for " +
                           std::to_string(in.size()) + " positions");
  for (size_t j = 0; j < want.size(); ++j) {
    size_t k = 0;
    while (k < names.size() && names[k] != want[j]) ++k;
    if (k == names.size()) return Status::Failure("no position for joint '" + want[j] + "'");
    out[j] = in[k];
  }
  return Status::Ok();
}

void TcpViewActivity::onJointState() {
  // A reload may have swapped the collision functionality for one with another scene.
  if (collision_.base() != shownCollision_) publishScene();
  if (jointState_.read(state_) != ReadResult::NewData) return;
  jointStates_.write(state_);
  Status shown = toKinematicsOrder(state_.names, state_.positions, q_);
  if (shown)
    if (KinematicsResult r = kinematics_->computeDirectKinematics(q_, tcp_); !r.ok())
      shown = Status::Failure("FK: " + r.message);
  if (!shown) {
    const std::string& problem = shown.message();
    if (problem != lastStateProblem_)
      logger()->warn("joint_state not shown in the trace: {}", problem);
    lastStateProblem_ = problem;
    return;
  }
  lastStateProblem_.clear();
  if (trace_.poses.empty() || positionDistance(trace_.poses.back(), tcp_) >= traceStep_()) {
    if (trace_.poses.size() == size_t(tracePoints_())) trace_.poses.erase(trace_.poses.begin());
    trace_.poses.push_back(tcp_);
    traceChanged_ = true;
  }
  if (!traceChanged_) return;
  const double t = now(), wait = lastTracePublish_ + tracePeriod_() - t;
  if (wait <= 0) {
    publishTrace(t);
  } else if (!timerRunning()) {
    // Held back: it goes out when TracePeriod has passed, also if no joint state follows.
    startTimer(fromSeconds(wait), [](VariantActivity* va) {
      auto* self = static_cast<TcpViewActivity*>(va);
      if (self->traceChanged_) self->publishTrace(self->now());
    });
  }
}

void TcpViewActivity::publishTrace(double t) {
  trace_.header.stamp = t;
  executedPath_.write(trace_);
  lastTracePublish_ = t;
  traceChanged_ = false;
}

void TcpViewActivity::onTrajectory() {
  while (trajectory_.read(plan_) == ReadResult::NewData) {
    std::vector<Transform3D> poses;
    poses.reserve(plan_.points.size());
    Status shown = plan_.points.empty() ? Status::Failure("it has no point") : Status::Ok();
    for (size_t i = 0; i < plan_.points.size() && shown; ++i) {
      shown = toKinematicsOrder(plan_.joint_names, plan_.points[i].positions, q_);
      Transform3D pose;
      if (shown)
        if (KinematicsResult r = kinematics_->computeDirectKinematics(q_, pose); !r.ok())
          shown = Status::Failure("FK: " + r.message);
      if (!shown)
        shown = shown.prefixed("point " + std::to_string(i + 1) + " of " +
                               std::to_string(plan_.points.size()));
      poses.push_back(pose);
    }
    if (!shown) {
      logger()->warn("joint_trajectory of command {} not shown: {}", plan_.command_id,
                     shown.message());
      continue;
    }
    showPlan(poses);
  }
}

void TcpViewActivity::showPlan(const std::vector<Transform3D>& tcpPath) {
  planPath_.poses = tcpPath;
  planPath_.header.stamp = now();
  plannedPath_.write(planPath_);
  ++plansShown_;
  // The trace shows the motion that executes this plan: it starts where the plan starts.
  trace_.poses.assign(1, tcpPath.front());
  publishTrace(planPath_.header.stamp);
}

void TcpViewActivity::onToolCommand() {
  while (command_.read(commandIn_) == ReadResult::NewData) {
    if (!commandIn_.target.isFinite()) {
      logger()->warn("tool_command {} not shown: its target is not finite", commandIn_.id);
      continue;
    }
    goal_.write(view_msgs::PoseStamped{{now(), frame_()}, commandIn_.target});
  }
}

}  // namespace star::tcp_view
