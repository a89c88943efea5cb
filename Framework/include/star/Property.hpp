#pragma once
// Typed, documented, validated configuration values. A property's text form is what a cfg file
// or `--set` holds; parsing and validation errors say what was expected, and the caller adds
// where (file, line, key).
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "star/Status.hpp"

namespace star {

// A pose in the base frame: metres, and roll pitch yaw in radians about the fixed x, y, z axes.
struct PoseRPY {
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
};

// Text codecs for the property types. parse() leaves `out` untouched on failure.
template <class T>
struct PropertyCodec;

#define STAR_DECLARE_CODEC(T)                           \
  template <>                                           \
  struct PropertyCodec<T> {                             \
    static const char* typeName();                      \
    static Status parse(std::string_view text, T& out); \
    static std::string format(const T& value);          \
  };
STAR_DECLARE_CODEC(bool)
STAR_DECLARE_CODEC(int)
STAR_DECLARE_CODEC(double)
STAR_DECLARE_CODEC(std::string)
STAR_DECLARE_CODEC(std::vector<double>)
STAR_DECLARE_CODEC(PoseRPY)
STAR_DECLARE_CODEC(std::vector<PoseRPY>)  // poses separated by ';'
#undef STAR_DECLARE_CODEC

enum class Need { Optional, Required };

class PropertyBase {
 public:
  PropertyBase(std::string name, std::string unit, std::string doc, Need need)
      : name_(std::move(name)), unit_(std::move(unit)), doc_(std::move(doc)), need_(need) {}
  virtual ~PropertyBase() = default;
  PropertyBase(const PropertyBase&) = delete;
  PropertyBase& operator=(const PropertyBase&) = delete;

  const std::string& name() const { return name_; }
  const std::string& unit() const { return unit_; }
  const std::string& doc() const { return doc_; }
  bool required() const { return need_ == Need::Required; }
  // True once a value came from a cfg or an override.
  bool isSet() const { return set_; }

  virtual const char* typeName() const = 0;
  virtual std::string valueText() const = 0;
  virtual std::string defaultText() const = 0;
  // Parses and validates; on failure the value is unchanged and the reason says why.
  virtual Status setFromText(std::string_view text) = 0;
  virtual void resetToDefault() = 0;

 protected:
  bool set_ = false;

 private:
  std::string name_, unit_, doc_;
  Need need_;
};

// Ok when a value is acceptable, else what is wrong with it.
template <class T>
using Validator = std::function<Status(const T&)>;

template <class T>
class VProperty final : public PropertyBase {
 public:
  using Validator = star::Validator<T>;

  VProperty(std::string name, T defaultValue, std::string unit, std::string doc,
            Validator validator = {}, Need need = Need::Optional)
      : PropertyBase(std::move(name), std::move(unit), std::move(doc), need),
        default_(defaultValue),
        value_(std::move(defaultValue)),
        validator_(std::move(validator)) {}

  const T& get() const { return value_; }
  const T& operator()() const { return value_; }

  Status set(const T& value) {
    if (validator_) {
      if (Status problem = validator_(value); !problem) return problem;
    }
    value_ = value;
    set_ = true;
    return Status::Ok();
  }

  const char* typeName() const override { return PropertyCodec<T>::typeName(); }
  std::string valueText() const override { return PropertyCodec<T>::format(value_); }
  std::string defaultText() const override { return PropertyCodec<T>::format(default_); }
  Status setFromText(std::string_view text) override {
    T parsed{};
    Status s = PropertyCodec<T>::parse(text, parsed);
    if (!s) return s;
    return set(parsed);
  }
  void resetToDefault() override {
    value_ = default_;
    set_ = false;
  }

 private:
  T default_;
  T value_;
  Validator validator_;
};

// Ready-made validators.
namespace valid {
Validator<double> inRange(double lo, double hi);
Validator<double> positive();
Validator<int> inRange(int lo, int hi);
Validator<std::string> oneOf(std::vector<std::string> choices);
Validator<std::vector<double>> sizeIs(size_t n);
Validator<std::vector<double>> sizeIsAndPositive(size_t n);
// Every value finite and > 0, however many (the count is checked where it is known).
Validator<std::vector<double>> allPositive();
Validator<std::vector<PoseRPY>> notEmpty();
}  // namespace valid

// The properties of one owner (component, activity, functionality), in declaration order.
class PropertySet {
 public:
  // Throws std::logic_error on a duplicate name: that is a programming error.
  void add(PropertyBase& p);
  PropertyBase* find(std::string_view name) const;
  const std::vector<PropertyBase*>& all() const { return props_; }
  // Names, for "known properties are: ..." in error messages.
  std::string names() const;

 private:
  std::vector<PropertyBase*> props_;
};

}  // namespace star
