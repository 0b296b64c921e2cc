#pragma once
/// @file json.hpp
/// A small JSON object builder for result files (no dependency): keys in insertion order,
/// numbers with 17 significant digits (non-finite numbers become `null`), strings escaped.
///
///     JsonObject o;
///     o.add("ate_m", 1.36).add("alignment", "first").add("metrics", toJson(metrics));
///     writeJsonFile("out.json", o);

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

namespace lcl::eval {

class JsonObject {
 public:
  JsonObject& add(const std::string& key, double value);
  JsonObject& add(const std::string& key, int value);
  JsonObject& add(const std::string& key, std::size_t value);
  JsonObject& add(const std::string& key, bool value);
  JsonObject& add(const std::string& key, const std::string& value);
  JsonObject& add(const std::string& key, const char* value);
  JsonObject& add(const std::string& key, const JsonObject& value);
  /// An array of numbers.
  JsonObject& add(const std::string& key, const std::vector<double>& values);
  JsonObject& add(const std::string& key, const std::vector<std::size_t>& values);

  /// The object as text, indented by two spaces per level starting at `indent`.
  std::string str(int indent = 0) const;

 private:
  // Scalars and arrays already serialized; nested objects kept to be indented on output.
  std::vector<std::pair<std::string, std::string>> scalars_;
  std::vector<std::pair<std::string, JsonObject>> objects_;
  // Order of members: (false, index into scalars_) or (true, index into objects_).
  std::vector<std::pair<bool, std::size_t>> order_;
};

/// `value` as a JSON string literal (quoted, escaped).
std::string jsonQuote(const std::string& value);

/// Writes `object` to `path` atomically (lcl/io/atomic_file.hpp), with a final newline.
void writeJsonFile(const std::string& path, const JsonObject& object);

}  // namespace lcl::eval
