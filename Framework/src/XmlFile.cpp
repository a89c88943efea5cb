#include "XmlFiles.hpp"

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

Status loadXmlFile(tinyxml2::XMLDocument& doc, const std::string& path, const std::string& kind) {
  const tinyxml2::XMLError err = doc.LoadFile(path.c_str());
  // Not an XML error: the file could not be read at all.
  if (err == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
      err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
      err == tinyxml2::XML_ERROR_FILE_READ_ERROR)
    return Status::Failure(path + ": cannot open " + kind);
  if (err != tinyxml2::XML_SUCCESS) return detail::malformedXml(doc, path);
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
