#pragma once
// Each subcommand of the `lcl` tool lives in its own <name>_command.cpp and registers itself
// on the top-level CLI11 app here. A command reports failure by throwing: main() turns every
// exception into one line on stderr and a non-zero exit.

#include <CLI/CLI.hpp>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <string>

namespace lcl::apps {

/// An integer option that must be >= 1, with a short message ("must be an integer >= 1, got
/// '-3'"; CLI11's PositiveNumber prints its whole double range and allows 0).
inline CLI::Validator positiveInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        std::size_t used = 0;
        long value = 0;
        try {
          value = std::stol(text, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used == 0 || used != text.size() || value < 1) {
          return "must be an integer >= 1, got '" + text + "'";
        }
        return "";
      },
      "INT>=1");
}

/// A number option that must be finite and pass `accept` ("must be <requirement>, got '0'").
template <typename Accept>
CLI::Validator finiteNumber(Accept accept, const std::string& requirement,
                            const std::string& description) {
  return CLI::Validator(
      [accept, requirement](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const double value = std::strtod(text.c_str(), &end);
        // ERANGE: beyond a double, or so small that it became 0 or lost its precision.
        if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE ||
            !std::isfinite(value) || !accept(value)) {
          return "must be " + requirement + ", got '" + text + "'";
        }
        return "";
      },
      description);
}

/// A number option that must be finite and > 0 ("must be a number > 0, got '0'").
inline CLI::Validator positiveFiniteNumber() {
  return finiteNumber([](double value) { return value > 0.0; }, "a number > 0", "NUM>0");
}

/// A fraction: a number in [0, 1].
inline CLI::Validator fractionNumber() {
  return finiteNumber([](double value) { return value >= 0.0 && value <= 1.0; },
                      "a number in [0, 1]", "NUM in [0, 1]");
}

/// An output path option that must not be empty ("must be a path, got ''"); an empty value
/// would silently write nothing.
inline CLI::Validator nonEmptyPath() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        return text.empty() ? std::string("must be a path, got ''") : std::string();
      },
      "PATH");
}

void addOptimizeCommand(CLI::App& app);
void addFuseCommand(CLI::App& app);
void addEvalCommand(CLI::App& app);
void addSynthCommand(CLI::App& app);

}  // namespace lcl::apps
