#include "WebServer.hpp"

#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>

#include "MessageJson.hpp"
#include "Token.hpp"
#include "UntrustedText.hpp"

namespace star::web_view {

namespace mm = manipulation_msgs;
using nlohmann::json;

namespace {

void reply(httplib::Response& res, int status, const json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}
void refuse(httplib::Response& res, int status, const std::string& why) {
  reply(res, status, {{"error", why}});
}

void noAnswer(httplib::Response& res, uint64_t id, std::chrono::milliseconds waited) {
  reply(res, 504,
        {{"id", id},
         {"error", "no answer from the driver within " + std::to_string(waited.count() / 1000.0) +
                       " s: is it running? (over ROS a command sent before the driver's "
                       "subscriber connected is lost: try again)"}});
}

// Where a request came from, and when the gate read it: the gate says so (every request here
// comes through it). A command counts as issued when the gate read it, so that its order with a
// Stop (which the gate answers itself) is the order in which they came.
std::string peer(const httplib::Request& req) { return req.get_header_value("X-Star-Peer"); }
double arrived(const httplib::Request& req, const Clock& clock) {
  const std::string t = req.get_header_value("X-Star-Arrived");
  char* end = nullptr;
  const double s = std::strtod(t.c_str(), &end);
  return !t.empty() && end && *end == '\0' && std::isfinite(s) && s > 0 ? s
                                                                        : toSeconds(clock.now());
}

// Who asked, for the driver's log: the page's own id (X-Star-Page, printable) and where it is.
std::string source(const httplib::Request& req) {
  const std::string page = printable(req.get_header_value("X-Star-Page"), 40);
  return "web view page " + (page.empty() ? std::string("?") : page) + " at " + peer(req);
}

// httplib listens with a backlog of 5: a burst of requests that the gate passes on at once
// overflows it, and the kernel drops their connections' SYNs, to be sent again a second later
// (300 requests took 8 s). listen() on a listening socket sets a new backlog; httplib does not
// expose its socket, so it is found by its port.
void deepenBacklog(int port) {
  for (int fd = 0; fd < 1024; ++fd) {
    sockaddr_in a{};
    socklen_t len = sizeof a;
    int listening = 0;
    socklen_t optLen = sizeof listening;
    if (::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) == 0 && a.sin_family == AF_INET &&
        ntohs(a.sin_port) == port &&
        ::getsockopt(fd, SOL_SOCKET, SO_ACCEPTCONN, &listening, &optLen) == 0 && listening) {
      ::listen(fd, 512);
      return;
    }
  }
}

}  // namespace

WebServer::WebServer(EventHub& hub, CommandDesk& desk, CommandPorts ports, Logger logger)
    : hub_(hub),
      desk_(desk),
      ports_(ports),
      logger_(logger),
      refusals_(logger, 5),
      gate_(
          ports.clock,
          [this](const std::string& source, double arrived) {
            ports_.stop.write(mm::StopCommand{source, arrived});
          },
          logger) {}

WebServer::~WebServer() { stop(); }

void WebServer::configureServer() {
  server_ = std::make_unique<httplib::Server>();
  // Every page's stream holds a thread for as long as it is open; the others serve requests,
  // so that a page full of streams never keeps Stop from being answered. httplib owns the pool.
  const size_t threads = size_t(config_.maxStreams) + 8;
  server_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  // Short keep-alive and timeouts: stop() waits for idle connections, and a vanished page's
  // stream must not hold its thread for long.
  server_->set_keep_alive_timeout(1);
  server_->set_read_timeout(2, 0);
  server_->set_write_timeout(2, 0);
  server_->set_payload_max_length(64 * 1024);
  server_->set_default_headers({
      {"X-Frame-Options", "DENY"},  // no page of another site can frame Execute
      {"X-Content-Type-Options", "nosniff"},
      {"Cache-Control", "no-store"},
      // Nothing from anywhere but this server, and no inline script but the page's import map
      // (Chromium reads none from a file): the sha256 of its text in page/index.html, which
      // web.page checks against the file.
      {"Content-Security-Policy",
       "default-src 'self'; "
       "script-src 'self' 'sha256-2LGvtskrILtACfxnjqyZPCGND+VdbK27rpSm6lVG1FM='; "
       "img-src 'self' data: blob:; connect-src 'self'; frame-ancestors 'none'"},
  });
}

