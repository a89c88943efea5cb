#include "Token.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>

namespace star::web_view {

Status checkToken(const std::string& token) {
  if (token.size() < 16) return Status::Failure("a token needs at least 16 characters");
  for (char c : token)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'))
      return Status::Failure("a token may hold only letters, digits, '-' and '_'");
  return Status::Ok();
}

std::string randomToken() {
  std::random_device rd;
  static const char hex[] = "0123456789abcdef";
  std::string t;
  for (int i = 0; i < 4; ++i) {
    const uint32_t v = rd();
    for (int k = 0; k < 8; ++k) t += hex[(v >> (4 * k)) & 0xf];
  }
  return t;
}

Expected<std::string> resolveToken(const std::string& fixed, const std::string& file) {
  if (!fixed.empty() && !file.empty())
    return Status::Failure("properties Token and TokenFile: give one of them, not both");
  if (!fixed.empty()) {
    if (Status bad = checkToken(fixed); !bad) return bad.prefixed("property Token");
    return fixed;
  }
  if (file.empty()) return randomToken();
  std::ifstream in(file);
  if (in) {
    std::string t;
    std::getline(in, t);
    while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
    if (Status bad = checkToken(t); !bad) return bad.prefixed("property TokenFile: '" + file + "'");
    return t;
  }
  // Created, never replaced: O_EXCL fails if another process made it meanwhile.
  const int fd = ::open(file.c_str(), O_WRONLY | O_CREAT | O_EXCL, S_IRUSR | S_IWUSR);
  if (fd < 0)
    return Status::Failure("property TokenFile: cannot create '" + file +
                           "': " + std::strerror(errno));
  const std::string t = randomToken();
  const std::string line = t + "\n";
  const bool written = ::write(fd, line.data(), line.size()) == ssize_t(line.size());
  ::close(fd);
  if (!written) return Status::Failure("property TokenFile: cannot write '" + file + "'");
  return t;
}

bool tokenMatches(const std::string& expected, const std::string& given) {
  unsigned char diff = expected.size() == given.size() ? 0 : 1;
  for (size_t i = 0; i < expected.size(); ++i)
    diff |= static_cast<unsigned char>(expected[i] ^ (i < given.size() ? given[i] : 0));
  return diff == 0;
}

}  // namespace star::web_view
