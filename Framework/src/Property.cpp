#include "star/Property.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace star {

namespace {

std::string_view trim(std::string_view s) {
  const char* ws = " \t\r\n";
  const size_t b = s.find_first_not_of(ws);
  if (b == std::string_view::npos) return {};
  const size_t e = s.find_last_not_of(ws);
  return s.substr(b, e - b + 1);
}

std::vector<std::string_view> splitWhitespace(std::string_view s) {
  std::vector<std::string_view> out;
  size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    size_t j = i;
    while (j < s.size() && !std::isspace(static_cast<unsigned char>(s[j]))) ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

Status parseFiniteDouble(std::string_view token, double& out) {
  const std::string t(token);
  if (t.empty()) return Status::Failure("expected a number, got nothing");
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return Status::Failure("'" + t + "' is not a number");
  // ERANGE: past the largest double (strtod gives inf), or below the smallest normal one:
  // 1e-310 is a subnormal and kept; what rounds to 0 is said to.
  if (errno == ERANGE && std::fabs(v) > 1.0)
    return Status::Failure("'" + t + "' is not a finite number (beyond the largest double)");
  if (errno == ERANGE && v == 0.0)
    return Status::Failure("'" + t + "' is too small: it rounds to 0");
  if (std::isnan(v) || std::isinf(v))
    return Status::Failure("'" + t + "' is not a finite number (NaN and inf are refused)");
  out = v;
  return Status::Ok();
}

Status parseNumbers(std::string_view text, std::vector<double>& out) {
  std::vector<double> values;
  for (std::string_view tok : splitWhitespace(text)) {
    double v = 0;
    Status s = parseFiniteDouble(tok, v);
    if (!s) return s;
    values.push_back(v);
  }
  out = std::move(values);
  return Status::Ok();
}

std::string formatDouble(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

const char* PropertyCodec<bool>::typeName() { return "bool"; }
Status PropertyCodec<bool>::parse(std::string_view text, bool& out) {
  const std::string_view t = trim(text);
  if (t == "true" || t == "1") {
    out = true;
  } else if (t == "false" || t == "0") {
    out = false;
  } else {
    return Status::Failure("expected true or false, got '" + std::string(t) + "'");
  }
  return Status::Ok();
}
std::string PropertyCodec<bool>::format(const bool& v) { return v ? "true" : "false"; }

const char* PropertyCodec<int>::typeName() { return "int"; }
Status PropertyCodec<int>::parse(std::string_view text, int& out) {
  const std::string t(trim(text));
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(t.c_str(), &end, 10);
  if (t.empty() || end != t.c_str() + t.size())
    return Status::Failure("expected an integer, got '" + t + "'");
  if (errno == ERANGE || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    return Status::Failure("integer '" + t + "' is out of range");
  out = static_cast<int>(v);
  return Status::Ok();
}
std::string PropertyCodec<int>::format(const int& v) { return std::to_string(v); }

const char* PropertyCodec<double>::typeName() { return "double"; }
Status PropertyCodec<double>::parse(std::string_view text, double& out) {
  return parseFiniteDouble(trim(text), out);
}
std::string PropertyCodec<double>::format(const double& v) { return formatDouble(v); }

const char* PropertyCodec<std::string>::typeName() { return "string"; }
Status PropertyCodec<std::string>::parse(std::string_view text, std::string& out) {
  out = std::string(trim(text));
  return Status::Ok();
}
std::string PropertyCodec<std::string>::format(const std::string& v) { return v; }

const char* PropertyCodec<std::vector<double>>::typeName() { return "list of doubles"; }
Status PropertyCodec<std::vector<double>>::parse(std::string_view text, std::vector<double>& out) {
  return parseNumbers(text, out);
}
std::string PropertyCodec<std::vector<double>>::format(const std::vector<double>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? " " : "") + formatDouble(v[i]);
  return s;
}

const char* PropertyCodec<PoseRPY>::typeName() { return "pose (x y z roll pitch yaw)"; }
Status PropertyCodec<PoseRPY>::parse(std::string_view text, PoseRPY& out) {
  std::vector<double> v;
  Status s = parseNumbers(text, v);
  if (!s) return s;
  if (v.size() != 6)
    return Status::Failure("expected 6 numbers 'x y z roll pitch yaw' (m, rad), got " +
                           std::to_string(v.size()) + " in '" + std::string(trim(text)) + "'");
  out = PoseRPY{v[0], v[1], v[2], v[3], v[4], v[5]};
  return Status::Ok();
}
std::string PropertyCodec<PoseRPY>::format(const PoseRPY& p) {
  return PropertyCodec<std::vector<double>>::format({p.x, p.y, p.z, p.roll, p.pitch, p.yaw});
}

const char* PropertyCodec<std::vector<PoseRPY>>::typeName() {
  return "poses (x y z roll pitch yaw; ...)";
}
Status PropertyCodec<std::vector<PoseRPY>>::parse(std::string_view text,
                                                  std::vector<PoseRPY>& out) {
  std::vector<PoseRPY> poses;
  size_t start = 0;
  for (;;) {
    const size_t end = text.find(';', start);
    const std::string_view part = trim(text.substr(start, end - start));
    const bool last = end == std::string_view::npos;
    if (!part.empty() || !last) {  // a trailing ';' is allowed, an empty middle entry is not
      PoseRPY p;
      Status s = PropertyCodec<PoseRPY>::parse(part, p);
      if (!s) return s.prefixed("pose " + std::to_string(poses.size() + 1));
      poses.push_back(p);
    }
    if (last) break;
    start = end + 1;
  }
  out = std::move(poses);
  return Status::Ok();
}
std::string PropertyCodec<std::vector<PoseRPY>>::format(const std::vector<PoseRPY>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "; " : "") + PropertyCodec<PoseRPY>::format(v[i]);
  return s;
}

namespace valid {
Validator<double> inRange(double lo, double hi) {
  return [lo, hi](const double& v) -> Status {
    if (v < lo || v > hi)
      return Status::Failure(formatDouble(v) + " is out of range [" + formatDouble(lo) + ", " +
                             formatDouble(hi) + "]");
    return Status::Ok();
  };
}
Validator<double> positive() {
  return [](const double& v) -> Status {
    if (v > 0) return Status::Ok();
    return Status::Failure(formatDouble(v) + " is out of range: must be > 0");
  };
}
Validator<int> inRange(int lo, int hi) {
  return [lo, hi](const int& v) -> Status {
    if (v < lo || v > hi)
      return Status::Failure(std::to_string(v) + " is out of range [" + std::to_string(lo) + ", " +
                             std::to_string(hi) + "]");
    return Status::Ok();
  };
}
Validator<std::string> oneOf(std::vector<std::string> choices) {
  return [choices](const std::string& v) -> Status {
    std::string list;
    for (const auto& c : choices) {
      if (c == v) return Status::Ok();
      list += (list.empty() ? "" : ", ") + c;
    }
    return Status::Failure("'" + v + "' is not one of: " + list);
  };
}
Validator<std::vector<double>> sizeIs(size_t n) {
  return [n](const std::vector<double>& v) -> Status {
    if (v.size() != n)
      return Status::Failure("expected " + std::to_string(n) + " values, got " +
                             std::to_string(v.size()));
    return Status::Ok();
  };
}
Validator<std::vector<double>> sizeIsAndPositive(size_t n) {
  return [n](const std::vector<double>& v) -> Status {
    if (v.size() != n)
      return Status::Failure("expected " + std::to_string(n) + " values, got " +
                             std::to_string(v.size()));
    for (size_t i = 0; i < v.size(); ++i)
      if (!(v[i] > 0)) return Status::Failure("value " + std::to_string(i + 1) + " must be > 0");
    return Status::Ok();
  };
}
Validator<std::vector<double>> allPositive() {
  return [](const std::vector<double>& v) -> Status {
    for (size_t i = 0; i < v.size(); ++i)
      if (!(v[i] > 0) || !std::isfinite(v[i]))
        return Status::Failure("value " + std::to_string(i + 1) + " (" + formatDouble(v[i]) +
                               ") must be finite and > 0");
    return Status::Ok();
  };
}
Validator<std::vector<PoseRPY>> notEmpty() {
  return [](const std::vector<PoseRPY>& v) -> Status {
    return v.empty() ? Status::Failure("expected at least one pose") : Status::Ok();
  };
}
}  // namespace valid

void PropertySet::add(PropertyBase& p) {
  if (find(p.name())) throw std::logic_error("duplicate property '" + p.name() + "'");
  props_.push_back(&p);
}

PropertyBase* PropertySet::find(std::string_view name) const {
  for (PropertyBase* p : props_)
    if (p->name() == name) return p;
  return nullptr;
}

std::string PropertySet::names() const {
  std::string s;
  for (const PropertyBase* p : props_) s += (s.empty() ? "" : ", ") + p->name();
  return s.empty() ? "(none)" : s;
}

}  // namespace star
