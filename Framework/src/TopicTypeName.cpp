#include "star/TopicTypeName.hpp"

#include <cxxabi.h>

#include <cstdlib>
#include <memory>

namespace star {

std::string readableTypeName(const std::type_info& type) {
  int status = 0;
  const std::unique_ptr<char, void (*)(void*)> demangled(
      abi::__cxa_demangle(type.name(), nullptr, nullptr, &status), std::free);
  return status == 0 && demangled ? std::string(demangled.get()) : std::string(type.name());
}

}  // namespace star
