#include "WebServer.hpp"

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "MessageJson.hpp"
#include "Token.hpp"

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

// Who asked, for the driver's log: the page's own id (X-Star-Page) and where it is.
std::string source(const httplib::Request& req) {
  std::string page = req.get_header_value("X-Star-Page");
  if (page.size() > 40) page.resize(40);
  return "web view page " + (page.empty() ? std::string("?") : page) + " at " + req.remote_addr;
}

}  // namespace

WebServer::WebServer(EventHub& hub, CommandDesk& desk, CommandPorts ports, Logger logger)
    : hub_(hub), desk_(desk), ports_(ports), logger_(std::move(logger)) {}

WebServer::~WebServer() { stop(); }

Status WebServer::start(const WebServerConfig& config) {
  config_ = config;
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
      // Nothing from anywhere but this server (the import map is the one inline script).
      {"Content-Security-Policy",
       "default-src 'self'; script-src 'self' 'unsafe-inline'; style-src 'self' 'unsafe-inline'; "
       "img-src 'self' data: blob:; connect-src 'self'; frame-ancestors 'none'"},
  });
  routes();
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
  if (config_.port == 0) {
    port_ = server_->bind_to_any_port(config_.address);
  } else {
    port_ = server_->bind_to_port(config_.address, config_.port) ? config_.port : -1;
  }
  if (port_ <= 0)
    return Status::Failure("cannot listen on " + config_.address + ":" +
                           std::to_string(config_.port) +
                           " (in use, or not an address of this machine)");
  listener_ = std::thread([this] { server_->listen_after_bind(); });
  return Status::Ok();
}

void WebServer::stop() {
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
  logger_->warn("{} {} from {}: refused, no or wrong token", req.method, req.path, req.remote_addr);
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
  // Never behind the token: whoever sees the arm may stop it.
  server_->Post("/api/stop", [this](const httplib::Request& req, httplib::Response& res) {
    ports_.stop.write(mm::StopCommand{source(req), toSeconds(ports_.clock.now())});
    logger_->warn("stop from {}", source(req));
    reply(res, 200, {{"sent", "stop"}});
  });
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
  cmd.issued_at = toSeconds(ports_.clock.now());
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
  cmd.issued_at = toSeconds(ports_.clock.now());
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

void WebServer::stream(const httplib::Request& req, httplib::Response& res) {
  if (streams_.fetch_add(1) >= config_.maxStreams) {
    streams_.fetch_sub(1);
    return refuse(res, 503,
                  "already " + std::to_string(config_.maxStreams) +
                      " pages stream from this web view (property MaxPages)");
  }
  logger_->info("page at {} connected", req.remote_addr);
  auto cursor = std::make_shared<EventHub::Cursor>();
  auto lastSend = std::make_shared<EventHub::Clock::time_point>();
  const std::string who = req.remote_addr;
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
