#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "config/ConfigXml.hpp"

namespace star {

namespace detail {

// tinyxml2 gives line 0 for an empty document; the error is then at line 1, where the content
// should have started.
Status malformedXml(const tinyxml2::XMLDocument& doc, const std::string& file) {
  const bool empty = doc.ErrorID() == tinyxml2::XML_ERROR_EMPTY_DOCUMENT;
  const int line = doc.ErrorLineNum() > 0 ? doc.ErrorLineNum() : 1;
  const std::string what = empty ? "the file has no XML element"
                                 : (doc.ErrorStr() ? doc.ErrorStr() : "unknown XML error");
  return Status::Failure(file + ":" + std::to_string(line) + ": malformed XML: " + what);
}

}  // namespace detail

const char* fileTypeName(unsigned mode) {
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a plain file";
}

namespace {

struct OpenFile {
  int fd;
  OpenFile(const OpenFile&) = delete;
  OpenFile& operator=(const OpenFile&) = delete;
  ~OpenFile() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

Expected<std::string> readRegularFile(const std::string& path, const std::string& kind) {
  // O_NONBLOCK: open() of a FIFO without a writer returns at once instead of waiting.
  const OpenFile file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
  const int fd = file.fd;
  if (fd < 0) return Status::Failure(path + ": cannot open " + kind + ": " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0)
    return Status::Failure(path + ": cannot open " + kind + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    return Status::Failure(path + ": not a regular file (" + fileTypeName(st.st_mode) + ")" +
                           (kind.empty() ? "" : ", so not a " + kind));
  std::string text;
  char buffer[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) break;
    if (n < 0) {
      if (errno == EINTR) continue;
      return Status::Failure(path + ": cannot read " + kind + ": " + std::strerror(errno));
    }
    text.append(buffer, static_cast<size_t>(n));
  }
  return text;
}

Status loadXmlFile(tinyxml2::XMLDocument& doc, const std::string& path, const std::string& kind) {
  auto text = readRegularFile(path, kind);
  if (!text) return text.status();
  if (doc.Parse(text->data(), text->size()) != tinyxml2::XML_SUCCESS)
    return detail::malformedXml(doc, path);
  return Status::Ok();
}

Status xmlFailure(const std::string& file, const tinyxml2::XMLElement* e, const std::string& what) {
  return Status::Failure(file + ":" + std::to_string(e ? e->GetLineNum() : 0) + ": " + what);
}

Status checkXmlAttributes(const std::string& file, const tinyxml2::XMLElement* e,
                          std::initializer_list<const char*> allowed,
                          std::initializer_list<const char*> required) {
  for (const tinyxml2::XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    bool known = false;
    for (const char* k : allowed) known = known || std::string(k) == a->Name();
    if (!known)
      return xmlFailure(
          file, e, std::string("unknown attribute '") + a->Name() + "' on <" + e->Name() + ">");
  }
  for (const char* r : required)
    if (!e->Attribute(r))
      return xmlFailure(file, e, std::string("<") + e->Name() + "> needs attribute '" + r + "'");
  return Status::Ok();
}

}  // namespace star
