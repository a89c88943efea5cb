#include "Gate.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <system_error>

#include "RequestHead.hpp"
#include "Token.hpp"

namespace star::web_view {

namespace {
using SteadyClock = std::chrono::steady_clock;
// A relayed answer is read from the server only while this much of it waits for the client:
// a client that does not read holds the server's writer, which then times out, not memory.
constexpr size_t kRelayBuffer = 256 * 1024;
// Refusals and stops written to the log a second, at most (UntrustedText.hpp says why).
constexpr int kLogLinesPerSecond = 5;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string peerOf(const sockaddr_storage& sa) {
  char text[INET6_ADDRSTRLEN] = "?";
  if (sa.ss_family == AF_INET)
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in&>(sa).sin_addr, text, sizeof text);
  else if (sa.ss_family == AF_INET6)
    inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6&>(sa).sin6_addr, text, sizeof text);
  return text;
}

const char* reasonPhrase(int status) {
  switch (status) {
    case 200:
      return "OK";
    case 400:
      return "Bad Request";
    case 403:
      return "Forbidden";
    case 408:
      return "Request Timeout";
    case 413:
      return "Content Too Large";
    case 431:
      return "Request Header Fields Too Large";
    case 501:
      return "Not Implemented";
    case 502:
      return "Bad Gateway";
    case 503:
      return "Service Unavailable";
  }
  return "Error";
}

// Hop-by-hop headers, and the two the gate itself sets: never passed on from a client.
bool dropped(const std::string& name) {
  for (const char* n : {"Connection", "Keep-Alive", "Proxy-Connection", "TE", "Upgrade",
                        "Content-Length", "X-Star-Peer", "X-Star-Gate", "X-Star-Arrived"})
    if (equalsIgnoringCase(name, n)) return true;
  return false;
}
}  // namespace

struct Gate::Connection {
  enum class Phase { Reading, Connecting, Relaying, Closing };
  enum class Stream { None, WithoutToken, WithToken };
  uint64_t id = 0;
  int client = -1, upstream = -1;  // owned
  std::string peer;
  Phase phase = Phase::Reading;
  Stream stream = Stream::None;
  bool clientDoneSending = false;  // the client shut its side (it may still read)
  std::string in;                  // the request as read so far
  std::string toUpstream, toClient;
  size_t upSent = 0, downSent = 0;
  SteadyClock::time_point accepted, deadline;  // deadline: of Reading, Connecting, Closing

  ~Connection() {
    if (client >= 0) ::close(client);
    if (upstream >= 0) ::close(upstream);
  }
};

Gate::Gate(const Clock& clock, OnStop onStop, Logger logger)
    : clock_(clock),
      onStop_(std::move(onStop)),
      logger_(logger),
      refusals_(logger, kLogLinesPerSecond),
      stops_(logger, kLogLinesPerSecond) {}

Gate::~Gate() { stop(); }

