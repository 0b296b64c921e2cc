#pragma once
/// @file exceptions.hpp
/// Typed exceptions for misuse of the public API. Every message carries the offending value,
/// key, file or line. Expected numerical outcomes (a solver that did not converge) are reported
/// in Summary/Result structs instead; these are for inputs a caller must fix.

#include <cstddef>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace lcl {

/// Base of every exception lcl throws.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A parameter or argument outside its valid range (message names it and its value).
class InvalidArgument : public Error {
 public:
  using Error::Error;
};

/// A key that was looked up but is not present.
class KeyNotFound : public Error {
 public:
  using Error::Error;
};

/// A key inserted twice.
class DuplicateKey : public Error {
 public:
  using Error::Error;
};

/// A value read as a type other than the one stored.
class TypeMismatch : public Error {
 public:
  using Error::Error;
};

/// The linear system is singular: a variable, or the whole graph (gauge), is unconstrained.
/// The message names the variable and the likely cause.
class IndeterminantSystem : public Error {
 public:
  using Error::Error;
};

/// A measurement, covariance or value that is not finite, or a matrix that must be positive
/// definite and is not.
class NumericalError : public Error {
 public:
  using Error::Error;
};

/// `value` for a message: 6 significant digits, so that 1e-9 does not read as 0.000000.
inline std::string numberForMessage(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

/// `text` fit for a one-line message: control bytes as `\xNN`, cut after `max_bytes` bytes
/// with "...". Problems quote the input's tokens, which may be binary or very long.
inline std::string printableExcerpt(const std::string& text, std::size_t max_bytes = 240) {
  static const char* const kHex = "0123456789abcdef";
  std::string out;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const bool continuation = (static_cast<unsigned char>(text[k]) & 0xC0) == 0x80;
    if (out.size() >= max_bytes && !continuation) return out + "...";  // whole UTF-8 characters
    const auto c = static_cast<unsigned char>(text[k]);
    if (c < 0x20 || c == 0x7f) {
      out += "\\x";
      out += kHex[c >> 4];
      out += kHex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

/// Malformed input file. The message reads `file:line: problem`, the problem made printable
/// and at most a few hundred bytes long (printableExcerpt).
class ParseError : public Error {
 public:
  ParseError(std::string file, std::size_t line, const std::string& problem)
      : Error(file + ":" + std::to_string(line) + ": " + printableExcerpt(problem)),
        file_(std::move(file)),
        line_(line),
        problem_(problem) {}
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }
  /// The problem as given, before what() quoted it short and printable.
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  std::size_t line_;
  std::string problem_;
};

}  // namespace lcl
