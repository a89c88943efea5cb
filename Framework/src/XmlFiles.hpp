#pragma once
// What the XML file readers (cfg, plugin cfg, deployment) share.
#include <tinyxml2.h>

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

}  // namespace star