Status Gate::listen() {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string where = config_.address + ":" + std::to_string(config_.port);
  if (::getaddrinfo(config_.address.c_str(), std::to_string(config_.port).c_str(), &hints,
                    &found) != 0 ||
      !found)
    return Status::Failure("cannot listen on " + where + ": not an address of this machine");
  std::unique_ptr<addrinfo, decltype(&::freeaddrinfo)> info(found, &::freeaddrinfo);
  listener_ = ::socket(found->ai_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  const int one = 1;
  if (listener_ >= 0) ::setsockopt(listener_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  if (listener_ < 0 || ::bind(listener_, found->ai_addr, found->ai_addrlen) != 0 ||
      ::listen(listener_, 512) != 0) {
    const std::string why = std::strerror(errno);
    stop();
    return Status::Failure("cannot listen on " + where + " (" + why +
                           ": in use, or not an address of this machine)");
  }
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  ::getsockname(listener_, reinterpret_cast<sockaddr*>(&bound), &len);
  port_ = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6&>(bound).sin6_port
                                            : reinterpret_cast<sockaddr_in&>(bound).sin_port);
  return Status::Ok();
}

// Loopback's three names, the bound address, the user's names: each once, with the port.
void Gate::allowHosts() {
  hosts_.clear();
  auto add = [&](const std::string& name) {
    const std::string n = lower(name);
    if (std::find(hosts_.begin(), hosts_.end(), n + ":" + std::to_string(port_)) != hosts_.end())
      return;
    hosts_.push_back(n + ":" + std::to_string(port_));
    if (port_ == 80) hosts_.push_back(n);
  };
  for (const char* n : {"127.0.0.1", "localhost", "[::1]"}) add(n);
  const std::string a = lower(config_.address);
  if (a != "0.0.0.0" && a != "::") add(a.find(':') != std::string::npos ? "[" + a + "]" : a);
  for (const std::string& n : config_.hostNames) add(n);
}

// A relayed connection takes three descriptors (the client's, the gate's to the server, the
// server's own): the limit stays well inside the process's, so that the gate never runs out.
void Gate::fitConnectionsToFileLimit() {
  if (rlimit fds{}; ::getrlimit(RLIMIT_NOFILE, &fds) == 0 && fds.rlim_cur != RLIM_INFINITY) {
    const long fit = std::max(16L, (long(fds.rlim_cur) - 256) / 3);
    if (fit < config_.maxConnections) {
      logger_->info("web view gate: at most {} connections (the open file limit is {})", fit,
                    long(fds.rlim_cur));
      config_.maxConnections = int(fit);
      config_.maxConnectionsPerAddress = std::min(config_.maxConnectionsPerAddress, int(fit));
    }
  }
}

Status Gate::start(const GateConfig& config) {
  config_ = config;
  if (Status s = listen(); !s) return s;
  allowHosts();
  fitConnectionsToFileLimit();
  wake_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_ < 0) {
    stop();
    return Status::Failure(std::string("the web view's gate: eventfd: ") + std::strerror(errno));
  }
  running_ = true;
  try {
    thread_ = std::thread([this] { run(); });
  } catch (const std::system_error& e) {
    running_ = false;
    stop();
    return Status::Failure(std::string("the web view's gate: no thread: ") + e.what());
  }
  return Status::Ok();
}

void Gate::stop() {
  running_ = false;
  if (wake_ >= 0) {
    const uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_, &one, sizeof one);
  }
  if (thread_.joinable()) thread_.join();
  connections_.clear();
  for (int* fd : {&listener_, &wake_})
    if (*fd >= 0) {
      ::close(*fd);
      *fd = -1;
    }
}

void Gate::run() {
  std::vector<pollfd> fds;
  std::vector<std::pair<uint64_t, bool>> owner;  // fds[i + 2]: connection id, upstream side
  while (running_) {
    fds.assign({{listener_, POLLIN, 0}, {wake_, POLLIN, 0}});
    owner.clear();
    for (const auto& [id, c] : connections_) {
      short ev = 0;
      if (!c->clientDoneSending && c->phase != Connection::Phase::Closing) ev |= POLLIN;
      if (c->downSent < c->toClient.size()) ev |= POLLOUT;
      fds.push_back({c->client, ev, 0});
      owner.emplace_back(id, false);
      if (c->upstream < 0) continue;
      short up = 0;
      if (c->phase == Connection::Phase::Connecting || c->upSent < c->toUpstream.size())
        up |= POLLOUT;
      if (c->phase == Connection::Phase::Relaying && c->toClient.size() < kRelayBuffer)
        up |= POLLIN;
      fds.push_back({c->upstream, up, 0});
      owner.emplace_back(id, true);
    }
    if (::poll(fds.data(), fds.size(), pollTimeoutMs()) < 0 && errno != EINTR) {
      logger_->error("web view gate: poll failed: {}", std::strerror(errno));
      return;
    }
    if (fds[1].revents) {
      uint64_t n;
      [[maybe_unused]] const ssize_t r = ::read(wake_, &n, sizeof n);
    }
    for (size_t i = 2; i < fds.size(); ++i) {
      if (!fds[i].revents) continue;
      const auto it = connections_.find(owner[i - 2].first);
      if (it == connections_.end()) continue;  // closed by an earlier event of this round
      if (owner[i - 2].second)
        onUpstream(*it->second, fds[i].revents);
      else
        onClient(*it->second, fds[i].revents);
    }
    if (fds[0].revents & POLLIN) acceptAll();
    expire();
  }
}

