#include "RequestHead.hpp"

#include <cctype>
#include <charconv>

namespace star::web_view {

bool equalsIgnoringCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i])))
      return false;
  return true;
}

const std::string* RequestHead::header(std::string_view name) const {
  for (const auto& [n, v] : headers)
    if (equalsIgnoringCase(n, name)) return &v;
  return nullptr;
}

std::optional<std::string> RequestHead::queryValue(std::string_view name) const {
  std::string_view q = query;
  while (!q.empty()) {
    const size_t amp = q.find('&');
    const std::string_view pair = q.substr(0, amp);
    const size_t eq = pair.find('=');
    if (pair.substr(0, eq) == name)
      return std::string(eq == std::string_view::npos ? std::string_view() : pair.substr(eq + 1));
    if (amp == std::string_view::npos) break;
    q.remove_prefix(amp + 1);
  }
  return std::nullopt;
}

namespace {

HeadParse bad(int status, std::string why) {
  HeadParse p;
  p.kind = HeadParse::Kind::Bad;
  p.status = status;
  p.error = std::move(why);
  return p;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

bool isToken(std::string_view s) {
  if (s.empty()) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) ||
          std::string_view("!#$%&'*+-.^_`|~").find(c) != std::string_view::npos))
      return false;
  return true;
}

// The request line: METHOD SP TARGET SP HTTP/1.x.
bool parseRequestLine(std::string_view line, RequestHead& h) {
  const size_t a = line.find(' ');
  const size_t b = a == std::string_view::npos ? a : line.find(' ', a + 1);
  if (b == std::string_view::npos) return false;
  const std::string_view version = line.substr(b + 1);
  h.method = std::string(line.substr(0, a));
  h.target = std::string(line.substr(a + 1, b - a - 1));
  if (!isToken(h.method) || h.target.empty() || h.target.front() != '/' ||
      (version != "HTTP/1.1" && version != "HTTP/1.0"))
    return false;
  for (char c : h.target)
    if (c <= 0x20 || c > 0x7e) return false;
  const size_t q = h.target.find('?');
  h.path = h.target.substr(0, q);
  h.query = q == std::string::npos ? std::string() : h.target.substr(q + 1);
  return true;
}

}  // namespace

HeadParse parseRequestHead(std::string_view bytes, size_t maxHead, size_t maxBody) {
  const size_t end = bytes.find("\r\n\r\n");
  const bool tooLong = end == std::string_view::npos ? bytes.size() > maxHead : end + 4 > maxHead;
  if (tooLong)
    return bad(431, "the request's head is longer than " + std::to_string(maxHead) + " bytes");
  if (end == std::string_view::npos) return {};
  HeadParse p;
  RequestHead& h = p.head;
  h.length = end + 4;
  std::string_view rest = bytes.substr(0, end + 2);
  size_t eol = rest.find("\r\n");
  if (!parseRequestLine(rest.substr(0, eol), h)) return bad(400, "malformed request line");
  rest.remove_prefix(eol + 2);
  while (!rest.empty()) {
    eol = rest.find("\r\n");
    const std::string_view line = rest.substr(0, eol);
    rest.remove_prefix(eol + 2);
    const size_t colon = line.find(':');
    if (colon == std::string_view::npos || !isToken(line.substr(0, colon)))
      return bad(400, "malformed header line");
    const std::string_view value = trim(line.substr(colon + 1));
    for (char c : value)
      if ((c < 0x20 && c != '\t') || c == 0x7f) return bad(400, "a control character in a header");
    h.headers.emplace_back(std::string(line.substr(0, colon)), std::string(value));
  }
  if (h.header("Transfer-Encoding"))
    return bad(501, "request bodies with a Transfer-Encoding are not taken: send Content-Length");
  size_t lengths = 0;
  for (const auto& kv : h.headers) lengths += equalsIgnoringCase(kv.first, "Content-Length");
  if (lengths > 1) return bad(400, "more than one Content-Length");
  if (const std::string* cl = h.header("Content-Length")) {
    size_t n = 0;
    const auto [ptr, ec] = std::from_chars(cl->data(), cl->data() + cl->size(), n);
    if (ec != std::errc() || ptr != cl->data() + cl->size() || cl->empty())
      return bad(400, "malformed Content-Length");
    if (n > maxBody)
      return bad(413, "the request's body is longer than " + std::to_string(maxBody) + " bytes");
    h.bodyLength = n;
  }
  p.kind = HeadParse::Kind::Complete;
  return p;
}

}  // namespace star::web_view
