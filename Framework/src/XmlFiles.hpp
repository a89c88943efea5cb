#pragma once
// What the XML file readers (cfg, plugin cfg, deployment) share: see star/XmlFile.hpp.
#include "star/XmlFile.hpp"
