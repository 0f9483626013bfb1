// A value-or-status result for code paths that must not throw (frame factories,
// codecs, parsers). The value is always default-initialised storage, so a Result
// is trivially cheap to return and never allocates.
#pragma once

#include <cassert>
#include <type_traits>
#include <utility>

namespace ilc::hal {

// S is an enum class whose success enumerator is S::kOk.
template <typename T, typename S>
class Result {
  static_assert(std::is_enum_v<S>, "Result status must be an enum");
  static_assert(std::is_default_constructible_v<T>, "Result value must be default-constructible");

 public:
  using value_type = T;
  using status_type = S;

  // Success.
  constexpr Result(const T& value) : status_(S::kOk), value_(value) {}  // NOLINT(google-explicit-constructor)
  constexpr Result(T&& value) : status_(S::kOk), value_(std::move(value)) {}  // NOLINT
  // Failure. Passing S::kOk here is a programming error (there is no value).
  constexpr Result(S status) : status_(status), value_() {  // NOLINT(google-explicit-constructor)
    assert(status != S::kOk && "Result(S::kOk) without a value");
  }

  [[nodiscard]] constexpr bool ok() const { return status_ == S::kOk; }
  [[nodiscard]] constexpr explicit operator bool() const { return ok(); }
  [[nodiscard]] constexpr S status() const { return status_; }

  // Precondition: ok(). In release builds a failed Result yields the
  // default-constructed value rather than undefined behaviour.
  [[nodiscard]] constexpr const T& value() const& {
    assert(ok() && "Result::value() on a failed result");
    return value_;
  }
  [[nodiscard]] constexpr T& value() & {
    assert(ok() && "Result::value() on a failed result");
    return value_;
  }
  [[nodiscard]] constexpr T value_or(const T& fallback) const { return ok() ? value_ : fallback; }

 private:
  S status_;
  T value_;
};

}  // namespace ilc::hal
