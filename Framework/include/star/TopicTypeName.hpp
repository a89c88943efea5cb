#pragma once
// How errors name the type a topic carries. A message header gives its type a stable name in
// one line, at global scope after the type, without pulling in the rest of the topic machinery:
//
//   STAR_TOPIC_TYPE_NAME(my::Count);  // named "my::Count", as written
//
// which specialises the template below (a name other than the type as written needs a
// specialisation by hand). Without one, the compiler's name for the type is used, demangled
// where the platform can.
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

// The specialisation of star::TopicTypeName for `Type`, naming it as written: the fully
// qualified name (my::Count, not Count), at global scope, followed by a semicolon.
#define STAR_TOPIC_TYPE_NAME(Type)             \
  template <>                                  \
  struct star::TopicTypeName<Type> {           \
    static std::string get() { return #Type; } \
  }
