#pragma once
// The web view's front door: one thread that accepts every connection, reads each request whole
// within a deadline, answers Stop itself and passes every other request on to the HTTP server
// behind it (cpp-httplib on an internal loopback port), relaying the answer.
//
// Why: httplib gives each connection a thread of a fixed pool for as long as it lives, so a few
// dozen idle or slow clients (sending their headers a byte a second) hold every thread, and Stop
// waits behind them. Here a connection costs a buffer until its request is complete; a Stop is
// answered by the loop that read it, queued behind no other request; a request not complete
// within RequestDeadline is dropped; past the per-address limit the oldest unfinished
// connection of that address (if older than 100 ms) makes room, so new ones (a Stop among them)
// get in, and a burst of honest requests is not cut short.
// The gate also checks Host and Origin against the names the server is reached by (a page of
// another site whose name resolves to this machine reads nothing), and keeps half the event
// streams for pages that hold the token.
#include <atomic>
#include <chrono>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "UntrustedText.hpp"
#include "star/Clock.hpp"
#include "star/Logging.hpp"
#include "star/Status.hpp"

namespace star::web_view {

struct RequestHead;
}  // namespace star::web_view
struct sockaddr_storage;
namespace star::web_view {

struct GateConfig {
  std::string address;                 // where users connect
  int port = 0;                        // 0: any free one
  int upstreamPort = 0;                // the HTTP server, on 127.0.0.1
  std::string upstreamSecret;          // sent as X-Star-Gate: the server serves only the gate
  std::vector<std::string> hostNames;  // names besides loopback's the Host header may carry
  std::string token;                   // a stream with ?token=<this> may use the reserved half
  int maxStreams = 8;                  // event streams in all
  int maxConnectionsPerAddress = 128;
  int maxConnections = 1024;
  std::chrono::milliseconds requestDeadline{2000};  // from accept to the whole request read
  // 8 KiB: what the server behind takes in a header line (cpp-httplib's limit), so that the
  // gate's 431 is what a client meets, not the server's bare 400.
  size_t maxHeadBytes = 8 * 1024, maxBodyBytes = 64 * 1024;
};

class Gate {
 public:
  // Called on the gate's thread for each Stop with who asked (printable) and when the gate
  // read it (s on `clock`); must not block.
  using OnStop = std::function<void(const std::string& source, double arrived)>;
  // Every request passed on says when the gate read it (header X-Star-Arrived, s on `clock`):
  // a command's place before or after a Stop is the gate's order, not the server's.
  Gate(const Clock& clock, OnStop onStop, Logger logger);
  ~Gate();
  Gate(const Gate&) = delete;
  Gate& operator=(const Gate&) = delete;

  Status start(const GateConfig& config);  // binds and starts the thread
  void stop();                             // closes every connection, ends the thread
  int port() const { return port_; }

 private:
  struct Connection;
  // The steps of start(): the listening socket on config_'s address (port_ the one bound), the
  // Host names requests may carry, the connection limits within the process's file limit.
  Status listen();
  void allowHosts();
  void fitConnectionsToFileLimit();
  void run();
  void acceptAll();
  void admit(int fd, const sockaddr_storage& from);
  void makeRoomFor(const std::string& peer);
  void onClient(Connection& c, short revents);
  void onUpstream(Connection& c, short revents);
  void readRequest(Connection& c);
  void dispatch(Connection& c, const RequestHead& h);
  bool hostAllowed(const RequestHead& h, std::string& why) const;
  void forward(Connection& c, const RequestHead& h);
  void answer(Connection& c, int status, const std::string& json);
  void refuse(Connection& c, int status, const std::string& why);
  void close(uint64_t id);
  int pollTimeoutMs() const;
  void expire();

  const Clock& clock_;
  OnStop onStop_;
  Logger logger_;
  RateLimitedLog refusals_, stops_;
  GateConfig config_;
  std::vector<std::string> hosts_;  // "name:port" the Host header may be, lower case
  int listener_ = -1, wake_ = -1;   // owned: closed by stop()
  int port_ = 0;
  std::atomic<bool> running_{false};
  std::thread thread_;
  uint64_t nextId_ = 0;
  std::map<uint64_t, std::unique_ptr<Connection>> connections_;
};

}  // namespace star::web_view
