// Fuzz target: a URDF file as the kinematics plugins read it (the Urdf property). Anything,
// from a corrupted prob3.urdf to random bytes, must start the plugin or give an error that
// names the file and line; a plugin that starts must answer FK at its zero pose.
// Each input is tried twice: as it is, and with its joint graph changed (parents and children
// re-pointed, joints duplicated, removed or reversed, loops closed), the edits chosen by a hash
// of the input so that a failure replays. Byte mutations alone rarely produce a well-formed
// URDF whose graph is broken, and such graphs once sent kdl_parser into endless recursion.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <random>
#include <vector>

#include "FuzzInput.hpp"
#include "KinematicsPlugins.hpp"
#include "star/Transform3D.hpp"

namespace {

using starfuzz::contractBroken;

// One file per fuzzing process, rewritten for every input.
const std::string& urdfFile() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp") + "/star_fuzz_urdf_" + std::to_string(getpid()) +
           ".urdf";
  }();
  return path;
}

struct Span {
  size_t at, length;
};

// The values of `attribute="..."` in every element that starts with `tag`.
std::vector<Span> attributeValues(const std::string& text, const std::string& tag,
                                  const std::string& attribute) {
  std::vector<Span> out;
  for (size_t at = text.find(tag); at != std::string::npos; at = text.find(tag, at + 1)) {
    const size_t close = text.find('>', at);
    const size_t attr = text.find(attribute + "=\"", at);
    if (attr == std::string::npos || attr > close) continue;
    const size_t begin = attr + attribute.size() + 2, end = text.find('"', begin);
    if (end == std::string::npos) continue;
    out.push_back({begin, end - begin});
  }
  return out;
}

std::vector<Span> elements(const std::string& text, const std::string& open,
                           const std::string& close) {
  std::vector<Span> out;
  for (size_t at = text.find(open); at != std::string::npos; at = text.find(open, at + 1)) {
    const size_t end = text.find(close, at);
    if (end == std::string::npos) break;
    out.push_back({at, end + close.size() - at});
  }
  return out;
}

// One to three edits of the joint graph; the text unchanged if it has no joints.
std::string editJointGraph(std::string text, std::mt19937_64& rng) {
  const int edits = 1 + int(rng() % 3);
  for (int e = 0; e < edits; ++e) {
    const std::vector<Span> parents = attributeValues(text, "<parent", "link");
    const std::vector<Span> children = attributeValues(text, "<child", "link");
    const std::vector<Span> joints = elements(text, "<joint", "</joint>");
    std::vector<std::string> links;
    for (const Span& l : attributeValues(text, "<link", "name"))
      links.push_back(text.substr(l.at, l.length));
    if (joints.empty() || links.empty()) return text;
    auto pick = [&](size_t n) { return size_t(rng() % n); };
    const std::string link = links[pick(links.size())];
    switch (rng() % 7) {
      case 0:  // a joint's parent becomes any link (a loop, another branch, itself)
        if (!parents.empty()) {
          const Span p = parents[pick(parents.size())];
          text.replace(p.at, p.length, link);
        }
        break;
      case 1:  // a joint's child becomes any link (two parents, a loop, a new root)
        if (!children.empty()) {
          const Span c = children[pick(children.size())];
          text.replace(c.at, c.length, link);
        }
        break;
      case 2: {  // a joint twice, under the same name
        const Span j = joints[pick(joints.size())];
        text.insert(j.at + j.length, text.substr(j.at, j.length));
        break;
      }
      case 3: {  // a joint twice, renamed: its child then has two parents
        const Span j = joints[pick(joints.size())];
        std::string copy = text.substr(j.at, j.length);
        if (const size_t n = copy.find("name=\""); n != std::string::npos)
          copy.insert(n + 6, "copy_");
        text.insert(j.at + j.length, copy);
        break;
      }
      case 4: {  // a joint removed: its child becomes a second root
        const Span j = joints[pick(joints.size())];
        text.erase(j.at, j.length);
        break;
      }
      case 5:  // a joint reversed: parent and child swapped
        if (!parents.empty() && !children.empty()) {
          const size_t i = pick(std::min(parents.size(), children.size()));
          const Span p = parents[i], c = children[i];
          const std::string pv = text.substr(p.at, p.length), cv = text.substr(c.at, c.length);
          // The later span first, so that the earlier one's offset stays valid.
          const Span& first = p.at < c.at ? p : c;
          const Span& second = p.at < c.at ? c : p;
          const std::string& firstValue = p.at < c.at ? cv : pv;
          const std::string& secondValue = p.at < c.at ? pv : cv;
          text.replace(second.at, second.length, secondValue);
          text.replace(first.at, first.length, firstValue);
        }
        break;
      default: {  // a fixed joint from the last link back to any link: the loop of issue 11
        const size_t end = text.rfind("</robot>");
        if (end == std::string::npos) break;
        text.insert(end, "<joint name=\"fuzz_loop\" type=\"fixed\"><parent link=\"" + links.back() +
                             "\"/><child link=\"" + link + "\"/></joint>");
      }
    }
  }
  return text;
}

void tryPlugins(const std::string& text) {
  {
    std::ofstream out(urdfFile(), std::ios::binary | std::ios::trunc);
    out << text;
  }
  for (const char* plugin : starfuzz::kKinematicsPlugins) {
    auto made = starfuzz::startKinematics(plugin, urdfFile());
    if (!made) {
      const star::Status& s = made.status();
      if (s.message().find("gave no reason") != std::string::npos)
        contractBroken(plugin, "refused a URDF without a reason");
      // docs/testing.md: a refusal names the file and the line ("FILE:LINE:", LINE > 0) of
      // what is wrong; a property that does not fit the chain is the cfg's, not the URDF's.
      const std::string at = urdfFile() + ":";
      const size_t where = s.message().find(at);
      const bool line = where != std::string::npos && where + at.size() < s.message().size() &&
                        s.message()[where + at.size()] >= '1' &&
                        s.message()[where + at.size()] <= '9';
      if (!line && s.message().find("JointAccelerationLimits") == std::string::npos) {
        std::fprintf(stderr, "%s\n", s.message().c_str());
        contractBroken(plugin, "refused a URDF without naming the file and line");
      }
      continue;
    }
    star::ArmKinematicsInterface* k = made.value().get();
    const std::vector<double> zero(k->jointCount(), 0.0);
    star::Transform3D t;
    const auto r = k->computeDirectKinematics(zero, t);
    if (!r.ok() && r.message.empty()) contractBroken(plugin, "FK failed without a reason");
    if (r.ok() && !t.isFinite()) contractBroken(plugin, "FK at zero is not finite");
    k->cleanupHook();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One object of each plugin lives for the whole run, so that its library is never unloaded:
  // libFuzzer keeps pointers into an instrumented library's coverage counters.
  static const std::shared_ptr<star::ArmKinematicsInterface> keepLoaded[2] = {
      starfuzz::makeKinematics(starfuzz::kKinematicsPlugins[0]),
      starfuzz::makeKinematics(starfuzz::kKinematicsPlugins[1])};
  (void)keepLoaded;
  const std::string text(reinterpret_cast<const char*>(data), size);
  tryPlugins(text);
  uint64_t hash = 1469598103934665603ull;  // FNV-1a: the same input, the same edits
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ull;
  std::mt19937_64 rng(hash);
  const std::string edited = editJointGraph(text, rng);
  if (edited != text) tryPlugins(edited);
  return 0;
}
