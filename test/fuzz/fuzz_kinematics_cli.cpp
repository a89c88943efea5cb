// Fuzz target: star-kinematics' command line and batch input, any bytes (invalid UTF-8, NUL-free
// arguments as a shell passes them). The input is the arguments, each ended by a NUL byte,
// then an empty argument (a second NUL), then what stdin reads. Contract: never a crash, an
// exit code of 0, 1 or 2, and exactly one answer per request, each a JSON object on its own
// line that parses (so valid UTF-8): one for a command, one per non-blank line in batch mode,
// one for a usage or set-up error. Exit code 1 exactly when some answer says "ok": false.
// --help prints text; --csv goes to a scratch file (a fuzzer must not write where it likes).
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "FuzzInput.hpp"
#include "KinematicsCli.hpp"
#include "KinematicsPlugins.hpp"

namespace {

using starfuzz::contractBroken;

const std::string& scratchCsv() {
  static const std::string path = [] {
    const char* dir = std::getenv("TMPDIR");
    return std::string(dir ? dir : "/tmp") + "/star_fuzz_cli_" + std::to_string(getpid()) + ".csv";
  }();
  return path;
}

// Batch input beyond this many lines is dropped: each line may be a full IK, and the contract
// is the same for 32 lines as for 3000.
constexpr size_t kMaxStdinLines = 32;

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const bool environment = [] {
    setenv("STAR_PLUGIN_PATH", STAR_FUZZ_PLUGIN_DIR, 1);
    setenv("STAR_CFG_PATH", STAR_SOURCE_DIR "/cfg:" STAR_SOURCE_DIR "/urdf", 1);
    return true;
  }();
  (void)environment;
  // Keeps the plugin libraries loaded for the whole run (libFuzzer keeps pointers into their
  // coverage counters), as in the other kinematics targets.
  static const std::shared_ptr<star::ArmKinematicsInterface> keepLoaded[2] = {
      starfuzz::makeKinematics(starfuzz::kKinematicsPlugins[0]),
      starfuzz::makeKinematics(starfuzz::kKinematicsPlugins[1])};
  (void)keepLoaded;

  const std::string bytes(reinterpret_cast<const char*>(data), size);
  // The plugins' info lines would fill the fuzzer's log at every run: off, unless the input
  // sets a level itself (given twice, the option is a usage error, also a valid answer).
  std::vector<std::string> args{"star-kinematics", "--log-level=off"};
  size_t at = 0;
  while (at < bytes.size()) {
    const size_t end = bytes.find('\0', at);
    if (end == std::string::npos) {
      args.push_back(bytes.substr(at));
      at = bytes.size();
      break;
    }
    if (end == at) {  // the empty argument: stdin follows
      ++at;
      break;
    }
    args.push_back(bytes.substr(at, end - at));
    at = end + 1;
  }
  std::string input;
  size_t lines = 0;
  for (size_t i = at; i < bytes.size() && lines < kMaxStdinLines; ++i) {
    input += bytes[i];
    if (bytes[i] == '\n') ++lines;
  }
  bool help = false;
  for (size_t i = 1; i < args.size(); ++i) {
    // -h, also with more short flags after it ("-hx"), and --help, --help-all.
    if (args[i].rfind("-h", 0) == 0 || args[i].rfind("--help", 0) == 0) help = true;
    if (args[i] == "--csv" && i + 1 < args.size()) args[i + 1] = scratchCsv();
    if (args[i].rfind("--csv=", 0) == 0) args[i] = "--csv=" + scratchCsv();
  }
  std::vector<const char*> argv;
  for (const std::string& a : args) argv.push_back(a.c_str());

  std::istringstream in(input);
  std::ostringstream out, err;
  const int rc = star::tools::runKinematicsCli(int(argv.size()), argv.data(), in, out, err);
  if (rc < 0 || rc > 2) contractBroken("star-kinematics", "an exit code other than 0, 1 or 2");
  if (help && rc == 0 && out.str().rfind("{", 0) != 0) return 0;  // the help text

  size_t answers = 0;
  bool anyFailed = false;
  std::istringstream printed(out.str());
  for (std::string line; std::getline(printed, line);) {
    ++answers;
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(line);
    } catch (const nlohmann::json::exception&) {
      contractBroken("star-kinematics", "an answer that is not JSON (or not valid UTF-8)");
    }
    if (!j.is_object()) contractBroken("star-kinematics", "an answer that is not an object");
    if (j.contains("ok") && j["ok"] == false) {
      anyFailed = true;
      if (!j.contains("error") || !j["error"].is_string() || j["error"].get<std::string>().empty())
        contractBroken("star-kinematics", "a failure without a reason");
    }
  }
  size_t requests = 0;
  std::istringstream requested(input);
  for (std::string line; std::getline(requested, line);)
    if (line.find_first_not_of(" \t\r") != std::string::npos) ++requests;
  if (rc == 2 && (answers != 1 || !anyFailed))
    contractBroken("star-kinematics", "a usage or set-up error without exactly one answer");
  // One answer for a command; one per request in batch mode (which may be one, or none).
  if (rc != 2 && answers != 1 && answers != requests)
    contractBroken("star-kinematics", "not one answer per request");
  if (rc != 2 && anyFailed != (rc == 1))
    contractBroken("star-kinematics", "the exit code does not match the answers");
  return 0;
}
