#include "KinematicsCli.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

#include "star/ArmKinematicsInterface.hpp"
#include "star/CollisionInterface.hpp"
#include "star/Config.hpp"
#include "star/PluginSetup.hpp"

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

bool failed(const json& j) { return j.contains("ok") && j["ok"] == false; }

json poseJson(const Transform3D& t) {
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
    if (!PropertyCodec<double>::parse(tok, d).ok()) {
      why = "'" + tok + "' is not a finite number";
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
      if (q[j] >= l.lower[j] && q[j] <= l.upper[j]) continue;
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
        json one = collisionJson(*c_, c_->checkConfiguration(q, CollisionQuery::Clearance));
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
      if (!seedGiven && r.code == KinematicsStatus::DidNotConverge)
        why +=
            " (here: --seed Q1..Q6, or 12 numbers per batch line; the closed-form plugin is "
            "--plugin arm_prob3_analytic_kinematics)";
      return failure(why);
    }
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

  int batch(std::istream& in, bool isFk) {
    std::string line;
    bool allOk = true;
    while (std::getline(in, line)) {
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      std::vector<double> v;
      std::string why;
      json out;
      if (!numbers(line, v, why)) {
        out = failure(why);
      } else if (isFk) {
        out = v.size() == k_.jointCount()
                  ? fk(v)
                  : failure("fk needs " + std::to_string(k_.jointCount()) + " joint values, got " +
                            std::to_string(v.size()));
      } else if (v.size() == 6 || v.size() == 12) {
        out = ik(std::vector<double>(v.begin(), v.begin() + 6),
                 std::vector<double>(v.begin() + 6, v.end()), v.size() == 12);
      } else {
        out = failure("ik needs 6 numbers, or 12 with a seed, got " + std::to_string(v.size()));
      }
      allOk = allOk && !failed(out);
      out_ << text(out) << "\n";
    }
    out_.flush();
    return allOk ? 0 : 1;
  }

  int line(const std::vector<double>& from, const std::vector<double>& to, const std::string& csv) {
    const size_t n = k_.jointCount();
    if (from.size() != n) return usage("--from needs " + std::to_string(n) + " joint values");
    if (to.size() != 6) return usage("--to needs X Y Z ROLL PITCH YAW");
    for (double v : from)
      if (!std::isfinite(v)) return usage("--from: values must be finite");
    for (double v : to)
      if (!std::isfinite(v)) return usage("--to: values must be finite");
    // The output file first: a line that cannot be written is one error, not a result
    // followed by an error.
    std::ofstream f;
    if (!csv.empty()) {
      f.open(csv);
      if (!f) return usage("--csv: cannot write " + csv + ": " + std::strerror(errno));
    }
    Transform3D start;
    if (auto r = k_.computeDirectKinematics(from, start); !r.ok()) return usage(r.message);
    const auto goal = Transform3D::fromXYZRPY(to[0], to[1], to[2], to[3], to[4], to[5]);
    manipulation_msgs::JointTrajectory traj;
    const LinearTrajectoryResult r = k_.computeLinearTrajectory(start, goal, traj, from);
    if (!r.ok()) {
      json out = failure(std::string(toString(r.code)) + ": " + r.message);
      out["completed_fraction"] = r.report.completedFraction;
      out_ << text(out) << std::endl;
      return 1;
    }
    const TrajectoryCollisionResult cr = c_->checkTrajectory(traj, true);
    if (!cr.clear()) {
      json out =
          failure(std::string(toString(KinematicsStatus::Collision)) + ": " + c_->describe(cr));
      out["colliding"] = true;
      out["pair"] = {c_->bodyName(cr.result.first), c_->bodyName(cr.result.second)};
      out["waypoint"] = cr.waypoint;
      out["path_fraction"] = cr.pathFraction;
      out_ << text(out) << std::endl;
      return 1;
    }
    if (f.is_open()) {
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
      f.close();
      if (!f) return usage("--csv: writing " + csv + " failed (disk full?)");
    }
    json points = json::array();
    for (const auto& p : traj.points)
      points.push_back({{"q", p.positions}, {"t", p.time_from_start}});
    out_ << text(json{
                {"ok", true},
                {"points", points},
                {"max_path_deviation_m", r.report.maxPathDeviation_m},
                {"max_rotation_deviation_rad", r.report.maxRotationDeviation_rad},
                {"max_joint_step_rad", r.report.maxJointStep_rad},
                {"duration_s", r.report.duration_s},
                {"restarts", r.report.restarts},
                {"time_scale", r.report.timeScale},
                {"min_clearance_m", cr.result.clearance},
                {"closest_pair", {c_->bodyName(cr.result.first), c_->bodyName(cr.result.second)}}})
         << std::endl;
    return 0;
  }

  int usage(const std::string& why) {
    out_ << text(failure(why)) << std::endl;
    return 2;
  }

 private:
  ArmKinematicsInterface& k_;
  CollisionInterface* c_;
  std::ostream& out_;
  std::ostream& err_;
};

}  // namespace