Status WebServer::mountPages() {
  if (!server_->set_mount_point("/", config_.pageDir))
    return Status::Failure("the page's folder '" + config_.pageDir + "' does not exist");
  for (const char* lib : {"three", "urdf-loader", "uplot"}) {
    const std::string dir = config_.libraryDir + "/" + lib;
    if (!server_->set_mount_point(std::string("/lib/") + lib, dir))
      return Status::Failure("the page library '" + dir +
                             "' does not exist (scripts/setup.sh installs it with npm ci)");
  }
  server_->set_file_extension_and_mimetype_mapping("js", "text/javascript");
  server_->set_file_extension_and_mimetype_mapping("mjs", "text/javascript");
  return Status::Ok();
}

// Only the gate talks to this server: on loopback, at a port of the kernel's choosing, and
// with the gate's secret in every request (another local program that finds the port is
// refused, and cannot pose as the gate to skip its checks).
void WebServer::requireGateSecret() {
  gateSecret_ = randomToken();
  server_->set_pre_routing_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (tokenMatches(gateSecret_, req.get_header_value("X-Star-Gate")))
      return httplib::Server::HandlerResponse::Unhandled;
    refuse(res, 403, "connect to the web view's own port, not to its internal server");
    return httplib::Server::HandlerResponse::Handled;
  });
}

GateConfig WebServer::gateConfig(int internalPort) const {
  GateConfig g;
  g.address = config_.address;
  g.port = config_.port;
  g.upstreamPort = internalPort;
  g.upstreamSecret = gateSecret_;
  g.hostNames = config_.hostNames;
  g.token = config_.token;
  g.maxStreams = config_.maxStreams;
  return g;
}

Status WebServer::start(const WebServerConfig& config) {
  config_ = config;
  configureServer();
  routes();
  if (Status s = mountPages(); !s) return s;
  requireGateSecret();
  const int internalPort = server_->bind_to_any_port("127.0.0.1");
  if (internalPort <= 0)
    return Status::Failure("the web view's internal server cannot listen on 127.0.0.1");
  deepenBacklog(internalPort);
  try {
    listener_ = std::thread([this] { server_->listen_after_bind(); });
  } catch (const std::system_error& e) {
    return Status::Failure(std::string("the web view's server: no thread: ") + e.what());
  }
  logger_->info("web view: internal server on 127.0.0.1:{} (it serves the gate only)",
                internalPort);
  return gate_.start(gateConfig(internalPort));
}

void WebServer::stop() {
  gate_.stop();  // first: no new request reaches the server
  if (!server_) return;
  server_->stop();
  if (listener_.joinable()) listener_.join();
  server_.reset();
}

bool WebServer::authorised(const httplib::Request& req, httplib::Response& res) const {
  if (tokenMatches(config_.token, req.get_header_value("X-Star-Token"))) return true;
  refuse(res, 403,
         "this command needs the web view's token (header X-Star-Token): open the URL with "
         "?token=... that star-deploy printed");
  refusals_.warn(req.method + " " + printable(req.path) + " from " + peer(req) +
                 ": refused, no or wrong token");
  return false;
}

void WebServer::routes() {
  server_->Get("/api/info", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(config_.info, "application/json");
  });
  server_->Get("/robot.urdf", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(config_.urdf, "application/xml");
  });
  server_->Get("/scene.xml", [this](const httplib::Request&, httplib::Response& res) {
    res.set_content(config_.scene, "application/xml");
  });
  server_->Get("/api/events",
               [this](const httplib::Request& req, httplib::Response& res) { stream(req, res); });
  server_->Post("/api/plan",
                [this](const httplib::Request& req, httplib::Response& res) { plan(req, res); });
  server_->Post("/api/execute",
                [this](const httplib::Request& req, httplib::Response& res) { execute(req, res); });
  server_->Post("/api/jog",
                [this](const httplib::Request& req, httplib::Response& res) { jog(req, res); });
  // POST /api/stop never gets here: the gate answers it (never behind the token: whoever sees
  // the arm may stop it).
  server_->Post("/api/recover", [this](const httplib::Request& req, httplib::Response& res) {
    if (!authorised(req, res)) return;
    ports_.recover.write(mm::RecoverCommand{source(req)});
    logger_->info("recover from {}", source(req));
    reply(res, 200, {{"sent", "recover"}});
  });
}

void WebServer::plan(const httplib::Request& req, httplib::Response& res) {
  if (!authorised(req, res)) return;
  Expected<mm::ToolMotionCommand> goal = goalFromJson(req.body);
  if (!goal) return refuse(res, 400, goal.message());
  mm::ToolMotionCommand cmd = goal.value();
  cmd.id = desk_.newId();
  cmd.mode = mm::ToolMotionCommand::Mode::PlanOnly;
  cmd.issued_at = arrived(req, ports_.clock);
  desk_.expect(cmd.id);
  ports_.command.write(cmd);
  const CommandDesk::Answer a = desk_.wait(cmd.id, config_.answerTimeout);
  switch (a.kind) {
    case CommandDesk::Answer::Kind::Planned:
      res.status = 200;
      res.set_content(a.detail, "application/json");
      return;
    case CommandDesk::Answer::Kind::Refused:
      return reply(res, 422, {{"id", cmd.id}, {"error", a.detail}});
    case CommandDesk::Answer::Kind::Closed:
      return refuse(res, 503, "the web view is stopping");
    default:
      return noAnswer(res, cmd.id, config_.answerTimeout);
  }
}

