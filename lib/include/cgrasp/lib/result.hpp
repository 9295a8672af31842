// Result<T>: a value or a Status, for functions on real-time paths that must not throw.
//
// Real-time safety: no allocation beyond what T itself does.
#pragma once

#include <cstdlib>
#include <optional>
#include <utility>

#include "cgrasp/lib/status.hpp"

namespace cgrasp::lib {

template <typename T>
class [[nodiscard]] Result {
 public:
  // A value: implicit so that `return value;` works.
  Result(T value) : value_(std::move(value)) {}  // NOLINT(google-explicit-constructor)
  // An error: implicit so that `return status;` works. An ok Status is a bug (no value).
  Result(Status status) : status_(status) {  // NOLINT(google-explicit-constructor)
    if (status_.ok()) status_ = Status(ErrorCode::kInternal, "Result built from an ok Status");
  }

  [[nodiscard]] bool ok() const noexcept { return value_.has_value(); }
  explicit operator bool() const noexcept { return ok(); }
  [[nodiscard]] const Status& status() const noexcept { return status_; }

  // Precondition: ok(). Accessing the value of an error aborts: it is a caller bug.
  T& value() & {
    check();
    return *value_;
  }
  const T& value() const& {
    check();
    return *value_;
  }
  T&& value() && {
    check();
    return std::move(*value_);
  }
  T* operator->() {
    check();
    return &*value_;
  }
  const T* operator->() const {
    check();
    return &*value_;
  }
  T& operator*() & { return value(); }
  const T& operator*() const& { return value(); }

  template <typename U>
  T value_or(U&& fallback) const& {
    return ok() ? *value_ : static_cast<T>(std::forward<U>(fallback));
  }

 private:
  void check() const {
    if (!value_) std::abort();
  }
  std::optional<T> value_;
  Status status_;
};

}  // namespace cgrasp::lib

// Declares `lhs` from the value of the Result `expr`, or returns its Status.
#define CGRASP_CONCAT_INNER_(a, b) a##b
#define CGRASP_CONCAT_(a, b) CGRASP_CONCAT_INNER_(a, b)
// lhs is a declaration ("const auto x") that parentheses would break.
// NOLINTBEGIN(bugprone-macro-parentheses)
#define CGRASP_ASSIGN_OR_RETURN(lhs, expr) \
  CGRASP_ASSIGN_OR_RETURN_IMPL_(CGRASP_CONCAT_(cgrasp_result_, __LINE__), lhs, expr)
#define CGRASP_ASSIGN_OR_RETURN_IMPL_(tmp, lhs, expr) \
  auto tmp = (expr);                                  \
  if (!tmp.ok()) return tmp.status();                 \
  lhs = std::move(tmp).value()
// NOLINTEND(bugprone-macro-parentheses)
