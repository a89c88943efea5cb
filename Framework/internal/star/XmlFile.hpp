#pragma once
// Reading an XML file the way the framework's readers do: errors name the file and line
// ("file:line: what"), unknown attributes are refused. For the plugins of this tree with a cfg
// file of their own (the collision scene), through the target star_framework_xml. The functions
// take tinyxml2's types, so this header is not installed: a public header names no tinyxml2.
#include <initializer_list>
#include <string>

#include "star/Status.hpp"

namespace tinyxml2 {
class XMLDocument;
class XMLElement;
}  // namespace tinyxml2

namespace star {

// The whole text of the file `path`, for every file STAR opens by name (cfg, deployment, URDF,
// scene): opened without blocking and read only if it is a regular file. A FIFO would block in
// open() forever, deaf to SIGINT and SIGTERM (and a SIGHUP reload with it); a folder or a device
// is no file either. "PATH: cannot open KIND: why" or "PATH: not a regular file (a FIFO), so
// not a KIND" (without the last part when `kind` is empty).
Expected<std::string> readRegularFile(const std::string& path,
                                      const std::string& kind = "cfg file");

// "a FIFO", "a folder", "a device", "a socket": what a stat() mode that is not a regular file is.
const char* fileTypeName(unsigned mode);

// Loads `path` into `doc` (read by readRegularFile): "PATH: cannot open KIND ..." or
// "PATH:LINE: malformed XML: what". `kind` says what the file is for ("cfg file").
Status loadXmlFile(tinyxml2::XMLDocument& doc, const std::string& path,
                   const std::string& kind = "cfg file");

// "file:line: what", the line of `e` (0 without one).
Status xmlFailure(const std::string& file, const tinyxml2::XMLElement* e, const std::string& what);

// Only the listed attributes are allowed; `required` ones must be present.
Status checkXmlAttributes(const std::string& file, const tinyxml2::XMLElement* e,
                          std::initializer_list<const char*> allowed,
                          std::initializer_list<const char*> required);

}  // namespace star
