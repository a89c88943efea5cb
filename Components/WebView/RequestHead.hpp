#pragma once
// An HTTP/1.1 request's head (request line and headers), read by the gate before anything else
// sees the request. Only what the gate decides on is parsed; the bytes go on unchanged.
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace star::web_view {

struct RequestHead {
  std::string method, target, path, query;                   // target = path ['?' query]
  std::vector<std::pair<std::string, std::string>> headers;  // as sent (names keep their case)
  size_t length = 0;      // bytes of the head, the blank line included
  size_t bodyLength = 0;  // Content-Length (none: 0, as RFC 9112 says for requests)

  // The value of the first header of that name (compared without case), if any.
  const std::string* header(std::string_view name) const;
  // The value of `name=` in the query, if any (not decoded: tokens need no decoding).
  std::optional<std::string> queryValue(std::string_view name) const;
};

struct HeadParse {
  enum class Kind { Incomplete, Complete, Bad } kind = Kind::Incomplete;
  RequestHead head;  // Complete
  int status = 0;    // Bad: the HTTP status to answer with
  std::string error;
};

// Parses the head at the start of `bytes`. Incomplete while the blank line has not come and
// `bytes` is within maxHead; Bad (with 400, 413, 431 or 501) for what the gate does not take:
// a malformed line, a head or body over the limits, a chunked or otherwise encoded body.
HeadParse parseRequestHead(std::string_view bytes, size_t maxHead, size_t maxBody);

bool equalsIgnoringCase(std::string_view a, std::string_view b);

}  // namespace star::web_view
