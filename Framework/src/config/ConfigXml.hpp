#pragma once
// What the framework's readers of cfg, plugin cfg and deployment files share beyond reading an
// XML file (star/XmlFile.hpp): the malformed-XML error, and a <component> element parsed into a
// ComponentConfig.
#include <tinyxml2.h>

#include <string>

#include "star/Config.hpp"
#include "star/XmlFile.hpp"

namespace star::detail {

// "FILE:LINE: malformed XML: what", for a document that did not parse.
Status malformedXml(const tinyxml2::XMLDocument& doc, const std::string& file);

// The children of a <component> element in another file (a deployment's layer over a cfg).
Expected<ComponentConfig> parseComponentElement(const tinyxml2::XMLElement& element,
                                                const std::string& file);

// A deployment's <transport name="..."> element with its <property> children.
Expected<TransportEntry> parseTransportElement(const tinyxml2::XMLElement& element,
                                               const std::string& file);

}  // namespace star::detail
