#pragma once
// STAR's one error convention. Every failure carries a message that says what and where, for
// the user; a caller that acts differently on different failures also gets a code naming them.
//   Status          ok, or the message why not (configuration, lifecycle, I/O).
//   Expected<T>     a T, or the Status why there is none (tl::expected: value() is checked).
//   Result<Code>    a code (its first enumerator is success) and a message: KinematicsResult,
//                   ArmResult, where the kind of failure is part of the answer.
// A check that must not allocate (it runs in a periodic task) returns a plain value with a code
// and no text, and a describe() turns it into words only when it failed (JointLimitCheck,
// CollisionResult).
#include <optional>
#include <string>
#include <tl/expected.hpp>
#include <utility>

namespace star {

class Status {
 public:
  static Status Ok() { return Status(); }
  static Status Failure(std::string message) { return Status(std::move(message)); }

  bool ok() const { return !message_.has_value(); }
  explicit operator bool() const { return ok(); }
  // Empty when ok().
  const std::string& message() const {
    static const std::string kNone;
    return message_ ? *message_ : kNone;
  }
  // Adds context in front of the message ("while X: message").
  Status prefixed(const std::string& context) const {
    return ok() ? *this : Failure(context + ": " + *message_);
  }

 private:
  Status() = default;
  explicit Status(std::string message) : message_(std::move(message)) {}
  std::optional<std::string> message_;
};

// tl::expected<T, Status> that a failed Status converts into, so that a function returning
// Expected<T> writes `return Status::Failure("...")` as every other function does. value() on
// a failure throws tl::bad_expected_access (reading a value that is not there is a programming
// error, caught); * and -> are unchecked, for use after ok().
template <class T>
class Expected : public tl::expected<T, Status> {
  using Base = tl::expected<T, Status>;

 public:
  Expected(T value) : Base(std::move(value)) {}  // NOLINT: implicit on purpose
  Expected(Status failure)                       // NOLINT: implicit on purpose
      : Base(tl::unexpect,
             failure.ok() ? Status::Failure("a failure without a message") : std::move(failure)) {}

  bool ok() const { return this->has_value(); }
  // Ok when there is a value.
  Status status() const { return ok() ? Status::Ok() : this->error(); }
  // Empty when there is a value.
  const std::string& message() const {
    static const std::string kNone;
    return ok() ? kNone : this->error().message();
  }
};

template <class C>
struct Result {
  using Code = C;
  Code code{};          // the first enumerator is success
  std::string message;  // what and where, for the user; empty on success
  bool ok() const { return code == Code{}; }
  Status status() const { return ok() ? Status::Ok() : Status::Failure(message); }

  static Result success() { return {}; }
  static Result failure(Code c, std::string why) { return {c, std::move(why)}; }
};

}  // namespace star
