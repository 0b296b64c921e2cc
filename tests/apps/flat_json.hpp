#pragma once
// A strict parser for the flat JSON objects `lcl optimize --json` writes: one object whose
// values are strings, numbers, true, false or null. Anything else is a parse failure.

#include <cctype>
#include <cstdlib>
#include <map>
#include <optional>
#include <string>

namespace lcl::apps::testing {

/// Field name -> raw JSON value text (strings unescaped, without quotes).
using FlatJson = std::map<std::string, std::string>;

class FlatJsonParser {
 public:
  explicit FlatJsonParser(const std::string& text) : s_(text) {}

  std::optional<FlatJson> parse() {
    FlatJson object;
    skipSpace();
    if (!consume('{')) return std::nullopt;
    skipSpace();
    if (consume('}')) return finish(object);
    while (true) {
      std::string key;
      std::string value;
      skipSpace();
      if (!string(key)) return std::nullopt;
      skipSpace();
      if (!consume(':')) return std::nullopt;
      skipSpace();
      if (!scalar(value) || object.count(key)) return std::nullopt;
      object[key] = value;
      skipSpace();
      if (consume('}')) return finish(object);
      if (!consume(',')) return std::nullopt;
    }
  }

 private:
  std::optional<FlatJson> finish(const FlatJson& object) {
    skipSpace();
    if (i_ != s_.size()) return std::nullopt;
    return object;
  }
  void skipSpace() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool consume(char c) {
    if (i_ < s_.size() && s_[i_] == c) {
      ++i_;
      return true;
    }
    return false;
  }
  bool string(std::string& out) {
    if (!consume('"')) return false;
    while (i_ < s_.size() && s_[i_] != '"') {
      if (static_cast<unsigned char>(s_[i_]) < 0x20) return false;
      if (s_[i_] == '\\') {
        if (++i_ >= s_.size()) return false;
        if (s_[i_] == 'u') {
          if (i_ + 4 >= s_.size()) return false;
          out += static_cast<char>(std::strtol(s_.substr(i_ + 1, 4).c_str(), nullptr, 16));
          i_ += 5;
          continue;
        }
        if (std::string("\"\\/bfnrt").find(s_[i_]) == std::string::npos) return false;
      }
      out += s_[i_++];
    }
    return consume('"');
  }
  bool scalar(std::string& out) {
    if (i_ < s_.size() && s_[i_] == '"') return string(out);
    for (const char* word : {"true", "false", "null"}) {
      if (s_.compare(i_, std::string(word).size(), word) == 0) {
        out = word;
        i_ += out.size();
        return true;
      }
    }
    // JSON number: -?(0|[1-9][0-9]*)(\.[0-9]+)?([eE][+-]?[0-9]+)?
    const std::size_t start = i_;
    consume('-');
    if (consume('0')) {
    } else if (!digits()) {
      return false;
    }
    if (consume('.') && !digits()) return false;
    if (consume('e') || consume('E')) {
      if (!consume('+')) consume('-');
      if (!digits()) return false;
    }
    out = s_.substr(start, i_ - start);
    return true;
  }
  bool digits() {
    const std::size_t start = i_;
    while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) ++i_;
    return i_ > start;
  }

  const std::string& s_;
  std::size_t i_ = 0;
};

}  // namespace lcl::apps::testing
