#pragma once
// Status and Expected<T>: every failure in STAR carries a reason a user can read.
#include <optional>
#include <string>
#include <utility>

namespace star {

class Status {
 public:
  static Status Ok() { return Status(); }
  static Status Failure(std::string reason) { return Status(std::move(reason)); }

  bool ok() const { return !reason_.has_value(); }
  explicit operator bool() const { return ok(); }
  // Empty when ok().
  const std::string& reason() const {
    static const std::string kNone;
    return reason_ ? *reason_ : kNone;
  }
  // Adds context in front of the reason ("while X: reason").
  Status prefixed(const std::string& context) const {
    return ok() ? *this : Failure(context + ": " + *reason_);
  }

 private:
  Status() = default;
  explicit Status(std::string reason) : reason_(std::move(reason)) {}
  std::optional<std::string> reason_;
};

template <class T>
class Expected {
 public:
  Expected(T value) : value_(std::move(value)) {}           // NOLINT: implicit on purpose
  Expected(Status failure) : error_(std::move(failure)) {}  // NOLINT: implicit on purpose

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T* operator->() { return &*value_; }
  const T* operator->() const { return &*value_; }
  const Status& status() const { return error_; }
  const std::string& reason() const { return error_.reason(); }

 private:
  std::optional<T> value_;
  Status error_ = Status::Ok();
};

}  // namespace star