void Gate::acceptAll() {
  // A few at a time, each read at once: a Stop's bytes are usually there with its connection,
  // and answered before a burst of other connections could push it out.
  for (int round = 0; round < 32; ++round) {
    if (connections_.size() >= size_t(config_.maxConnections)) {
      makeRoomFor({});
      if (connections_.size() >= size_t(config_.maxConnections)) return;  // the backlog waits
    }
    sockaddr_storage sa{};
    socklen_t len = sizeof sa;
    const int fd =
        ::accept4(listener_, reinterpret_cast<sockaddr*>(&sa), &len, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) {
      if (errno == EINTR || errno == ECONNABORTED) continue;
      if (errno == EMFILE || errno == ENFILE) {
        // Out of descriptors: the oldest unfinished request makes room (else the listener
        // would stay readable and the loop spin).
        makeRoomFor({});
        refusals_.warn(
            "web view gate: out of file descriptors; dropped the oldest unfinished "
            "request");
      }
      return;
    }
    admit(fd, sa);
  }
}

void Gate::admit(int fd, const sockaddr_storage& from) {
  auto c = std::make_unique<Connection>();
  c->id = ++nextId_;
  c->client = fd;
  c->peer = peerOf(from);
  c->accepted = SteadyClock::now();
  c->deadline = c->accepted + config_.requestDeadline;
  // Past the address's limit its stale connections make room; the limit of all connections is
  // hard (acceptAll takes no more while it is reached and nothing can be let go).
  makeRoomFor(c->peer);
  Connection& admitted = *c;
  connections_.emplace(c->id, std::move(c));
  readRequest(admitted);
}

void Gate::makeRoomFor(const std::string& peer) {
  // The oldest connection that has been sending its request for a while goes: of this address
  // when the address is at its limit, of any when the gate is (peer empty: out of descriptors).
  // A connection younger than kFresh is spared: a burst of honest requests is not cut short.
  constexpr auto kFresh = std::chrono::milliseconds(100);
  const auto staleBefore = SteadyClock::now() - kFresh;
  auto oldestReading = [&](bool samePeer) {
    Connection* oldest = nullptr;
    for (const auto& [id, c] : connections_)
      if (c->phase == Connection::Phase::Reading && c->accepted < staleBefore &&
          (!samePeer || c->peer == peer) && (!oldest || c->accepted < oldest->accepted))
        oldest = c.get();
    return oldest;
  };
  size_t fromPeer = 0;
  for (const auto& [id, c] : connections_) fromPeer += c->peer == peer;
  if (!peer.empty() && fromPeer >= size_t(config_.maxConnectionsPerAddress))
    if (Connection* c = oldestReading(true)) close(c->id);
  if (peer.empty() || connections_.size() >= size_t(config_.maxConnections))
    if (Connection* c = oldestReading(false)) close(c->id);
}

void Gate::onClient(Connection& c, short revents) {
  if (revents & (POLLERR | POLLNVAL)) return close(c.id);
  if (revents & POLLIN) {
    if (c.phase == Connection::Phase::Reading) return readRequest(c);
    // Past its request a client has nothing more to say: what it sends is dropped, its end of
    // the connection noted (a page that went away is found by the next write).
    char buf[4096];
    const ssize_t n = ::recv(c.client, buf, sizeof buf, 0);
    if (n == 0) c.clientDoneSending = true;
    if (n < 0 && errno != EAGAIN && errno != EINTR) return close(c.id);
  }
  if ((revents & POLLHUP) && !(revents & POLLIN)) return close(c.id);
  if ((revents & POLLOUT) && c.downSent < c.toClient.size()) {
    const ssize_t n = ::send(c.client, c.toClient.data() + c.downSent,
                             c.toClient.size() - c.downSent, MSG_NOSIGNAL);
    if (n < 0 && errno != EAGAIN && errno != EINTR) return close(c.id);
    if (n > 0) c.downSent += size_t(n);
    if (c.downSent == c.toClient.size()) {
      c.toClient.clear();
      c.downSent = 0;
      if (c.phase == Connection::Phase::Closing) return close(c.id);
    }
  }
}

void Gate::readRequest(Connection& c) {
  const size_t most = config_.maxHeadBytes + config_.maxBodyBytes;
  char buf[8192];
  while (c.in.size() <= most) {
    const ssize_t n = ::recv(c.client, buf, sizeof buf, 0);
    if (n > 0) {
      c.in.append(buf, size_t(n));
      continue;
    }
    if (n == 0) c.clientDoneSending = true;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && errno != EAGAIN) return close(c.id);
    break;
  }
  const HeadParse p = parseRequestHead(c.in, config_.maxHeadBytes, config_.maxBodyBytes);
  if (p.kind == HeadParse::Kind::Bad) {
    refusals_.warn("web view gate: request from " + c.peer + " refused (" +
                   std::to_string(p.status) + "): " + p.error);
    return refuse(c, p.status, p.error);
  }
  const bool complete =
      p.kind == HeadParse::Kind::Complete && c.in.size() >= p.head.length + p.head.bodyLength;
  if (complete) return dispatch(c, p.head);
  if (c.clientDoneSending) close(c.id);  // it will never be complete
}

