#pragma once
// Reading an XML cfg file the way the framework's readers do: errors name the file and line
// ("file:line: what"), unknown attributes are refused. For plugins with a cfg file of their
// own (e.g. a collision scene); the user links tinyxml2 itself.
#include <tinyxml2.h>

#include <initializer_list>
#include <string>

#include "star/Status.hpp"

namespace star {

// tinyxml2 could not read the file at all (missing, unreadable, a folder): not an XML error.
inline bool cannotRead(tinyxml2::XMLError err) {
  return err == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
         err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
         err == tinyxml2::XML_ERROR_FILE_READ_ERROR;
}

// "FILE:LINE: malformed XML: what", for every reader alike. tinyxml2 gives line 0 for an empty
// document; the error is then at line 1, where the content should have started.
inline Status malformedXml(const tinyxml2::XMLDocument& doc, const std::string& file) {
  const bool empty = doc.ErrorID() == tinyxml2::XML_ERROR_EMPTY_DOCUMENT;
  const int line = doc.ErrorLineNum() > 0 ? doc.ErrorLineNum() : 1;
  const std::string what = empty ? "the file has no XML element"
                                 : (doc.ErrorStr() ? doc.ErrorStr() : "unknown XML error");
  return Status::Failure(file + ":" + std::to_string(line) + ": malformed XML: " + what);
}

// Loads `path` into `doc`: "cannot open cfg file" or "path:line: malformed XML: ...".
inline Status loadXmlFile(tinyxml2::XMLDocument& doc, const std::string& path) {
  const tinyxml2::XMLError err = doc.LoadFile(path.c_str());
  if (cannotRead(err)) return Status::Failure(path + ": cannot open cfg file");
  if (err != tinyxml2::XML_SUCCESS) return malformedXml(doc, path);
  return Status::Ok();
}

// "file:line: what", the line of `e` (0 without one).
inline Status xmlFailure(const std::string& file, const tinyxml2::XMLElement* e,
                         const std::string& what) {
  return Status::Failure(file + ":" + std::to_string(e ? e->GetLineNum() : 0) + ": " + what);
}

// Only the listed attributes are allowed; `required` ones must be present.
inline Status checkXmlAttributes(const std::string& file, const tinyxml2::XMLElement* e,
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
