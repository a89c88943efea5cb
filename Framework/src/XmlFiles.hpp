#pragma once
// What the XML file readers (cfg, plugin cfg, deployment) share.
#include <tinyxml2.h>

namespace star {

// tinyxml2 could not read the file at all (missing, unreadable, a folder): not an XML error.
inline bool cannotRead(tinyxml2::XMLError err) {
  return err == tinyxml2::XML_ERROR_FILE_NOT_FOUND ||
         err == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
         err == tinyxml2::XML_ERROR_FILE_READ_ERROR;
}

}  // namespace star
