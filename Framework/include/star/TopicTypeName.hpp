#pragma once
// How errors name the type a topic carries. A message header gives its type a stable name by
// specialising the template, without pulling in the rest of the topic machinery:
//
//   template <>
//   struct star::TopicTypeName<my::Count> {
//     static std::string get() { return "my::Count"; }
//   };
//
// Without one, the compiler's name for the type is used, demangled where the platform can.
#include <string>
#include <typeinfo>

namespace star {

// The type's name as written in C++ ("std::vector<double>"), or the compiler's mangled name
// when it cannot be demangled.
std::string readableTypeName(const std::type_info& type);

template <class T>
struct TopicTypeName {
  static std::string get() { return readableTypeName(typeid(T)); }
};

}  // namespace star
