#pragma once
// Expected-like result for failures that are part of normal operation (bad file, bad field).
// C++20 has no std::expected; this is the minimal subset the project needs.

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace aotrack::core {

// An expected failure: a human-readable message naming the input (file, line, field, argument).
struct Error {
  std::string message;
};

template <typename T>
class Result {
 public:
  Result(T value) : v_(std::move(value)) {}      // NOLINT(google-explicit-constructor)
  Result(Error error) : v_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  bool ok() const { return std::holds_alternative<T>(v_); }
  explicit operator bool() const { return ok(); }

  // Precondition: ok(). Calling these on an error is a programmer error.
  const T& value() const& { return std::get<T>(v_); }
  T& value() & { return std::get<T>(v_); }
  T&& value() && { return std::get<T>(std::move(v_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

  // Precondition: !ok().
  const Error& error() const { return std::get<Error>(v_); }

 private:
  std::variant<T, Error> v_;
};

// Several failures' messages as one: "a; b; c" (or joined by `separator`).
inline std::string join_messages(const std::vector<std::string>& messages,
                                 const std::string& separator = "; ") {
  std::string s;
  for (std::size_t i = 0; i < messages.size(); ++i) s += (i ? separator : "") + messages[i];
  return s;
}

}  // namespace aotrack::core

// Early returns in functions returning a Result or a Status: AOTRACK_TRY(x, expr) binds x to the
// value of a Result or returns its error; AOTRACK_CHECK(expr) returns the error of a failed
// Result or Status.
#define AOTRACK_TRY(var, expr)          \
  auto var##_r = (expr);                \
  if (!var##_r) return var##_r.error(); \
  auto var = std::move(*var##_r)

#define AOTRACK_CHECK(expr)     \
  do {                          \
    auto s_ = (expr);           \
    if (!s_) return s_.error(); \
  } while (0)
