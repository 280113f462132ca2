#pragma once
// The one result of every fallible start-up path (opening a device, listening on a port, reading
// a file, loading a module, parsing a command line): a value, or one error that says what failed,
// where (config key, device path, file:line:column) and what is allowed. Nothing on the start-up
// path throws for bad input or a missing device, so a caller can collect every problem before it
// refuses to start.
//
//   util::Result<T>     a T or a message:  `return device;` / `return util::fail("...");`
//   util::Status        done or why not:   `return {};`     / `return util::fail("...");`
//   util::Result<T, E>  for a caller that needs more than the message (e.g. an exit status in E)
//
// Reading the value of a failed result is a programming error, not an input error: it prints
// the result's error and aborts instead of handing on a value that does not exist.
// (std::expected is C++23; g++ 12 lacks <expected>.)
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

namespace contourd::util {

/// An error on its way into a Result (as std::unexpected).
template <class E = std::string>
struct [[nodiscard]] Failure {
  E error;
};

/// `return util::fail("sensors.device: no IIO device 0: ...");`, or an error of another type for
/// a Result<T, E>. The Result converts it to its own error type.
template <class E>
Failure<std::decay_t<E>> fail(E&& error) {
  return {std::forward<E>(error)};
}

template <class T, class E = std::string>
class Result;

namespace detail {

template <class X>
struct is_result_or_failure : std::false_type {};
template <class T, class E>
struct is_result_or_failure<Result<T, E>> : std::true_type {};
template <class E>
struct is_result_or_failure<Failure<E>> : std::true_type {};

/// What a Result's error says when it is read on a result that has a value: nothing.
template <class E>
const E& no_error() {
  static const E none{};
  return none;
}

[[noreturn]] inline void misused(const char* what, const std::string* error) {
  std::fprintf(stderr, "contourd: util::Result: %s%s%s\n", what, error != nullptr ? ": " : "",
               error != nullptr ? error->c_str() : "");
  std::abort();
}

template <class E>
[[noreturn]] void value_of_failure(const E& error) {
  if constexpr (std::is_convertible_v<const E&, const std::string&>) {
    misused("the value of a failed result was read", &error);
  } else {
    misused("the value of a failed result was read", nullptr);
  }
}

}  // namespace detail

template <class T, class E>
class [[nodiscard]] Result {
  static_assert(!std::is_reference_v<T> && !std::is_reference_v<E>, "a Result owns what it holds");
  static_assert(std::is_default_constructible_v<E>, "error() of a result with a value is E{}");

 public:
  using value_type = T;
  using error_type = E;

  /// A value: `return device;`.
  template <class U = T>
  Result(U&& value)  // NOLINT(google-explicit-constructor): `return value;`
      requires(std::is_constructible_v<T, U&&> &&
               !detail::is_result_or_failure<std::remove_cvref_t<U>>::value)
      : state_(std::in_place_index<0>, std::forward<U>(value)) {}

  /// An error: `return util::fail(...)`.
  template <class F>
  Result(Failure<F>&& failure)  // NOLINT(google-explicit-constructor): `return util::fail(...);`
      requires std::is_constructible_v<E, F&&>
      : state_(std::in_place_index<1>, std::move(failure.error)) {}

  /// The value handed on as what it converts to: a device opened as a derived type, handed on as
  /// one of its interfaces (Result<unique_ptr<Derived>> to Result<unique_ptr<Base>>).
  template <class U>
  Result(Result<U, E>&& other)  // NOLINT(google-explicit-constructor): an upcast
      requires(!std::is_same_v<U, T> && std::is_constructible_v<T, U&&>)
      : state_(other.ok() ? State(std::in_place_index<0>, std::move(other.value()))
                          : State(std::in_place_index<1>, std::move(std::get<1>(other.state_)))) {}

  bool ok() const { return state_.index() == 0; }

  /// The value; a failed result aborts (see the top of this file).
  T& value() & {
    if (T* v = std::get_if<0>(&state_)) return *v;
    detail::value_of_failure(error());
  }
  const T& value() const& {
    if (const T* v = std::get_if<0>(&state_)) return *v;
    detail::value_of_failure(error());
  }
  /// The value moved out, once; a failed result aborts.
  T take() { return std::move(value()); }

  /// Why it failed; E{} ("" for a message) when ok().
  const E& error() const {
    if (const E* e = std::get_if<1>(&state_)) return *e;
    return detail::no_error<E>();
  }

 private:
  template <class, class>
  friend class Result;
  using State = std::variant<T, E>;

  State state_;
};

/// Done, or why not: `return {};` is done.
template <class E>
class [[nodiscard]] Result<void, E> {
  static_assert(std::is_default_constructible_v<E>, "error() of a done status is E{}");

 public:
  using value_type = void;
  using error_type = E;

  Result() = default;

  /// An error: `return util::fail(...)`.
  template <class F>
  Result(Failure<F>&& failure)  // NOLINT(google-explicit-constructor): `return util::fail(...);`
      requires std::is_constructible_v<E, F&&> : error_(std::move(failure.error)) {}

  bool ok() const { return !error_.has_value(); }
  /// Why it failed; E{} ("" for a message) when ok().
  const E& error() const { return error_ ? *error_ : detail::no_error<E>(); }

 private:
  std::optional<E> error_;
};

using Status = Result<void>;

}  // namespace contourd::util
