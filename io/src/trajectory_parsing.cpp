#include "trajectory_parsing.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "lcl/core/exceptions.hpp"

namespace lcl::io::detail {
namespace {

// The white space splitFields splits on (std::isspace in the C locale): a line of a form
// feed is blank, not a line of no fields.
constexpr const char* kWhiteSpace = " \t\r\n\v\f";

std::string trim(const std::string& s) {
  const std::size_t begin = s.find_first_not_of(kWhiteSpace);
  if (begin == std::string::npos) return "";
  const std::size_t end = s.find_last_not_of(kWhiteSpace);
  return s.substr(begin, end - begin + 1);
}

/// The shortest text that reads back as `value` (0.1, not 0.10000000000000001): a message
/// must tell two timestamps apart without printing noise digits.
std::string formatNumber(double value) {
  char text[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

}  // namespace

std::vector<DataLine> readDataLines(const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw Error("cannot read '" + path + "': it is a directory");
  }
  std::ifstream in(path);
  if (!in) throw Error("cannot open '" + path + "': " + std::strerror(errno));
  std::vector<DataLine> lines;
  std::string text;
  std::size_t number = 0;
  while (std::getline(in, text)) {
    ++number;
    if (number == 1 && text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // byte order mark
    const std::string trimmed = trim(text);
    if (trimmed.empty() || trimmed[0] == '#') continue;
    lines.push_back({number, trimmed});
  }
  if (in.bad()) throw Error("cannot read '" + path + "'");
  return lines;
}

std::vector<std::string> splitFields(const std::string& text, char separator) {
  std::vector<std::string> fields;
  if (separator == ' ') {
    std::istringstream is(text);
    std::string field;
    while (is >> field) fields.push_back(field);
    return fields;
  }
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(separator, begin);
    fields.push_back(trim(text.substr(begin, end - begin)));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return fields;
}

bool parseDecimal(std::string_view text, double& value) {
  // from_chars (no locale, several times faster than strtod) takes no leading '+', which some
  // writers print ("+0.000"), and no hexadecimal unless asked.
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  const char* const end = text.data() + text.size();
  std::from_chars_result parsed = std::from_chars(text.data(), end, value);
  if (parsed.ec == std::errc::result_out_of_range) {
    // Beyond a double's range: inf (which the callers reject) or the nearest small value.
    long double wide = 0.0L;
    parsed = std::from_chars(text.data(), end, wide);
    if (parsed.ec == std::errc::result_out_of_range ||  // beyond a long double's too: inf
        std::fabs(wide) > std::numeric_limits<double>::max()) {
      value = !text.empty() && text[0] == '-' ? -HUGE_VAL : HUGE_VAL;
      parsed.ec = std::errc();
    } else {
      value = static_cast<double>(wide);
    }
  }
  return parsed.ec == std::errc() && parsed.ptr == end;
}

std::vector<double> parseNumbers(const std::string& path, const DataLine& line,
                                 const std::vector<std::string>& fields, std::size_t first_column) {
  std::vector<double> numbers(fields.size());
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (!parseDecimal(fields[k], numbers[k])) {
      throw ParseError(
          path, line.number,
          "column " + std::to_string(k + first_column) + " '" + fields[k] + "' is not a number");
    }
    if (!std::isfinite(numbers[k])) {
      throw ParseError(
          path, line.number,
          "column " + std::to_string(k + first_column) + " '" + fields[k] + "' is not finite");
    }
  }
  return numbers;
}

bool isNanosecondTime(const std::string& field) {
  // Only digits, as many as a nanosecond stamp since 1970 has; one too large for int64 is
  // still one (secondsOfNanosecondTime names the overflow at its line).
  constexpr std::size_t kMinDigits = 16;
  return field.size() >= kMinDigits && field.find_first_not_of("0123456789") == std::string::npos &&
         field.find_first_not_of('0') != std::string::npos;
}

double secondsOfNanosecondTime(const std::string& path, const DataLine& line,
                               const std::string& field) {
  std::int64_t ns = 0;
  if (!parseInteger(field, &ns)) {
    const bool digits_only =
        !field.empty() && field.find_first_not_of("0123456789") == std::string::npos;
    throw ParseError(
        path, line.number,
        "time '" + field + "' is not integer nanoseconds" +
            (digits_only ? " within 64 bits (up to 9223372036854775807, the year 2262)" : ""));
  }
  constexpr std::int64_t kNsPerS = 1000000000;
  return static_cast<double>(ns / kNsPerS) + static_cast<double>(ns % kNsPerS) * 1e-9;
}

bool parseInteger(const std::string& field, std::int64_t* value) {
  if (field.empty()) return false;
  const std::size_t first = field[0] == '-' ? 1 : 0;
  if (first == field.size()) return false;
  for (std::size_t k = first; k < field.size(); ++k) {
    if (field[k] < '0' || field[k] > '9') return false;
  }
  errno = 0;
  const long long parsed = std::strtoll(field.c_str(), nullptr, 10);
  if (errno == ERANGE) return false;
  *value = static_cast<std::int64_t>(parsed);
  return true;
}

void checkFieldCount(const std::string& path, const DataLine& line, std::size_t count,
                     const std::vector<std::size_t>& allowed, const char* layout) {
  for (const std::size_t n : allowed) {
    if (count == n) return;
  }
  throw ParseError(
      path, line.number,
      "expected " + std::string(layout) + ", got " + std::to_string(count) + " columns");
}

SO3 rotationFromQuaternion(const std::string& path, const DataLine& line, double w, double x,
                           double y, double z, double tolerance) {
  const Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!(std::abs(norm - 1.0) <= tolerance)) {
    throw ParseError(path, line.number,
                     "quaternion norm " + formatNumber(norm) + " is not 1 (tolerance " +
                         formatNumber(tolerance) + ")");
  }
  return SO3(q);
}

void checkTimeOrder(const std::string& path, const DataLine& line, double t, double previous_t) {
  if (t < previous_t) {
    throw ParseError(path, line.number,
                     "timestamp " + formatNumber(t) + " goes backwards (previous " +
                         formatNumber(previous_t) + ")");
  }
}

void checkTranslation(const std::string& path, const DataLine& line, const Vector3& t) {
  if (!(t.cwiseAbs().maxCoeff() <= kMaxCoordinateM)) {
    throw ParseError(path, line.number,
                     "position (" + numberForMessage(t.x()) + ", " + numberForMessage(t.y()) +
                         ", " + numberForMessage(t.z()) + ") m is beyond 1e8 m: corrupt input?");
  }
}

void checkNotEmpty(const std::string& path, const std::vector<DataLine>& lines) {
  if (lines.empty()) throw ParseError(path, 0, "no data line (empty file)");
}

std::ostream& operator<<(std::ostream& os, Exact number) {
  char text[32];
  const std::to_chars_result written = std::to_chars(text, text + sizeof text, number.value);
  return os.write(text, written.ptr - text);
}

void writeTumPose(std::ostream& os, const SE3& T) {
  const Vector3& t = T.translation();
  const Eigen::Quaterniond& q = T.quaternion();
  os << Exact{t.x()} << ' ' << Exact{t.y()} << ' ' << Exact{t.z()} << ' ' << Exact{q.x()} << ' '
     << Exact{q.y()} << ' ' << Exact{q.z()} << ' ' << Exact{q.w()};
}

}  // namespace lcl::io::detail
