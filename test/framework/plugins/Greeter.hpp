#pragma once
// Interfaces used only by the plugin-loader tests.
#include <string>

#include "star/Functionality.hpp"

namespace startest {

class Greeter : public star::Functionality {
 public:
  static constexpr const char* kInterfaceName = "startest::Greeter";
  virtual std::string greet(const std::string& who) const = 0;
};

class Other : public star::Functionality {
 public:
  static constexpr const char* kInterfaceName = "startest::Other";
};

}  // namespace startest
