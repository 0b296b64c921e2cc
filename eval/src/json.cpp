#include "lcl/eval/json.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "lcl/io/atomic_file.hpp"

namespace lcl::eval {
namespace {

std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

}  // namespace

std::string jsonQuote(const std::string& value) {
  std::string out = "\"";
  for (const char c : value) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buffer[8];
          std::snprintf(buffer, sizeof(buffer), "\\u%04x", static_cast<unsigned>(c));
          out += buffer;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

JsonObject& JsonObject::add(const std::string& key, double value) {
  order_.emplace_back(false, scalars_.size());
  scalars_.emplace_back(key, number(value));
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, int value) {
  order_.emplace_back(false, scalars_.size());
  scalars_.emplace_back(key, std::to_string(value));
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, std::size_t value) {
  order_.emplace_back(false, scalars_.size());
  scalars_.emplace_back(key, std::to_string(value));
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, bool value) {
  order_.emplace_back(false, scalars_.size());
  scalars_.emplace_back(key, value ? "true" : "false");
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const std::string& value) {
  order_.emplace_back(false, scalars_.size());
  scalars_.emplace_back(key, jsonQuote(value));
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const char* value) {
  return add(key, std::string(value));
}

JsonObject& JsonObject::add(const std::string& key, const JsonObject& value) {
  order_.emplace_back(true, objects_.size());
  objects_.emplace_back(key, value);
  return *this;
}

namespace {

template <typename T, typename Format>
std::string arrayText(const std::vector<T>& values, Format format) {
  std::string text = "[";
  for (std::size_t k = 0; k < values.size(); ++k) text += (k ? ", " : "") + format(values[k]);
  return text + "]";
}

}  // namespace

JsonObject& JsonObject::add(const std::string& key, const std::vector<double>& values) {
  order_.emplace_back(false, scalars_.size());
  scalars_.emplace_back(key, arrayText(values, [](double v) { return number(v); }));
  return *this;
}

JsonObject& JsonObject::add(const std::string& key, const std::vector<std::size_t>& values) {
  order_.emplace_back(false, scalars_.size());
  scalars_.emplace_back(key, arrayText(values, [](std::size_t v) { return std::to_string(v); }));
  return *this;
}

std::string JsonObject::str(int indent) const {
  if (order_.empty()) return "{}";
  const std::string inner(static_cast<std::size_t>(2 * (indent + 1)), ' ');
  std::string out = "{\n";
  for (std::size_t k = 0; k < order_.size(); ++k) {
    const auto [is_object, index] = order_[k];
    const std::string& key = is_object ? objects_[index].first : scalars_[index].first;
    out += inner + jsonQuote(key) + ": ";
    out += is_object ? objects_[index].second.str(indent + 1) : scalars_[index].second;
    out += k + 1 < order_.size() ? ",\n" : "\n";
  }
  return out + std::string(static_cast<std::size_t>(2 * indent), ' ') + "}";
}

void writeJsonFile(const std::string& path, const JsonObject& object) {
  io::writeFileAtomically(path, [&](std::ostream& os) { os << object.str() << '\n'; });
}

}  // namespace lcl::eval
