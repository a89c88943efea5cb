// star-kinematics: a kinematics plugin from the command line, one JSON object per answer.
//   star-kinematics [--plugin NAME] [--cfg FILE] fk Q1..Q6 | fk -
//   star-kinematics [--plugin NAME] [--cfg FILE] ik X Y Z ROLL PITCH YAW [--seed Q1..Q6] | ik -
//   star-kinematics [--plugin NAME] [--cfg FILE] line --from Q1..Q6 --to X Y Z R P Y [--csv FILE]
//   star-kinematics [--collision-cfg FILE] [--scene FILE] check Q1..Q6
// ik and line refuse answers that collide (the collision plugin fcl_collision, its shipped cfg);
// ik --all lists every in-limit branch with its collision flag.
// Exit codes: 0 success, 1 a computation failed, 2 usage or set-up error.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Config.hpp"
#include "star/Plugin.hpp"

namespace {

using nlohmann::json;
using star::ArmKinematicsInterface;
using star::CollisionInterface;

json failure(const std::string& why) { return json{{"ok", false}, {"error", why}}; }

json poseJson(const star::Transform3D& t) {
  const auto& r = t.rotation();
  return json{{"position", t.position()},
              {"rpy", t.rpy()},
              {"rotation", {{r[0], r[1], r[2]}, {r[3], r[4], r[5]}, {r[6], r[7], r[8]}}}};
}

// Parses one whitespace-separated line of numbers; NaN and inf are refused.
bool numbers(const std::string& line, std::vector<double>& out, std::string& why) {
  std::vector<double> v;
  std::istringstream is(line);
  std::string tok;
  while (is >> tok) {
    double d = 0;
    if (!star::PropertyCodec<double>::parse(tok, d).ok()) {
      why = "'" + tok + "' is not a finite number";
      return false;
    }
    v.push_back(d);
  }
  out = std::move(v);
  return true;
}

json fk(ArmKinematicsInterface& k, const std::vector<double>& q) {
  star::Transform3D pose;
  const star::KinematicsResult r = k.computeDirectKinematics(q, pose);
  return r.ok() ? poseJson(pose) : failure(r.message);
}

json collisionJson(CollisionInterface& c, const star::CollisionResult& r) {
  json out{{"colliding", r.colliding()}};
  out["pair"] = r.first >= 0 ? json{c.bodyName(r.first), c.bodyName(r.second)} : json(nullptr);
  out["clearance"] = std::isfinite(r.clearance) ? json(r.clearance) : json(nullptr);
  return out;
}

json collisionFailure(CollisionInterface& c, const star::CollisionResult& r) {
  json out = failure(std::string(star::toString(star::KinematicsStatus::Collision)) + ": " +
                     c.describe(r));
  out["colliding"] = true;
  out["pair"] = {c.bodyName(r.first), c.bodyName(r.second)};
  return out;
}

json ik(ArmKinematicsInterface& k, CollisionInterface& c, const std::vector<double>& v,
        const std::vector<double>& seed, bool all = false) {
  if (v.size() != 6)
    return failure("ik needs X Y Z ROLL PITCH YAW, got " + std::to_string(v.size()) + " numbers");
  const auto pose = star::Transform3D::fromXYZRPY(v[0], v[1], v[2], v[3], v[4], v[5]);
  if (all) {
    std::vector<std::vector<double>> solutions;
    const star::KinematicsResult r = k.computeInverseKinematicsAll(pose, solutions);
    if (!r.ok()) return failure(std::string(star::toString(r.status)) + ": " + r.message);
    json list = json::array();
    for (const auto& q : solutions) {
      const star::CollisionResult cr = c.checkConfiguration(q, star::CollisionQuery::Clearance);
      json one = collisionJson(c, cr);
      one["joints"] = q;
      list.push_back(one);
    }
    return json{{"solutions", list}};
  }
  std::vector<double> q;
  const star::KinematicsResult r = seed.empty() ? k.computeInverseKinematics(pose, q)
                                                : k.computeInverseKinematics(pose, q, seed);
  if (!r.ok()) return failure(std::string(star::toString(r.status)) + ": " + r.message);
  const star::CollisionResult cr = c.checkConfiguration(q, star::CollisionQuery::Clearance);
  if (!cr.clear()) {
    json out = collisionFailure(c, cr);
    out["joints"] = q;
    return out;
  }
  return json{{"joints", q}, {"clearance", cr.clearance}};
}

int batch(ArmKinematicsInterface& k, CollisionInterface* c, bool isFk) {
  std::string line;
  bool allOk = true;
  while (std::getline(std::cin, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> v;
    std::string why;
    json out;
    if (!numbers(line, v, why)) {
      out = failure(why);
    } else if (isFk) {
      out = fk(k, v);
    } else if (v.size() == 6 || v.size() == 12) {
      out =
          ik(k, *c, std::vector<double>(v.begin(), v.begin() + 6),
             v.size() == 12 ? std::vector<double>(v.begin() + 6, v.end()) : std::vector<double>{});
    } else {
      out = failure("ik needs 6 numbers, or 12 with a seed, got " + std::to_string(v.size()));
    }
    allOk = allOk && !(out.contains("ok") && out["ok"] == false);
    std::cout << out.dump() << "\n";
  }
  std::cout.flush();
  return allOk ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Forward and inverse kinematics and straight lines with a STAR kinematics plugin."};
  app.require_subcommand(1);
  std::string plugin = "arm_prob3_kinematics", cfgFile, collisionCfg, scene;
  app.add_option("--plugin", plugin, "plugin name, found on STAR_PLUGIN_PATH");
  app.add_option("--cfg", cfgFile, "the plugin's properties (default: cfg/plugins/NAME.xml)");
  app.add_option("--collision-cfg", collisionCfg,
                 "the collision plugin's cfg (default: cfg/plugins/fcl_collision.xml)");
  app.add_option("--scene", scene, "scene file of obstacles (default: the collision cfg's Scene)");

  std::vector<std::string> fkArgs, ikArgs;
  std::vector<double> seed, from, to;
  std::string csv;
  CLI::App* fkCmd = app.add_subcommand("fk", "tool pose of a joint configuration");
  fkCmd->add_option("joints", fkArgs, "Q1..Q6 in rad, or - to read lines from stdin")->required();
  CLI::App* ikCmd = app.add_subcommand("ik", "joint configuration for a tool pose");
  ikCmd->add_option("pose", ikArgs, "X Y Z ROLL PITCH YAW (m, rad), or - for stdin")->required();
  ikCmd->add_option("--seed", seed, "initial joints Q1..Q6 (default: zeros)");
  bool allBranches = false;
  ikCmd->add_flag("--all", allBranches, "every in-limit solution, each with a collision flag");
  std::vector<std::string> checkArgs;
  CLI::App* checkCmd = app.add_subcommand("check", "collision check of a joint configuration");
  checkCmd->add_option("joints", checkArgs, "Q1..Q6 in rad")->required();
  CLI::App* lineCmd = app.add_subcommand("line", "straight line from a joint state to a pose");
  lineCmd->add_option("--from", from, "start joints Q1..Q6 (rad)")->required();
  lineCmd->add_option("--to", to, "goal pose X Y Z ROLL PITCH YAW (m, rad)")->required();
  lineCmd->add_option("--csv", csv, "write time, joints, velocities, tcp and deviation per point");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  auto usage = [](const std::string& why) {
    std::cout << failure(why).dump() << std::endl;
    return 2;
  };

  // Load the plugin and give it its properties, as a deployment would.
  star::PluginLoader loader(star::PluginLoader::searchPathFromEnvironment());
  auto made = loader.create<ArmKinematicsInterface>(plugin);
  if (!made) return usage(made.reason());
  ArmKinematicsInterface& k = *made.value();
  if (cfgFile.empty()) {
    auto shipped = star::findConfigFile("plugins/" + plugin + ".xml");
    if (shipped) cfgFile = shipped.value();
  }
  if (!cfgFile.empty()) {
    auto cfg = star::parseFunctionalityConfig(cfgFile);
    if (!cfg) return usage(cfg.reason());
    if (star::Status s = star::applyProperties(k.properties(), cfg->properties, "plugin " + plugin);
        !s)
      return usage(s.reason());
  }
  star::setLogLevel("warn");
  star::RealtimeClock clock;
  if (star::Status s = k.start({&clock, star::makeLogger(plugin), plugin}); !s)
    return usage("plugin " + plugin + ": setup failed: " + s.reason());

  const size_t n = k.jointCount();
  auto parseArgs = [](const std::vector<std::string>& args, std::vector<double>& out,
                      std::string& why) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    return numbers(joined, out, why);
  };
  std::string why;
  if (fkCmd->parsed()) {
    if (fkArgs.size() == 1 && fkArgs[0] == "-") return batch(k, nullptr, true);
    std::vector<double> q;
    if (!parseArgs(fkArgs, q, why)) return usage(why);
    if (q.size() != n) return usage("fk needs " + std::to_string(n) + " joint values");
    json out = fk(k, q);
    std::cout << out.dump() << std::endl;
    return out.contains("ok") ? 1 : 0;
  }
  // The collision functionality, as ArmDriver.xml configures it (fk needs none).
  auto madeCollision = loader.create<CollisionInterface>("fcl_collision");
  if (!madeCollision) return usage(madeCollision.reason());
  CollisionInterface& c = *madeCollision.value();
  if (collisionCfg.empty()) {
    auto shipped = star::findConfigFile("plugins/fcl_collision.xml");
    if (shipped) collisionCfg = shipped.value();
  }
  if (!collisionCfg.empty()) {
    auto cfg = star::parseFunctionalityConfig(collisionCfg);
    if (!cfg) return usage(cfg.reason());
    if (star::Status s =
            star::applyProperties(c.properties(), cfg->properties, "plugin fcl_collision");
        !s)
      return usage(s.reason());
  }
  if (!scene.empty())
    if (star::Status s = c.properties().find("Scene")->setFromText(scene); !s)
      return usage("--scene: " + s.reason());
  if (star::Status s = c.start({&clock, star::makeLogger("fcl_collision"), "fcl_collision"}); !s)
    return usage("plugin fcl_collision: setup failed: " + s.reason());
  if (std::string bad = star::chainMismatch(k, c); !bad.empty()) return usage(bad);

  if (ikCmd->parsed()) {
    if (ikArgs.size() == 1 && ikArgs[0] == "-") return batch(k, &c, false);
    std::vector<double> v;
    if (!parseArgs(ikArgs, v, why)) return usage(why);
    if (v.size() != 6) return usage("ik needs X Y Z ROLL PITCH YAW");
    if (!seed.empty() && seed.size() != n)
      return usage("--seed needs " + std::to_string(n) + " joint values");
    json out = ik(k, c, v, seed, allBranches);
    std::cout << out.dump() << std::endl;
    return out.contains("ok") ? 1 : 0;
  }
  if (checkCmd->parsed()) {
    std::vector<double> q;
    if (!parseArgs(checkArgs, q, why)) return usage(why);
    if (q.size() != n) return usage("check needs " + std::to_string(n) + " joint values");
    const star::CollisionResult r = c.checkConfiguration(q, star::CollisionQuery::Clearance);
    if (r.status == star::CollisionStatus::InvalidInput) return usage(c.describe(r));
    std::cout << collisionJson(c, r).dump() << std::endl;
    return 0;
  }
  // line
  if (from.size() != n) return usage("--from needs " + std::to_string(n) + " joint values");
  if (to.size() != 6) return usage("--to needs X Y Z ROLL PITCH YAW");
  for (double v : from)
    if (!std::isfinite(v)) return usage("--from: values must be finite");
  for (double v : to)
    if (!std::isfinite(v)) return usage("--to: values must be finite");
  star::Transform3D start;
  if (auto r = k.computeDirectKinematics(from, start); !r.ok()) return usage(r.message);
  const auto goal = star::Transform3D::fromXYZRPY(to[0], to[1], to[2], to[3], to[4], to[5]);
  star::manipulation_msgs::JointTrajectory traj;
  const star::LinearTrajectoryResult r = k.computeLinearTrajectory(start, goal, traj, from);
  if (!r.ok()) {
    json out = failure(std::string(star::toString(r.status)) + ": " + r.message);
    out["completed_fraction"] = r.report.completedFraction;
    std::cout << out.dump() << std::endl;
    return 1;
  }
  const star::TrajectoryCollisionResult cr = c.checkTrajectory(traj, true);
  if (!cr.clear()) {
    json out = failure(std::string(star::toString(star::KinematicsStatus::Collision)) + ": " +
                       c.describe(cr));
    out["colliding"] = true;
    out["pair"] = {c.bodyName(cr.result.first), c.bodyName(cr.result.second)};
    out["waypoint"] = cr.waypoint;
    out["path_fraction"] = cr.pathFraction;
    std::cout << out.dump() << std::endl;
    return 1;
  }
  json points = json::array();
  for (const auto& p : traj.points)
    points.push_back({{"q", p.positions}, {"t", p.time_from_start}});
  std::cout << json{{"ok", true},
                    {"points", points},
                    {"max_path_deviation_m", r.report.maxPathDeviation_m},
                    {"max_rotation_deviation_rad", r.report.maxRotationDeviation_rad},
                    {"max_joint_step_rad", r.report.maxJointStep_rad},
                    {"duration_s", r.report.duration_s},
                    {"restarts", r.report.restarts},
                    {"time_scale", r.report.timeScale},
                    {"min_clearance_m", cr.result.clearance},
                    {"closest_pair", {c.bodyName(cr.result.first), c.bodyName(cr.result.second)}}}
                   .dump()
            << std::endl;
  if (!csv.empty()) {
    std::ofstream f(csv);
    if (!f) return usage("--csv: cannot write " + csv);
    f << "t";
    for (size_t j = 1; j <= n; ++j) f << ",q" << j;
    for (size_t j = 1; j <= n; ++j) f << ",v" << j;
    f << ",x,y,z,deviation_m\n";
    f.precision(10);
    for (const auto& p : traj.points) {
      star::Transform3D at;
      k.computeDirectKinematics(p.positions, at);
      f << p.time_from_start;
      for (double q : p.positions) f << "," << q;
      for (double v : p.velocities) f << "," << v;
      const auto& x = at.position();
      f << "," << x[0] << "," << x[1] << "," << x[2] << ","
        << star::distanceToSegment(at, start, goal) << "\n";
    }
  }
  return 0;
}
