#include "Token.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <cstdio>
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

namespace {

// As ssh does with a private key: a token file that another user owns, or that others may read
// or write, may hold a token of someone else's choosing, or have been read: refused.
Expected<std::string> readTokenFile(int fd, const std::string& file) {
  const std::string where = "property TokenFile: '" + file + "'";
  struct stat st {};
  if (::fstat(fd, &st) != 0) return Status::Failure(where + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) return Status::Failure(where + " is not a regular file");
  if (st.st_uid != ::geteuid())
    return Status::Failure(where + " is owned by uid " + std::to_string(st.st_uid) +
                           ", not by this user (uid " + std::to_string(::geteuid()) +
                           "): refused, it may hold a token of someone else's choosing");
  if (st.st_mode & (S_IRWXG | S_IRWXO)) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", unsigned(st.st_mode & 07777));
    return Status::Failure(where + " has mode " + mode +
                           ": others may read or change it (chmod 600 it, or delete it to have a "
                           "new one made)");
  }
  std::string text(256, '\0');
  const ssize_t n = ::read(fd, text.data(), text.size());
  if (n < 0) return Status::Failure(where + ": " + std::strerror(errno));
  text.resize(size_t(n));
  std::string t = text.substr(0, text.find('\n'));
  while (!t.empty() && (t.back() == '\r' || t.back() == ' ')) t.pop_back();
  if (Status bad = checkToken(t); !bad) return bad.prefixed(where);
  return t;
}

}  // namespace

Expected<std::string> resolveToken(const std::string& fixed, const std::string& file) {
  if (!fixed.empty() && !file.empty())
    return Status::Failure("properties Token and TokenFile: give one of them, not both");
  if (!fixed.empty()) {
    if (Status bad = checkToken(fixed); !bad) return bad.prefixed("property Token");
    return fixed;
  }
  if (file.empty()) return randomToken();
  // Non-blocking and not through a link: a FIFO or a link planted in its place is refused, not
  // waited on or followed.
  const int existing = ::open(file.c_str(), O_RDONLY | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC);
  if (existing >= 0) {
    Expected<std::string> t = readTokenFile(existing, file);
    ::close(existing);
    return t;
  }
  if (errno != ENOENT)
    return Status::Failure("property TokenFile: cannot open '" + file + "': " +
                           std::strerror(errno));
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