int runKinematicsCli(int argc, const char* const* argv, std::istream& in, std::ostream& out,
                     std::ostream& err) {
  auto usage = [&out](const std::string& why) {
    out << text(failure(why)) << std::endl;
    return 2;
  };
  CLI::App app{"Forward and inverse kinematics and straight lines with a STAR kinematics plugin."};
  app.require_subcommand(1);
  std::string plugin = "arm_prob3_kinematics", cfgFile, collisionCfg, scene;
  app.add_option("--plugin", plugin,
                 "plugin name, found on STAR_PLUGIN_PATH (default: the one --cfg names, else "
                 "arm_prob3_kinematics)");
  app.add_option("--cfg", cfgFile,
                 "the plugin's properties; its plugin= attribute names the plugin (default: "
                 "cfg/plugins/NAME.xml)");
  std::string logLevel = "info";
  app.add_option("--log-level", logLevel, "the plugins' log lines on stderr from this level on")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "off"}));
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
  ikCmd->add_option("--seed", seed,
                    "initial joints Q1..Q6 (default: zeros); clamped into the joint limits");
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
    // --help and --help-all are "errors" with code 0: their text is the answer.
    if (e.get_exit_code() == 0) return app.exit(e, out, err);
    app.exit(e, err, err);  // the usage text for a person
    return usage(std::string("usage: ") + e.what() + " (star-kinematics --help)");
  }

  setLogLevel(logLevel);  // before the loggers are made

  // Load the plugin and give it its properties, as a deployment would.
  auto pluginCfg = pluginCfgFile(plugin, app.count("--plugin") > 0, cfgFile, "--cfg", err);
  if (!pluginCfg) return usage(pluginCfg.message());
  PluginLoader loader(PluginLoader::searchPathFromEnvironment());
  RealtimeClock clock;
  auto made = startPlugin<ArmKinematicsInterface>(loader, plugin, {pluginCfg.value(), {}},
                                                  {&clock, makeLogger(plugin), plugin});
  if (!made) return usage(made.message());
  ArmKinematicsInterface& k = *made.value();
  struct Dismiss {
    Functionality& f;
    ~Dismiss() { f.dismiss(); }
  } dismiss{k};

  const size_t n = k.jointCount();
  auto parseArgs = [](const std::vector<std::string>& args, std::vector<double>& v,
                      std::string& why) {
    std::string joined;
    for (const auto& a : args) joined += a + " ";
    return numbers(joined, v, why);
  };
  std::string why;
  if (fkCmd->parsed()) {
    Cli cli(k, nullptr, out, err);
    if (fkArgs.size() == 1 && fkArgs[0] == "-") return cli.batch(in, true);
    std::vector<double> q;
    if (!parseArgs(fkArgs, q, why)) return usage(why);
    if (q.size() != n) return usage("fk needs " + std::to_string(n) + " joint values");
    json answer = cli.fk(q);
    out << text(answer) << std::endl;
    return failed(answer) ? 1 : 0;
  }
  // The collision functionality, as ArmDriver.xml configures it (fk needs none): ik and line
  // refuse answers that collide.
  std::string collisionPlugin = "fcl_collision";
  auto collisionFile = pluginCfgFile(collisionPlugin, false, collisionCfg, "--collision-cfg", err);
  if (!collisionFile) return usage(collisionFile.message());
  PluginSettings collision{collisionFile.value(), {}};
  if (!scene.empty()) collision.properties.push_back({"Scene", scene, Source{"--scene", 0}});
  auto madeCollision = startPlugin<CollisionInterface>(
      loader, collisionPlugin, collision, {&clock, makeLogger(collisionPlugin), collisionPlugin});
  if (!madeCollision) return usage(madeCollision.message());
  CollisionInterface& c = *madeCollision.value();
  Dismiss dismissCollision{c};
  if (Status bad = chainMismatch(k, c); !bad) return usage(bad.message());

  Cli cli(k, &c, out, err);
  if (ikCmd->parsed()) {
    if (ikArgs.size() == 1 && ikArgs[0] == "-") return cli.batch(in, false);
    std::vector<double> v;
    if (!parseArgs(ikArgs, v, why)) return usage(why);
    if (v.size() != 6) return usage("ik needs X Y Z ROLL PITCH YAW");
    if (!seed.empty() && seed.size() != n)
      return usage("--seed needs " + std::to_string(n) + " joint values");
    json answer = cli.ik(v, seed, !seed.empty(), allBranches);
    out << text(answer) << std::endl;
    return failed(answer) ? 1 : 0;
  }
  if (checkCmd->parsed()) {
    std::vector<double> q;
    if (!parseArgs(checkArgs, q, why)) return usage(why);
    if (q.size() != n) return usage("check needs " + std::to_string(n) + " joint values");
    return cli.check(q);
  }
  return cli.line(from, to, csv);
}

}  // namespace star::tools
