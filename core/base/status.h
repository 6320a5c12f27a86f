// Error tiers, as used everywhere in camloc:
//   1. expected failures (bad file, bad option) return a Status or Result<T> whose
//      message says what was wrong, where (file, line or byte offset, field) and what
//      was expected;
//   2. broken preconditions of a call throw camloc::CheckError (CAMLOC_CHECK);
//   3. internal invariants use assert().
#pragma once

#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>

namespace camloc {

class Status {
 public:
  Status() = default;  // ok
  static Status Ok() { return Status(); }
  static Status Error(std::string message) { return Status(std::move(message), false); }

  bool ok() const { return ok_; }
  const std::string& message() const { return message_; }
  explicit operator bool() const { return ok_; }

 private:
  Status(std::string message, bool ok) : ok_(ok), message_(std::move(message)) {}
  bool ok_ = true;
  std::string message_;
};

// A value or the message of why there is none.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Status status) : status_(std::move(status)) {  // NOLINT
    if (status_.ok()) status_ = Status::Error("internal: Result built from an ok Status");
  }
  static Result Error(std::string message) { return Result(Status::Error(std::move(message))); }

  bool ok() const { return value_.has_value(); }
  explicit operator bool() const { return ok(); }
  const Status& status() const { return status_; }
  const std::string& message() const { return status_.message(); }

  // Preconditions: ok(). Throws CheckError-like std::logic_error otherwise.
  // A temporary Result gives its value by value (moved out), so that
  // `for (auto& x : Make().value().items)` and `const auto& v = *Make();` hold the value
  // for as long as they use it rather than a reference into the destroyed Result. (`->`
  // on a temporary still points into it: fine within one expression, not to keep.)
  T& value() & { Require(); return *value_; }
  const T& value() const& { Require(); return *value_; }
  T value() && { Require(); return std::move(*value_); }
  T* operator->() { return &value(); }
  const T* operator->() const { return &value(); }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }
  T operator*() && { return std::move(*this).value(); }

 private:
  void Require() const {
    if (!value_) throw std::logic_error("Result::value() on an error: " + status_.message());
  }
  std::optional<T> value_;
  Status status_;
};

// Thrown when a caller breaks a documented precondition.
class CheckError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

namespace internal {
template <typename... Args>
std::string Concat(Args&&... args) {
  std::ostringstream s;
  (s << ... << args);
  return s.str();
}
inline const Status& ToStatus(const Status& s) { return s; }
template <typename T>
const Status& ToStatus(const Result<T>& r) { return r.status(); }
}  // namespace internal

}  // namespace camloc

#define CAMLOC_CHECK(cond, ...)                                                        \
  do {                                                                                 \
    if (!(cond))                                                                       \
      throw ::camloc::CheckError(::camloc::internal::Concat(                           \
          __FILE__, ":", __LINE__, ": check failed: " #cond " ", ##__VA_ARGS__));      \
  } while (0)

// Returns early from a function returning Status or Result<T> when `expr` failed.
#define CAMLOC_RETURN_IF_ERROR(expr)                 \
  do {                                               \
    auto _camloc_status = (expr);                    \
    if (!_camloc_status.ok()) return ::camloc::internal::ToStatus(_camloc_status); \
  } while (0)