bool Gate::hostAllowed(const RequestHead& h, std::string& why) const {
  std::string names;
  for (const std::string& n : hosts_) names += (names.empty() ? "" : ", ") + n;
  const std::string* host = h.header("Host");
  if (!host || std::find(hosts_.begin(), hosts_.end(), lower(*host)) == hosts_.end()) {
    why = "Host '" + printable(host ? *host : std::string()) +
          "' is not a name of this web view (" + names + "; the property AllowedHosts adds names)";
    return false;
  }
  // A browser names the page a request comes from: only this server's own pages may send one.
  if (const std::string* origin = h.header("Origin")) {
    const std::string o = lower(*origin);
    const bool ours = o.rfind("http://", 0) == 0 &&
                      std::find(hosts_.begin(), hosts_.end(), o.substr(7)) != hosts_.end();
    if (!ours) {
      why = "Origin '" + printable(*origin) + "' is not this web view's (" + names + ")";
      return false;
    }
  }
  return true;
}

void Gate::dispatch(Connection& c, const RequestHead& h) {
  if (std::string why; !hostAllowed(h, why)) {
    refusals_.warn("web view gate: " + h.method + " " + printable(h.path) + " from " + c.peer +
                   " refused: " + why);
    return refuse(c, 403, why);
  }
  // Stop: here and now, on this thread, behind no other request; no body needed.
  if (h.method == "POST" && h.path == "/api/stop") {
    const std::string* page = h.header("X-Star-Page");
    const std::string source = "web view page " +
                               (page && !page->empty() ? printable(*page, 40) : std::string("?")) +
                               " at " + c.peer;
    onStop_(source, toSeconds(clock_.now()));
    stops_.warn("stop from " + source);
    return answer(c, 200, R"({"sent":"stop"})");
  }
  if (h.path == "/api/events") {
    const std::optional<std::string> token = h.queryValue("token");
    const bool withToken = token && !config_.token.empty() && tokenMatches(config_.token, *token);
    int open = 0, withoutToken = 0;
    for (const auto& [id, o] : connections_) {
      open += o->stream != Connection::Stream::None;
      withoutToken += o->stream == Connection::Stream::WithoutToken;
    }
    // Half the streams (at least one) are kept for pages with the token: pages without it,
    // whoever opens them, cannot lock the user out.
    const int reserved = std::max(1, config_.maxStreams / 2);
    const int forOthers = std::max(0, config_.maxStreams - reserved);
    if (open >= config_.maxStreams || (!withToken && withoutToken >= forOthers)) {
      const std::string why =
          withToken ? "already " + std::to_string(open) +
                          " pages stream from this web view (property MaxPages)"
                    : "already " + std::to_string(withoutToken) +
                          " pages without the token stream from this web view; the rest of "
                          "the MaxPages streams are kept for pages opened with the token";
      refusals_.warn("web view gate: event stream for " + c.peer + " refused: " + why);
      return refuse(c, 503, why);
    }
    c.stream = withToken ? Connection::Stream::WithToken : Connection::Stream::WithoutToken;
  }
  forward(c, h);
}

void Gate::forward(Connection& c, const RequestHead& h) {
  std::string out = h.method + " " + h.target + " HTTP/1.1\r\n";
  for (const auto& [name, value] : h.headers)
    if (!dropped(name)) out += name + ": " + value + "\r\n";
  char arrived[32];
  std::snprintf(arrived, sizeof arrived, "%.9f", toSeconds(clock_.now()));
  out += "Connection: close\r\nX-Star-Peer: " + c.peer +
         "\r\nX-Star-Gate: " + config_.upstreamSecret + "\r\nX-Star-Arrived: " + arrived +
         "\r\nContent-Length: " + std::to_string(h.bodyLength) + "\r\n\r\n";
  out.append(c.in, h.length, h.bodyLength);
  c.in.clear();
  c.in.shrink_to_fit();
  c.upstream = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  sockaddr_in to{};
  to.sin_family = AF_INET;
  to.sin_port = htons(uint16_t(config_.upstreamPort));
  to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (c.upstream < 0 || (::connect(c.upstream, reinterpret_cast<sockaddr*>(&to), sizeof to) != 0 &&
                         errno != EINPROGRESS))
    return refuse(c, 502, "the web view's server cannot be reached");
  c.toUpstream = std::move(out);
  c.phase = Connection::Phase::Connecting;
  c.deadline = SteadyClock::now() + config_.requestDeadline;
}

