#include "KinematicsCli.hpp"

#include <sys/stat.h>
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>
#include <tuple>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Config.hpp"
#include "star/JointLimits.hpp"
#include "star/MotionPlanningInterface.hpp"
#include "star/PluginSetup.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"
#include "star/planning/CollisionCheck.hpp"
#include "star/planning/JointMotion.hpp"
#include "star/planning/JointPath.hpp"
#include "star/trajectory/Sampling.hpp"

namespace star::tools {

namespace {

using nlohmann::json;

// Every answer goes through here: text from the user (a number, a file or plugin name) may be
// any bytes, and nlohmann's default dump throws on invalid UTF-8 (type_error 316), which would
// end the program without an answer. Invalid bytes become U+FFFD instead.
std::string text(const json& j) { return j.dump(-1, ' ', false, json::error_handler_t::replace); }

json failure(const std::string& why) { return json{{"ok", false}, {"error", why}}; }

// The properties for `plugin`, from `file` (the `option` that gave it) or, when none was given,
// from the shipped plugins/PLUGIN.xml. A file names its plugin (plugin="..."): it decides the
// plugin when the user named none (`pluginGiven` false), and one naming another plugin is
// refused. No shipped file is said on `err`: the plugin then runs with its own defaults.
// The cfg file plugin `plugin` runs with: `file` if given (its plugin= attribute names the
// plugin when --plugin does not, and must agree when it does), else the shipped
// plugins/<plugin>.xml; empty, with a warning, when there is none (built-in defaults).
Expected<std::string> pluginCfgFile(std::string& plugin, bool pluginGiven, std::string file,
                                    const char* option, std::ostream& err) {
  const bool fileGiven = !file.empty();
  if (!fileGiven) {
    auto shipped = findConfigFile("plugins/" + plugin + ".xml");
    if (!shipped) {
      err << "star-kinematics: warning: plugin " << plugin
          << " runs with its built-in defaults: " << shipped.message() << " (give " << option
          << " FILE)\n";
      return std::string();
    }
    file = shipped.value();
  }
  auto cfg = parseFunctionalityConfig(file);
  if (!cfg) return cfg.status();
  if (fileGiven && !pluginGiven && !cfg->plugin.empty()) plugin = cfg->plugin;
  if (!cfg->plugin.empty() && cfg->plugin != plugin)
    return Status::Failure(std::string(option) + " " + file + " holds the properties of plugin '" +
                           cfg->plugin + "', not of '" + plugin + "'" +
                           (fileGiven ? ": leave --plugin out to run " + cfg->plugin +
                                            ", or give " + plugin + "'s own cfg"
                                      : ""));
  return file;
}

// A usage or set-up error: its answer on stdout, and the reason on stderr for a person.
int usageError(const std::string& why, std::ostream& out, std::ostream& err) {
  out << text(failure(why)) << std::endl;
  err << "star-kinematics: " << why << "\n";
  return 2;
}

bool failed(const json& j) { return j.contains("ok") && j["ok"] == false; }

json poseJson(const Transform3D& t) {
  const auto& r = t.rotation();
  return json{{"position", t.position()},
              {"rpy", t.rpy()},
              {"rotation", {{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, {r[6], r[7], r[8]}}}};
}

// A number smaller than the smallest normal double (1e-310, a subnormal) is a number all the
// same, which the property parser calls out of range (strtod's ERANGE) and so "not finite".
// Ok with it in `out`; a number that rounds to 0 (1e-400) is "too small".
Status tinyNumber(const std::string& tok, double& out) {
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(tok.c_str(), &end);
  if (end != tok.c_str() + tok.size() || !std::isfinite(d) || std::fabs(d) >= DBL_MIN)
    return Status::Failure("'" + tok + "' is not a finite number");
  if (d == 0) return Status::Failure("'" + tok + "' is too small for a double (it rounds to 0)");
  out = d;
  return Status::Ok();
}

// Parses one whitespace-separated line of numbers; NaN and inf are refused.
bool numbers(const std::string& line, std::vector<double>& out, std::string& why) {
  std::vector<double> v;
  std::istringstream is(line);
  std::string tok;
  while (is >> tok) {
    double d = 0;
    if (!PropertyCodec<double>::parse(tok, d).ok())
      if (Status tiny = tinyNumber(tok, d); !tiny) {
        why = tiny.message();
        return false;
      }
    v.push_back(d);
  }
  out = std::move(v);
  return true;
}

json collisionJson(CollisionInterface& c, const CollisionResult& r) {
  json out{{"colliding", r.colliding()}};
  out["pair"] = r.first >= 0 ? json{c.bodyName(r.first), c.bodyName(r.second)} : json(nullptr);
  out["clearance"] = std::isfinite(r.clearance) ? json(r.clearance) : json(nullptr);
  return out;
}

json collisionFailure(CollisionInterface& c, const CollisionResult& r) {
  json out = failure(std::string(toString(KinematicsStatus::Collision)) + ": " + c.describe(r));
  out["colliding"] = true;
  out["pair"] = {c.bodyName(r.first), c.bodyName(r.second)};
  return out;
}

// The time between a JOINT motion's points: the driver's JointMotionStep default.
constexpr double kJointStep = 0.01;

class Cli {
 public:
  // `c` may be null for fk, which checks no collision.
  Cli(ArmKinematicsInterface& k, CollisionInterface* c, std::ostream& out, std::ostream& err)
      : k_(k), c_(c), out_(out), err_(err) {}

  // FK is defined everywhere, so joints outside the limits still get their pose, but the
  // answer says so (a configuration the arm cannot take, or degrees given for radians).
  json fk(const std::vector<double>& q) {
    Transform3D pose;
    const KinematicsResult r = k_.computeDirectKinematics(q, pose);
    if (!r.ok()) return failure(r.message);
    json out = poseJson(pose);
    json outside = json::array();
    const JointLimits& l = k_.limits();
    std::ostringstream warning;
    for (size_t j = 0; j < q.size() && j < l.lower.size(); ++j) {
      if (l.contains(j, q[j])) continue;
      const std::string& name = j < k_.jointNames().size() ? k_.jointNames()[j] : "";
      outside.push_back(
          {{"joint", name}, {"value", q[j]}, {"lower", l.lower[j]}, {"upper", l.upper[j]}});
      warning << (warning.tellp() > 0 ? ", " : "") << name << " = " << q[j] << " rad (limits "
              << l.lower[j] << " .. " << l.upper[j] << ")";
    }
    out["within_limits"] = outside.empty();
    if (!outside.empty()) {
      out["outside_limits"] = outside;
      err_ << "star-kinematics: warning: joints outside their limits: " << warning.str()
           << (std::any_of(q.begin(), q.end(), [](double v) { return std::fabs(v) > 2 * M_PI; })
                   ? "; values beyond 2 pi: degrees given where radians are expected?"
                   : "")
           << "\n";
    }
    return out;
  }

  json ik(const std::vector<double>& v, const std::vector<double>& seed, bool seedGiven,
          bool all = false) {
    if (v.size() != 6)
      return failure("ik needs X Y Z ROLL PITCH YAW, got " + std::to_string(v.size()) + " numbers");
    const auto pose = Transform3D::fromXYZRPY(v[0], v[1], v[2], v[3], v[4], v[5]);
    if (all) {
      std::vector<std::vector<double>> solutions;
      const KinematicsResult r = k_.computeInverseKinematicsAll(pose, solutions);
      if (!r.ok()) return failure(std::string(toString(r.code)) + ": " + r.message);
      json list = json::array();
      for (const auto& q : solutions) {
        json one = c_ ? collisionJson(*c_, c_->checkConfiguration(q, CollisionQuery::Clearance))
                      : json::object();
        one["joints"] = q;
        list.push_back(one);
      }
      return json{{"solutions", list}};
    }
    std::vector<double> q;
    const KinematicsResult r = seedGiven ? k_.computeInverseKinematics(pose, q, seed)
                                         : k_.computeInverseKinematics(pose, q);
    if (!r.ok()) {
      std::string why = std::string(toString(r.code)) + ": " + r.message;
      // A goal inside an obstacle has no answer to seek: say that, as the driver does, rather
      // than only that the solver did not converge.
      if (c_)
        if (Status inside = planning::goalInsideObstacle(*c_, pose); !inside)
          return failure(inside.message() + " (" + why + ")");
      if (!seedGiven && r.code == KinematicsStatus::DidNotConverge)
        why +=
            " (here: --seed and one value per joint, or the seed after the pose on a batch line; "
            "the closed-form plugin is --plugin arm_prob3_analytic_kinematics)";
      return failure(why);
    }
    if (!c_) return json{{"joints", q}};
    const CollisionResult cr = c_->checkConfiguration(q, CollisionQuery::Clearance);
    if (!cr.clear()) {
      json out = collisionFailure(*c_, cr);
      out["joints"] = q;
      return out;
    }
    return json{{"joints", q}, {"clearance", cr.clearance}};
  }

  int check(const std::vector<double>& q) {
    const CollisionResult r = c_->checkConfiguration(q, CollisionQuery::Clearance);
    if (r.code == CollisionStatus::InvalidInput) return usage(c_->describe(r));
    out_ << text(collisionJson(*c_, r)) << std::endl;
    return 0;
  }

  // `seed`: --seed, for the ik lines that bring none of their own (empty: the zero seed).
  int batch(std::istream& in, bool isFk, const std::vector<double>& seed = {}) {
    std::string line;
    bool allOk = true;
    const size_t n = k_.jointCount();
    for (;;) {
      // errno tells a read error (stdin a folder, closed, failing) from the end of the input,
      // which the stream reports alike. Not any errno: stdio's first read of a device sets
      // ENOTTY while it succeeds.
      errno = 0;
      if (!std::getline(in, line)) {
        if (in.bad() || errno == EISDIR || errno == EBADF || errno == EIO)
          return usage(std::string("cannot read requests from stdin: ") +
                       std::strerror(errno ? errno : EIO));
        break;
      }
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::vector<double> v;
      std::string why;
      json out;
      if (!numbers(line, v, why)) {
        out = failure(why);
      } else if (isFk) {
        const Status bad = checkJointValues(v, n, "fk");
        out = bad.ok() ? fk(v) : failure(bad.message());
      } else if (v.size() == 6 || v.size() == 6 + n) {
        const bool own = v.size() == 6 + n;
        out = ik(std::vector<double>(v.begin(), v.begin() + 6),
                 own ? std::vector<double>(v.begin() + 6, v.end()) : seed, own || !seed.empty());
      } else {
        out = failure("ik needs 6 numbers, or " + std::to_string(6 + n) + " with a seed, got " +
                      std::to_string(v.size()));
      }
      allOk = allOk && !failed(out);
      out_ << text(out) << "\n";
      if (!out_) return 1;  // the answers are lost: runKinematicsCli says so
    }
    out_.flush();
    return allOk ? 0 : 1;
  }

  int line(const std::vector<double>& from, const std::vector<double>& to, const std::string& csv,
           double sampleDt) {
    const size_t n = k_.jointCount();
    if (Status bad = checkJointValues(from, n, "--from"); !bad) return usage(bad.message());
    if (to.size() != 6) return usage("--to needs X Y Z ROLL PITCH YAW");
    for (double v : to)
      if (!std::isfinite(v)) return usage("--to: values must be finite");
    // The output file first: a line that cannot be written is one error, not a result
    // followed by an error.
    std::ofstream f;
    if (Status bad = openCsv(csv, f); !bad) return usage(bad.message());
    Transform3D start;
    if (auto r = k_.computeDirectKinematics(from, start); !r.ok()) return usage(r.message);
    const auto goal = Transform3D::fromXYZRPY(to[0], to[1], to[2], to[3], to[4], to[5]);
    manipulation_msgs::JointTrajectory traj;
    const LinearTrajectoryResult r = k_.computeLinearTrajectory(start, goal, traj, from);
    if (!r.ok()) return refuseLine(r);
    TrajectoryCollisionResult cr;
    if (c_) cr = c_->checkTrajectory(traj, true);
    if (!cr.clear()) return refuseCollision(cr);
    if (f.is_open()) {
      writeCsv(f, traj, start, goal);
      f.close();
      if (!f) return usage("--csv: writing " + csv + " failed (disk full?)");
    }
    json answer = lineAnswer(traj, r, cr);
    addMotion(answer, traj, 1.0, sampleDt);
    out_ << text(answer) << std::endl;
    return 0;
  }

  // A JOINT motion from one joint state to another, as the driver plans it (the joint-space
  // segment, jerk-limited when the plugin has jerk limits), checked for collisions.
  int joint(const std::vector<double>& from, const std::vector<double>& to, double speedScale,
            double sampleDt) {
    if (Status bad = checkJointLimits(k_.limits(), from, "--from"); !bad)
      return usage(bad.message());
    if (Status bad = checkJointLimits(k_.limits(), to, "--to"); !bad) return usage(bad.message());
    manipulation_msgs::JointTrajectory traj =
        planning::jointSpaceTrajectory(from, to, k_.limits(), k_.limitMargin(), kJointStep);
    traj.joint_names = k_.jointNames();
    if (speedScale < 1) trajectory::scaleTime(traj, speedScale);
    TrajectoryCollisionResult cr;
    if (c_) cr = c_->checkTrajectory(traj, true);
    if (!cr.clear()) return refuseCollision(cr);
    json points = json::array();
    for (const auto& p : traj.points)
      points.push_back({{"q", p.positions}, {"t", p.time_from_start}});
    json answer{{"ok", true}, {"points", points}};
    if (c_) {
      answer["min_clearance_m"] = cr.result.clearance;
      answer["closest_pair"] = {c_->bodyName(cr.result.first), c_->bodyName(cr.result.second)};
    }
    addMotion(answer, traj, speedScale, sampleDt);
    out_ << text(answer) << std::endl;
    return 0;
  }

  // A JOINT motion around the scene's obstacles, as the driver plans one (planning::JointPath):
  // to joints, or to a pose (`toPose`: X Y Z R P Y) on the nearest in-limit IK branch that can
  // be reached.
  int plan(MotionPlanningInterface& planner, const std::vector<double>& from,
           const std::vector<double>& toJoints, const std::vector<double>& toPose,
           double sampleDt) {
    if (Status bad = checkJointLimits(k_.limits(), from, "--from"); !bad)
      return usage(bad.message());
    planning::JointGoal goal;
    if (!toPose.empty()) {
      if (toPose.size() != 6) return usage("--to needs X Y Z ROLL PITCH YAW");
      goal = planning::JointGoal::ofPose(Transform3D::fromXYZRPY(toPose[0], toPose[1], toPose[2],
                                                                 toPose[3], toPose[4], toPose[5]));
      if (Status inside = planning::goalInsideObstacle(*c_, goal.pose); !inside)
        return planFailure(MotionPlanningStatus::NoClearGoal, inside.message(), {});
    } else {
      if (Status bad = checkJointLimits(k_.limits(), toJoints, "--to-joints"); !bad)
        return usage(bad.message());
      goal = planning::JointGoal::ofJoints(toJoints);
    }
    manipulation_msgs::JointTrajectory traj;
    planning::JointPath path;
    const MotionPlanningResult r =
        planning::planJointMotionAround(k_, *c_, planner, from, goal, kJointStep, traj, path);
    if (!r.ok()) return planFailure(r.code, r.message, r.report);
    const TrajectoryCollisionResult cr = c_->checkTrajectory(traj, true);
    json answer{
        {"ok", true}, {"waypoints", path.waypoints}, {"min_clearance_m", cr.result.clearance}};
    answer["closest_pair"] = {c_->bodyName(cr.result.first), c_->bodyName(cr.result.second)};
    // Where it stops (indices into waypoints; the others it passes without a stop), which of
    // those because their blend collided, and how long the same path takes stopping at each.
    answer["stops"] = path.timing.stops;
    answer["colliding_blends"] = path.timing.collidingBlends;
    answer["stopping_duration_s"] = path.timing.stoppingDuration_s;
    addReport(answer, r.report);
    addMotion(answer, traj, 1.0, sampleDt);
    out_ << text(answer) << std::endl;
    return 0;
  }

  int usage(const std::string& why) { return usageError(why, out_, err_); }

 private:
  static Status openCsv(const std::string& csv, std::ofstream& f) {
    if (csv.empty()) return Status::Ok();
    // Opening a FIFO to write waits for a reader, deaf to SIGINT: refused, as for every file
    // STAR reads (a device such as /dev/stdout is fine).
    struct stat st {};
    if (stat(csv.c_str(), &st) == 0 && S_ISFIFO(st.st_mode))
      return Status::Failure("--csv: " + csv + " is a FIFO, not a regular file");
    f.open(csv);
    if (!f) return Status::Failure("--csv: cannot write " + csv + ": " + std::strerror(errno));
    return Status::Ok();
  }

  static void addReport(json& answer, const MotionPlanningReport& report) {
    answer["planner"] = report.planner;
    answer["planning_time_s"] = report.planningTime_s;
    answer["states_explored"] = report.statesExplored;
    answer["collision_checks"] = report.collisionChecks;
    answer["collision_time_s"] = report.collisionTime_s;
  }

  int planFailure(MotionPlanningStatus code, const std::string& why,
                  const MotionPlanningReport& report) {
    json out = failure(std::string(toString(code)) + ": " + why);
    out["code"] = toString(code);
    addReport(out, report);
    out_ << text(out) << std::endl;
    return 1;
  }

  int refuseLine(const LinearTrajectoryResult& r) {
    json out = failure(std::string(toString(r.code)) + ": " + r.message);
    out["completed_fraction"] = r.report.completedFraction;
    out_ << text(out) << std::endl;
    return 1;
  }

  int refuseCollision(const TrajectoryCollisionResult& cr) {
    json out =
        failure(std::string(toString(KinematicsStatus::Collision)) + ": " + c_->describe(cr));
    out["colliding"] = true;
    out["pair"] = {c_->bodyName(cr.result.first), c_->bodyName(cr.result.second)};
    out["waypoint"] = cr.waypoint;
    out["path_fraction"] = cr.pathFraction;
    out_ << text(out) << std::endl;
    return 1;
  }

  // One row per point: time, joints, velocities, the tool's position and its distance from
  // the straight line, for plotting.
  void writeCsv(std::ofstream& f, const manipulation_msgs::JointTrajectory& traj,
                const Transform3D& start, const Transform3D& goal) {
    const size_t n = k_.jointCount();
    f << "t";
    for (size_t j = 1; j <= n; ++j) f << ",q" << j;
    for (size_t j = 1; j <= n; ++j) f << ",v" << j;
    f << ",x,y,z,deviation_m\n";
    f.precision(10);
    for (const auto& p : traj.points) {
      Transform3D at;
      k_.computeDirectKinematics(p.positions, at);
      f << p.time_from_start;
      for (double q : p.positions) f << "," << q;
      for (double v : p.velocities) f << "," << v;
      const auto& x = at.position();
      f << "," << x[0] << "," << x[1] << "," << x[2] << "," << distanceToSegment(at, start, goal)
        << "\n";
    }
  }

  // The limits the motion was planned within (LimitMargin and the speed scale applied: a
  // motion scaled by k in time moves k, k^2, k^3 slower in velocity, acceleration and jerk) and,
  // with a sample step, the motion as the driver samples it at every step and at its end.
  void addMotion(json& answer, const manipulation_msgs::JointTrajectory& traj, double scale,
                 double sampleDt) const {
    const JointLimits& l = k_.limits();
    const double m = k_.limitMargin();
    auto scaled = [&](const std::vector<double>& v, int power) {
      std::vector<double> out;
      for (double x : v) out.push_back(m * x * std::pow(scale, power));
      return out;
    };
    answer["limits"] = {{"max_velocity", scaled(l.maxVelocity, 1)},
                        {"max_acceleration", scaled(l.maxAcceleration, 2)},
                        {"max_jerk", scaled(l.maxJerk, 3)}};
    answer["duration_s"] = traj.duration();
    if (!(sampleDt > 0) || traj.points.empty()) return;
    trajectory::TrajectorySampler sampler;
    std::vector<double> q, qd, qdd;
    json samples = json::array();
    const double end = traj.duration();
    for (size_t i = 0;; ++i) {
      const double t = std::min(end, static_cast<double>(i) * sampleDt);
      sampler.sample(traj, t, q, qd, qdd);
      samples.push_back({{"t", t}, {"q", q}, {"qd", qd}, {"qdd", qdd}});
      if (t >= end) break;
    }
    answer["samples"] = samples;
  }

  json lineAnswer(const manipulation_msgs::JointTrajectory& traj, const LinearTrajectoryResult& r,
                  const TrajectoryCollisionResult& cr) const {
    json points = json::array();
    for (const auto& p : traj.points)
      points.push_back({{"q", p.positions}, {"t", p.time_from_start}});
    json answer{{"ok", true},
                {"points", points},
                {"max_path_deviation_m", r.report.maxPathDeviation_m},
                {"max_rotation_deviation_rad", r.report.maxRotationDeviation_rad},
                {"max_joint_step_rad", r.report.maxJointStep_rad},
                {"restarts", r.report.restarts},
                {"time_scale", r.report.timeScale}};
    if (c_) {
      answer["min_clearance_m"] = cr.result.clearance;
      answer["closest_pair"] = {c_->bodyName(cr.result.first), c_->bodyName(cr.result.second)};
    }
    return answer;
  }

  ArmKinematicsInterface& k_;
  CollisionInterface* c_;
  std::ostream& out_;
  std::ostream& err_;
};

// What the command line asks for.
struct Request {
  std::string plugin = "arm_prob3_kinematics", cfgFile, collisionCfg, scene, logLevel = "info";
  std::string csv;
  std::string plannerCfg;
  std::vector<std::string> fkArgs, ikArgs, checkArgs, seedText, fromText, toText, jointFromText,
      jointToText, planFromText, planToText, planToJointsText;
  // read from the texts by readOptions
  std::vector<double> seed, from, to, jointFrom, jointTo, planFrom, planTo, planToJoints;
  double speedScale = 1, sample = 0;
  bool all = false, noCollision = false;
  CLI::App *fk = nullptr, *ik = nullptr, *check = nullptr, *line = nullptr, *joint = nullptr,
           *plan = nullptr;
};

void addOptions(CLI::App& app, Request& r) {
  app.require_subcommand(1);
  app.add_option("--plugin", r.plugin,
                 "plugin name, found on STAR_PLUGIN_PATH (default: the one --cfg names, else "
                 "arm_prob3_kinematics)");
  app.add_option("--cfg", r.cfgFile,
                 "the plugin's properties; its plugin= attribute names the plugin (default: "
                 "cfg/plugins/NAME.xml)");
  app.add_option("--log-level", r.logLevel, "the plugins' log lines on stderr from this level on")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
  app.add_option("--collision-cfg", r.collisionCfg,
                 "the collision plugin's cfg (default: cfg/plugins/fcl_collision.xml on the "
                 "kinematics plugin's own Urdf, BaseLink and TipLink)");
  app.add_option("--scene", r.scene,
                 "scene file of obstacles (default: the collision cfg's Scene)");
  app.add_flag("--no-collision", r.noCollision,
               "check nothing for collisions (ik, line; a warning says so)");
  r.fk = app.add_subcommand("fk", "tool pose of a joint configuration");
  r.fk->add_option("joints", r.fkArgs, "one value per joint of the plugin (rad), or - for stdin")
      ->required();
  r.ik = app.add_subcommand("ik", "joint configuration for a tool pose");
  r.ik->add_option("pose", r.ikArgs, "X Y Z ROLL PITCH YAW (m, rad), or - for stdin")->required();
  r.ik->add_option("--seed", r.seedText,
                   "initial joints, one value per joint (default: zeros); clamped into the joint "
                   "limits; with -, for the lines that bring no seed of their own");
  r.ik->add_flag("--all", r.all, "every in-limit solution, each with a collision flag");
  r.check = app.add_subcommand("check", "collision check of a joint configuration");
  r.check->add_option("joints", r.checkArgs, "one value per joint (rad)")->required();
  r.line = app.add_subcommand("line", "straight line from a joint state to a pose");
  r.line->add_option("--from", r.fromText, "start joints, one value per joint (rad)")->required();
  r.line->add_option("--to", r.toText, "goal pose X Y Z ROLL PITCH YAW (m, rad)")->required();
  r.line->add_option("--csv", r.csv, "write time, joints, velocities, tcp and deviation per point");
  r.joint = app.add_subcommand("joint", "JOINT motion from a joint state to another");
  r.joint->add_option("--from", r.jointFromText, "start joints, one value per joint (rad)")
      ->required();
  r.joint->add_option("--to", r.jointToText, "goal joints, one value per joint (rad)")->required();
  r.joint->add_option("--speed-scale", r.speedScale, "fraction of the limits' speed, 0.01..1")
      ->check(CLI::Range(manipulation_msgs::kMinSpeedScale, 1.0));
  r.plan = app.add_subcommand("plan", "JOINT motion around the scene's obstacles (a planned path)");
  r.plan->add_option("--from", r.planFromText, "start joints, one value per joint (rad)")
      ->required();
  auto* toPose =
      r.plan->add_option("--to", r.planToText, "goal pose X Y Z ROLL PITCH YAW (m, rad)");
  auto* toJoints = r.plan->add_option("--to-joints", r.planToJointsText,
                                      "goal joints, one value per joint (rad)");
  toPose->excludes(toJoints);
  r.plan->add_option("--planner-cfg", r.plannerCfg,
                     "the planning plugin's cfg (default: cfg/plugins/ompl_planning.xml)");
  for (CLI::App* sub : {r.line, r.joint, r.plan})
    sub->add_option("--sample", r.sample,
                    "add samples {t, q, qd, qdd} every DT s and at the end, as the driver "
                    "samples the motion")
        ->check(CLI::Range(1e-4, 10.0));
}

// The numeric options, read as the positional numbers are (CLI11 took "nan" and made "1e-400"
// 0 without a word), and an empty --csv (which would otherwise mean "no file").
Status readOptions(Request& r, size_t joints) {
  for (const auto& [name, text, values] :
       {std::tuple<const char*, const std::vector<std::string>*, std::vector<double>*>{
            "--seed", &r.seedText, &r.seed},
        {"--from", &r.fromText, &r.from},
        {"--to", &r.toText, &r.to},
        {"--from", &r.jointFromText, &r.jointFrom},
        {"--to", &r.jointToText, &r.jointTo},
        {"--from", &r.planFromText, &r.planFrom},
        {"--to", &r.planToText, &r.planTo},
        {"--to-joints", &r.planToJointsText, &r.planToJoints}}) {
    std::string joined, why;
    for (const std::string& t : *text) joined += t + " ";
    if (!numbers(joined, *values, why)) return Status::Failure(std::string(name) + ": " + why);
  }
  if (!r.seed.empty())
    if (Status bad = checkJointValues(r.seed, joints, "--seed"); !bad) return bad;
  if (r.line->parsed() && r.line->count("--csv") > 0 && r.csv.empty())
    return Status::Failure("--csv: the file name is empty");
  return Status::Ok();
}

// The collision model of ik, line and check. --collision-cfg names it; without it, the shipped
// fcl_collision cfg (scene, padding) on the kinematics plugin's own URDF and chain (its Urdf,
// BaseLink and TipLink, when it has them), so that a plugin of another arm is checked against
// its own model, not the P-Rob 3's.
Expected<std::shared_ptr<CollisionInterface>> startCollision(const Request& r,
                                                             ArmKinematicsInterface& k,
                                                             PluginLoader& loader, Clock& clock,
                                                             std::ostream& err) {
  std::string plugin = "fcl_collision";
  auto file = pluginCfgFile(plugin, false, r.collisionCfg, "--collision-cfg", err);
  if (!file) return file.status();
  PluginSettings settings{file.value(), {}};
  const bool following = r.collisionCfg.empty();
  if (following)
    for (const char* name : {"Urdf", "BaseLink", "TipLink"})
      if (const PropertyBase* p = k.properties().find(name))
        settings.properties.push_back(
            {name, p->valueText(), Source{"the kinematics plugin's " + std::string(name), 0}});
  if (!r.scene.empty()) settings.properties.push_back({"Scene", r.scene, Source{"--scene", 0}});
  const std::string instead =
      " (give --collision-cfg FILE for the collision model of this arm, or --no-collision)";
  auto made = startPlugin<CollisionInterface>(loader, plugin, settings,
                                              {&clock, makeLogger(plugin), plugin});
  if (!made) return Status::Failure(made.message() + (following ? instead : ""));
  if (Status bad = chainMismatch(k, *made.value()); !bad) {
    made.value()->cleanupHook();
    return Status::Failure(bad.message() + instead);
  }
  return made;
}

int answer(const Request& r, ArmKinematicsInterface& k, CollisionInterface* c, std::istream& in,
           std::ostream& out, std::ostream& err) {
  Cli cli(k, c, out, err);
  const size_t n = k.jointCount();
  std::string why;
  auto parseArgs = [&why](const std::vector<std::string>& args, std::vector<double>& v) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    return numbers(joined, v, why);
  };
  if (r.fk->parsed()) {
    if (r.fkArgs.size() == 1 && r.fkArgs[0] == "-") return cli.batch(in, true);
    std::vector<double> q;
    if (!parseArgs(r.fkArgs, q)) return cli.usage(why);
    if (Status bad = checkJointValues(q, n, "fk"); !bad) return cli.usage(bad.message());
    json a = cli.fk(q);
    out << text(a) << std::endl;
    return failed(a) ? 1 : 0;
  }
  if (r.ik->parsed()) {
    if (r.ikArgs.size() == 1 && r.ikArgs[0] == "-") return cli.batch(in, false, r.seed);
    std::vector<double> v;
    if (!parseArgs(r.ikArgs, v)) return cli.usage(why);
    if (v.size() != 6) return cli.usage("ik needs X Y Z ROLL PITCH YAW");
    json a = cli.ik(v, r.seed, !r.seed.empty(), r.all);
    out << text(a) << std::endl;
    return failed(a) ? 1 : 0;
  }
  if (r.check->parsed()) {
    std::vector<double> q;
    if (!parseArgs(r.checkArgs, q)) return cli.usage(why);
    if (Status bad = checkJointValues(q, n, "check"); !bad) return cli.usage(bad.message());
    return cli.check(q);
  }
  if (r.joint->parsed()) return cli.joint(r.jointFrom, r.jointTo, r.speedScale, r.sample);
  return cli.line(r.from, r.to, r.csv, r.sample);
}

// plan: the planning plugin (--planner-cfg names it, else the shipped ompl_planning cfg) and the
// answer.
int planAnswer(const Request& r, ArmKinematicsInterface& k, CollisionInterface& c,
               PluginLoader& loader, Clock& clock, std::ostream& out, std::ostream& err) {
  if ((r.planTo.empty() ? 0 : 1) + (r.planToJoints.empty() ? 0 : 1) != 1)
    return usageError("plan needs --to X Y Z ROLL PITCH YAW or --to-joints and one value per joint",
                      out, err);
  std::string plugin = "ompl_planning";
  auto file = pluginCfgFile(plugin, false, r.plannerCfg, "--planner-cfg", err);
  if (!file) return usageError(file.message(), out, err);
  auto made = startPlugin<MotionPlanningInterface>(loader, plugin, {file.value(), {}},
                                                   {&clock, makeLogger(plugin), plugin});
  if (!made) return usageError(made.message(), out, err);
  Cli cli(k, &c, out, err);
  const int code = cli.plan(*made.value(), r.planFrom, r.planToJoints, r.planTo, r.sample);
  made.value()->cleanupHook();
  return code;
}

int run(int argc, const char* const* argv, std::istream& in, std::ostream& out, std::ostream& err) {
  auto usage = [&out, &err](const std::string& why) { return usageError(why, out, err); };
  CLI::App app{"Forward and inverse kinematics and straight lines with a STAR kinematics plugin."};
  Request r;
  addOptions(app, r);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --help-all are "errors" with code 0: their text is the answer.
    if (e.get_exit_code() == 0) return app.exit(e, out, err);
    app.exit(e, err, err);  // the usage text for a person
    return usage(std::string("usage: ") + e.what() + " (star-kinematics --help)");
  }
  setLogLevel(r.logLevel);  // before the loggers are made

