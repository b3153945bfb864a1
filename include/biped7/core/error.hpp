#pragma once
/// \file error.hpp
/// The exception channel of biped7: configuration-time problems (a bad URDF, a bad YAML key, a
/// gait the robot cannot walk) throw a biped7::Error carrying the offending parameter and its
/// value. The per-sample path never throws; it reports failure through its return value.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

namespace biped7 {

/// What kind of problem an Error reports; the CLI maps it to its exit status
/// (docs/conventions.md: 3 invalid input, 4 infeasible request).
enum class ErrorKind {
  invalid_input,  ///< a parameter, the URDF or the YAML is wrong (exit 3)
  infeasible,     ///< the request is well formed but cannot be met (exit 4)
};

/// `text` on one line: each control character (a line end, a tab, an escape, DEL) written as its
/// C escape, `\n`, `\t` or `\xHH`, so that a name or a value quoted from a file or an argument
/// can never break an error message in two or drive the terminal.
inline std::string one_line(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      static const char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[byte >> 4];
      out += hex[byte & 0xf];
    }
  }
  return out;
}

/// A configuration-time error. `what()` is one line a user can act on: it names the
/// parameter, its value and what would be valid, e.g.
/// "step_length = 1.5 m is out of reach: the leg reaches at most 0.58 m at hip_height_min = 0.6 m".
/// The message is kept as one_line() of what it is given.
class Error : public std::runtime_error {
 public:
  /// \param parameter the key, flag, file, link or joint at fault (e.g. "step_length")
  /// \param value     its offending value as text (e.g. "1.5 m")
  /// \param message   the whole one-line message
  Error(std::string parameter, std::string value, const std::string& message,
        ErrorKind kind = ErrorKind::invalid_input)
      : std::runtime_error(one_line(message)),
        parameter_(std::move(parameter)),
        value_(std::move(value)),
        kind_(kind) {}

  const std::string& parameter() const noexcept { return parameter_; }
  const std::string& value() const noexcept { return value_; }
  ErrorKind kind() const noexcept { return kind_; }

 private:
  std::string parameter_;
  std::string value_;
  ErrorKind kind_;
};

/// A request that is well formed but cannot be met: an unreachable pose, a ZMP that leaves the
/// support polygon where it was asked to stay inside, an optimizer with no feasible point.
class InfeasibleError : public Error {
 public:
  InfeasibleError(std::string parameter, std::string value, const std::string& message)
      : Error(std::move(parameter), std::move(value), message, ErrorKind::infeasible) {}
};

/// The shortest decimal text that reads back to the same double ("0.3", not
/// "0.29999999999999999"), for error messages and YAML output. "nan", "inf", "-inf" otherwise.
inline std::string format_value(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  // Plain notation for everyday magnitudes ("10", not "1e+01"), exponents only beyond them.
  const double magnitude = std::abs(value);
  const bool plain = magnitude == 0 || (magnitude >= 1e-5 && magnitude < 1e15);
  char buffer[40];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buffer, sizeof buffer, "%.*g", precision, value);
    const bool has_exponent = std::strchr(buffer, 'e') != nullptr;
    if (std::strtod(buffer, nullptr) == value && (!plain || !has_exponent)) break;
  }
  return buffer;
}

}  // namespace biped7
