#pragma once
// What the robustness tests share: star-kinematics and star-deploy run as a user runs them, their
// JSON answers read back, and the shipped files with a part replaced.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>

#include "RealBinaries.hpp"

namespace startest {

inline const char* const kPlugins[] = {"arm_prob3_kinematics", "arm_prob3_analytic_kinematics"};
inline const std::string kReady = "0 0.3 1.3 0 1.5415927 0";
inline const std::string kGoal = "0.30 0.20 0.25 3.14159265 0 3.14159265";

inline std::vector<std::string> words(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream is(text);
  for (std::string w; is >> w;) out.push_back(w);
  return out;
}

inline ProgramRun kinematics(std::vector<std::string> args, const std::string& stdinText = "") {
  args.insert(args.begin(), STAR_KINEMATICS_BIN);
  return runProgram(args, {}, stdinText);
}

inline ProgramRun deploy(std::vector<std::string> args,
                         std::map<std::string, std::optional<std::string>> env = {}) {
  args.insert(args.begin(), STAR_DEPLOY_BIN);
  return runProgram(args, std::move(env));
}

// Every line of stdout is one JSON object (and so valid UTF-8).
inline std::vector<nlohmann::json> answers(const ProgramRun& r) {
  std::vector<nlohmann::json> out;
  for (const std::string& l : lines(r.out)) {
    try {
      out.push_back(nlohmann::json::parse(l));
    } catch (const nlohmann::json::exception& e) {
      ADD_FAILURE() << "not a JSON line (" << e.what() << "): " << l;
    }
  }
  return out;
}

// The one answer of a command that must fail: exactly one JSON line, "ok": false.
inline std::string soleError(const ProgramRun& r) {
  const std::vector<nlohmann::json> a = answers(r);
  EXPECT_EQ(a.size(), 1u) << r.all();
  if (a.size() != 1 || !a[0].contains("error")) return "";
  EXPECT_FALSE(a[0]["ok"].get<bool>());
  return a[0]["error"].get<std::string>();
}

// A star-deploy run that must have been refused before anything moved.
inline void expectNothingMoved(const ProgramRun& r) {
  EXPECT_THAT(r.all(), ::testing::Not(::testing::HasSubstr("waypoint"))) << r.all();
  EXPECT_THAT(r.all(), ::testing::Not(::testing::HasSubstr("\"goal_reached\":true"))) << r.all();
  EXPECT_THAT(r.all(), ::testing::Not(::testing::HasSubstr("started ToolInput"))) << r.all();
}

inline std::string prob3Urdf() { return readFile(STAR_SOURCE_DIR "/urdf/prob3.urdf"); }

inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// A plugin cfg for star-kinematics: the shipped one with some properties set (replaced where
// the file gives them, added where it leaves them at their defaults).
inline std::string pluginCfg(const std::string& plugin,
                             const std::map<std::string, std::string>& set) {
  std::string text = readFile(STAR_SOURCE_DIR "/cfg/plugins/" + plugin + ".xml");
  for (const auto& [name, value] : set) {
    const std::string open = "<property name=\"" + name + "\">";
    const size_t at = text.find(open);
    if (at == std::string::npos) {
      const size_t close = text.rfind("</functionality>");
      EXPECT_NE(close, std::string::npos) << plugin;
      text.insert(close, "  " + open + value + "</property>\n");
      continue;
    }
    const size_t end = text.find("</property>", at);
    text.replace(at + open.size(), end - at - open.size(), value);
  }
  return writeFile(scratch(plugin + ".xml"), text);
}

}  // namespace startest