void WebServer::execute(const httplib::Request& req, httplib::Response& res) {
  if (!authorised(req, res)) return;
  const json body = json::parse(req.body, nullptr, false);
  if (!body.is_object() || !body.contains("id") || !body["id"].is_number_unsigned())
    return refuse(res, 400, "execute needs {\"id\": the plan's id}");
  const uint64_t id = body["id"].get<uint64_t>();
  if (std::string busy = desk_.claimExecute(id, req.get_header_value("X-Star-Page")); !busy.empty())
    return reply(res, 409, {{"id", id}, {"error", busy}});
  mm::ToolMotionCommand cmd;
  cmd.id = id;
  cmd.mode = mm::ToolMotionCommand::Mode::Execute;
  cmd.issued_at = arrived(req, ports_.clock);
  desk_.expect(id);
  ports_.command.write(cmd);
  const CommandDesk::Answer a = desk_.wait(id, config_.answerTimeout);
  if (a.kind == CommandDesk::Answer::Kind::Sent) return reply(res, 200, {{"id", id}});
  desk_.releaseClaim(id);
  if (a.kind == CommandDesk::Answer::Kind::Refused)
    return reply(res, 422, {{"id", id}, {"error", a.detail}});
  if (a.kind == CommandDesk::Answer::Kind::Closed)
    return refuse(res, 503, "the web view is stopping");
  noAnswer(res, id, config_.answerTimeout);
}

// A jog goes out at once and is not answered by the driver: it moves while the page keeps sending
// (10 to 100 Hz) and stops by itself when the page stops (the driver's deadman). What the driver
// makes of it (moving, slowed, refused while a trajectory runs) is on arm_status.
void WebServer::jog(const httplib::Request& req, httplib::Response& res) {
  if (!authorised(req, res)) return;
  Expected<mm::JogCommand> jog = jogFromJson(req.body, ports_.joints.load());
  if (!jog) return refuse(res, 400, jog.message());
  mm::JogCommand cmd = std::move(jog.value());
  cmd.source = source(req);
  cmd.issued_at = arrived(req, ports_.clock);
  ports_.jog.write(cmd);
  reply(res, 200, {{"sent", "jog"}});
}

void WebServer::stream(const httplib::Request& req, httplib::Response& res) {
  if (streams_.fetch_add(1) >= config_.maxStreams) {
    streams_.fetch_sub(1);
    return refuse(res, 503,
                  "already " + std::to_string(config_.maxStreams) +
                      " pages stream from this web view (property MaxPages)");
  }
  logger_->info("page at {} connected", peer(req));
  auto cursor = std::make_shared<EventHub::Cursor>();
  auto lastSend = std::make_shared<EventHub::Clock::time_point>();
  const std::string who = peer(req);
  res.set_header("X-Accel-Buffering", "no");
  res.set_chunked_content_provider(
      "text/event-stream",
      [this, cursor, lastSend](size_t, httplib::DataSink& sink) {
        // Thinning: at most one send per minInterval; a `latest` stream (joint_state) is
        // then only its newest sample.
        const bool first = *lastSend == EventHub::Clock::time_point{};
        if (!hub_.pause(*lastSend + config_.minInterval)) return false;
        std::vector<EventHub::Text> out;
        const auto heartbeat = EventHub::Clock::now() + std::chrono::seconds(1);
        switch (hub_.next(*cursor, out, heartbeat)) {
          case EventHub::Next::Closed:
            return false;
          case EventHub::Next::Idle:  // a comment line: finds a page that has gone
            return sink.write(": alive\n\n", 10);
          case EventHub::Next::Events:
            break;
        }
        if (first) {
          static const char retry[] = "retry: 1000\n\n";  // how soon a page reconnects
          if (!sink.write(retry, sizeof(retry) - 1)) return false;
        }
        *lastSend = EventHub::Clock::now();
        for (const auto& t : out)
          if (!sink.write(t->data(), t->size())) return false;
        return true;
      },
      [this, who](bool) {
        streams_.fetch_sub(1);
        logger_->info("page at {} disconnected", who);
      });
}

}  // namespace star::web_view
