#pragma once
// The web view's HTTP server: the gate (Gate.hpp) on the user's address and port, which answers
// Stop itself, and behind it cpp-httplib on an internal loopback port, serving only the gate:
// the page and its libraries, the robot and the scene, the event stream, and the commands.
// Plan, Execute, Jog and Recover need the token (header X-Star-Token; 403 without it); Stop never
// does.
#include <atomic>
#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "CommandDesk.hpp"
#include "EventHub.hpp"
#include "Gate.hpp"
#include "UntrustedText.hpp"
#include "star/Clock.hpp"
#include "star/Logging.hpp"
#include "star/Status.hpp"
#include "star/Topic.hpp"
#include "star/manipulation_msgs/DriverCommands.hpp"
#include "star/manipulation_msgs/JogCommand.hpp"
#include "star/manipulation_msgs/ToolMotionCommand.hpp"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace star::web_view {

struct WebServerConfig {
  std::string address;  // to bind to
  int port = 0;         // 0: any free one
  std::string token;
  int maxStreams = 8;                         // pages streaming at once; more get 503
  std::chrono::milliseconds minInterval{17};  // between two sends to one page
  std::chrono::milliseconds answerTimeout{20000};
  std::string pageDir, libraryDir;     // the page's sources; the npm packages (node_modules)
  std::string urdf, scene;             // their contents
  std::string info;                    // JSON for /api/info
  std::vector<std::string> hostNames;  // names besides loopback's that the Host header may carry
};

// Where the commands go: the web view's publishers (writing is thread safe).
struct CommandPorts {
  const Clock& clock;  // stamps each command and stop with when it was issued
  VPublisher<manipulation_msgs::ToolMotionCommand>& command;
  VPublisher<manipulation_msgs::StopCommand>& stop;
  VPublisher<manipulation_msgs::RecoverCommand>& recover;
  VPublisher<manipulation_msgs::JogCommand>& jog;
  // The arm's joint count as joint_state last gave it (0: none yet), to check a jog's velocities.
  const std::atomic<size_t>& joints;
};

class WebServer {
 public:
  WebServer(EventHub& hub, CommandDesk& desk, CommandPorts ports, Logger logger);
  ~WebServer();
  WebServer(const WebServer&) = delete;
  WebServer& operator=(const WebServer&) = delete;

  // Binds and starts serving; the failure says what could not be bound or found.
  Status start(const WebServerConfig& config);
  // Ends every stream and request, then the threads (the hub and the desk must be closed first).
  void stop();
  int port() const { return gate_.port(); }

 private:
  // The steps of start(): the server's threads, timeouts and headers; the page and its
  // libraries; the gate's secret required of every request; the gate's own settings.
  void configureServer();
  Status mountPages();
  void requireGateSecret();
  GateConfig gateConfig(int internalPort) const;
  void routes();
  bool authorised(const httplib::Request& req, httplib::Response& res) const;
  void plan(const httplib::Request& req, httplib::Response& res);
  void execute(const httplib::Request& req, httplib::Response& res);
  void jog(const httplib::Request& req, httplib::Response& res);
  void stream(const httplib::Request& req, httplib::Response& res);

  EventHub& hub_;
  CommandDesk& desk_;
  CommandPorts ports_;
  Logger logger_;
  WebServerConfig config_;
  mutable RateLimitedLog refusals_;  // authorised() is const; the log's count is not
  Gate gate_;
  std::string gateSecret_;  // X-Star-Gate: what the internal server takes as "from the gate"
  std::unique_ptr<httplib::Server> server_;
  std::thread listener_;
  std::atomic<int> streams_{0};
};

}  // namespace star::web_view
