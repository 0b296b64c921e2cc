#pragma once
/// @file exceptions.hpp
/// Typed exceptions for misuse of the public API. Every message carries the offending value,
/// key, file or line. Expected numerical outcomes (a solver that did not converge) are reported
/// in Summary/Result structs instead; these are for inputs a caller must fix.

#include <cstddef>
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

/// Malformed input file. The message reads `file:line: problem`.
class ParseError : public Error {
 public:
  ParseError(std::string file, std::size_t line, const std::string& problem)
      : Error(file + ":" + std::to_string(line) + ": " + problem),
        file_(std::move(file)),
        line_(line) {}
  const std::string& file() const { return file_; }
  std::size_t line() const { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

}  // namespace lcl
