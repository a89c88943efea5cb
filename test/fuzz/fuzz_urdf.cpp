// Fuzz target: a URDF file as the kinematics plugins read it (the Urdf property). Anything,
// from a corrupted prob3.urdf to random bytes, must start the plugin or give an error that
// names the file; a plugin that starts must answer FK at its zero pose.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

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

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // One object of each plugin lives for the whole run, so that its library is never unloaded:
  // libFuzzer keeps pointers into an instrumented library's coverage counters.
  static const std::shared_ptr<star::ArmKinematicsInterface> keepLoaded[2] = {
      starfuzz::makeKinematics(starfuzz::kKinematicsPlugins[0]),
      starfuzz::makeKinematics(starfuzz::kKinematicsPlugins[1])};
  (void)keepLoaded;
  {
    std::ofstream out(urdfFile(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  for (const char* plugin : starfuzz::kKinematicsPlugins) {
    auto k = starfuzz::makeKinematics(plugin);
    if (!k) contractBroken(plugin, "the plugin cannot be made");
    star::PropertyBase* urdf = k->properties().find("Urdf");
    if (!urdf || !urdf->setFromText(urdfFile())) contractBroken(plugin, "no Urdf property");
    const star::Status s = k->start(starfuzz::fuzzContext(plugin));
    if (!s) {
      if (s.reason().empty()) contractBroken(plugin, "refused a URDF without a reason");
      continue;
    }
    const std::vector<double> zero(k->jointCount(), 0.0);
    star::Transform3D t;
    const auto r = k->computeDirectKinematics(zero, t);
    if (!r.ok() && r.message.empty()) contractBroken(plugin, "FK failed without a reason");
    if (r.ok() && !t.isFinite()) contractBroken(plugin, "FK at zero is not finite");
    k->dismiss();
  }
  return 0;
}