  // Load the plugin and give it its properties, as a deployment would.
  auto pluginCfg = pluginCfgFile(r.plugin, app.count("--plugin") > 0, r.cfgFile, "--cfg", err);
  if (!pluginCfg) return usage(pluginCfg.message());
  PluginLoader loader(PluginLoader::searchPathFromEnvironment());
  RealtimeClock clock;
  auto made = startPlugin<ArmKinematicsInterface>(loader, r.plugin, {pluginCfg.value(), {}},
                                                  {&clock, makeLogger(r.plugin), r.plugin});
  if (!made) return usage(made.message());
  ArmKinematicsInterface& k = *made.value();
  struct Dismiss {
    Functionality* f;
    ~Dismiss() {
      if (f) f->cleanupHook();
    }
  } dismiss{&k};
  if (Status bad = readOptions(r, k.jointCount()); !bad) return usage(bad.message());
  if (r.noCollision && r.check->parsed())
    return usage("check is a collision check: leave out --no-collision");
  if (r.noCollision && r.plan->parsed())
    return usage("plan plans around the scene's obstacles: leave out --no-collision");
  if (r.noCollision && !r.fk->parsed())
    err << "star-kinematics: warning: --no-collision: nothing is checked for collisions, an "
           "answer may put the arm through itself or an obstacle\n";
  if (r.fk->parsed() || r.noCollision) return answer(r, k, nullptr, in, out, err);  // fk: none
  auto collision = startCollision(r, k, loader, clock, err);
  if (!collision) return usage(collision.message());
  Dismiss dismissCollision{collision.value().get()};
  if (r.plan->parsed()) return planAnswer(r, k, *collision.value(), loader, clock, out, err);
  return answer(r, k, collision.value().get(), in, out, err);
}

}  // namespace

int runKinematicsCli(int argc, const char* const* argv, std::istream& in, std::ostream& out,
                     std::ostream& err) {
  const int code = run(argc, argv, in, out, err);
  // Answers that did not reach stdout (closed, a full disk, a reader gone with SIGPIPE
  // ignored) are no success, whatever they said.
  const int e = errno;  // most likely the failed write's (best effort: nothing is kept)
  out.flush();
  if (out) return code;
  const bool known = e == EPIPE || e == ENOSPC || e == EBADF || e == EIO;
  err << "star-kinematics: the answers could not be written on stdout"
      << (known ? std::string(": ") + std::strerror(e) : std::string()) << "\n";
  return 3;
}

}  // namespace star::tools