void Gate::onUpstream(Connection& c, short revents) {
  if (c.phase == Connection::Phase::Connecting) {
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(c.upstream, SOL_SOCKET, SO_ERROR, &err, &len);
    if (err != 0 || (revents & (POLLERR | POLLNVAL)))
      return refuse(c, 502, "the web view's server does not answer");
    c.phase = Connection::Phase::Relaying;
  }
  if ((revents & POLLOUT) && c.upSent < c.toUpstream.size()) {
    const ssize_t n = ::send(c.upstream, c.toUpstream.data() + c.upSent,
                             c.toUpstream.size() - c.upSent, MSG_NOSIGNAL);
    if (n < 0 && errno != EAGAIN && errno != EINTR) return close(c.id);
    if (n > 0) c.upSent += size_t(n);
  }
  if (!(revents & (POLLIN | POLLHUP | POLLERR))) return;
  char buf[16384];
  bool ended = false;
  while (c.toClient.size() < kRelayBuffer) {
    const ssize_t n = ::recv(c.upstream, buf, sizeof buf, 0);
    if (n > 0) {
      c.toClient.append(buf, size_t(n));
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    ended = n == 0 || errno != EAGAIN;
    break;
  }
  if (ended) {  // the server answered and closed (every request it gets says Connection: close)
    ::close(c.upstream);
    c.upstream = -1;
    c.phase = Connection::Phase::Closing;
    c.deadline = SteadyClock::now() + config_.requestDeadline;
    if (c.toClient.size() == c.downSent) return close(c.id);
  }
  if (c.downSent < c.toClient.size()) onClient(c, POLLOUT);  // forward at once, not next round
}

void Gate::answer(Connection& c, int status, const std::string& json) {
  c.toClient =
      "HTTP/1.1 " + std::to_string(status) + " " + reasonPhrase(status) +
      "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(json.size()) +
      "\r\nConnection: close\r\nCache-Control: no-store\r\nX-Content-Type-Options: "
      "nosniff\r\n\r\n" +
      json;
  c.downSent = 0;
  c.in.clear();
  if (c.upstream >= 0) {
    ::close(c.upstream);
    c.upstream = -1;
  }
  c.phase = Connection::Phase::Closing;
  c.deadline = SteadyClock::now() + config_.requestDeadline;
  onClient(c, POLLOUT);
}

void Gate::refuse(Connection& c, int status, const std::string& why) {
  answer(c, status, nlohmann::json{{"error", why}}.dump());
}

void Gate::close(uint64_t id) { connections_.erase(id); }

int Gate::pollTimeoutMs() const {
  auto next = SteadyClock::now() + std::chrono::seconds(1);
  for (const auto& [id, c] : connections_)
    if (c->phase != Connection::Phase::Relaying) next = std::min(next, c->deadline);
  const auto ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(next - SteadyClock::now()).count();
  return int(std::clamp<long long>(ms + 1, 0, 1000));
}

void Gate::expire() {
  const auto now = SteadyClock::now();
  std::vector<uint64_t> late;
  for (const auto& [id, c] : connections_)
    if (c->phase != Connection::Phase::Relaying && now >= c->deadline) late.push_back(id);
  for (uint64_t id : late) {
    const auto found = connections_.find(id);
    if (found == connections_.end()) continue;
    Connection& c = *found->second;
    if (c.phase == Connection::Phase::Reading && !c.in.empty()) {
      refusals_.warn("web view gate: request from " + c.peer + " not complete within " +
                     std::to_string(config_.requestDeadline.count()) + " ms: dropped");
      refuse(c, 408,
             "the request was not complete within " +
                 std::to_string(config_.requestDeadline.count()) + " ms");
      // A last chance to read the 408 (unless it went out at once, and the connection with it).
      if (const auto it = connections_.find(id); it != connections_.end())
        it->second->deadline = now + std::chrono::milliseconds(100);
    } else if (c.phase == Connection::Phase::Connecting) {
      refuse(c, 502, "the web view's server does not answer");
    } else {
      close(id);  // idle since it connected, or not reading its answer
    }
  }
}

}  // namespace star::web_view
