#pragma once
// Each subcommand of the `lcl` tool lives in its own <name>_command.cpp and registers itself
// on the top-level CLI11 app here. A command reports failure by throwing: main() turns every
// exception into one line on stderr and a non-zero exit.

#include <CLI/CLI.hpp>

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

/// A number option that must be finite and > 0 ("must be a number > 0, got '0'").
inline CLI::Validator positiveFiniteNumber() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        const double value = std::strtod(text.c_str(), &end);
        if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(value) ||
            !(value > 0.0)) {
          return "must be a number > 0, got '" + text + "'";
        }
        return "";
      },
      "NUM>0");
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
