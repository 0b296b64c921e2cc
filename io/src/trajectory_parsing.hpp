#pragma once
// Private helpers shared by the trajectory, SCR, SGLoc and loop-closure readers: data lines,
// strict number parsing, quaternion checks and time order, each raising ParseError with
// `file:line: problem`.

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "lcl/core/se3.hpp"

namespace lcl::io::detail {

/// A line of a text file that holds data (not blank, not a `#` comment), with its 1-based number.
struct DataLine {
  std::size_t number = 0;
  std::string text;
};

/// All data lines of `path`. Throws lcl::Error if the file cannot be opened.
std::vector<DataLine> readDataLines(const std::string& path);

/// Splits on white space, or on `separator` (surrounding white space trimmed) if it is not ' '.
std::vector<std::string> splitFields(const std::string& text, char separator = ' ');

/// Parses the whole of `text` as a decimal number, in any locale (strtod's syntax in the C
/// locale, without its hexadecimal forms: "0x10" in a pose file is a corrupt field, not 16);
/// false if any of it is left over. Beyond a double's range it gives +-inf, below it 0 (below a
/// long double's, +-inf too: such text is corrupt).
bool parseDecimal(std::string_view text, double& value);

/// Parses every field as a finite double; throws ParseError naming the field and its column
/// (`fields[0]` is column `first_column` of the line, counted from 1).
std::vector<double> parseNumbers(const std::string& path, const DataLine& line,
                                 const std::vector<std::string>& fields,
                                 std::size_t first_column = 1);

/// Parses a field made only of decimal digits (optionally a leading '-') as int64.
bool parseInteger(const std::string& field, std::int64_t* value);

/// Whether a time column holds integer nanoseconds since 1970 (HeLiPR's ground truth, ROS
/// stamps): at least 16 digits, not all zero (such times have 19; one beyond int64 still counts).
bool isNanosecondTime(const std::string& field);

/// The time (s) of an integer-nanosecond field, exact to the nanosecond as far as a double
/// holds it; throws ParseError if the field is not an integer.
double secondsOfNanosecondTime(const std::string& path, const DataLine& line,
                               const std::string& field);

/// Throws ParseError unless `fields` has one of the `allowed` counts.
void checkFieldCount(const std::string& path, const DataLine& line, std::size_t count,
                     const std::vector<std::size_t>& allowed, const char* layout);

/// Unit rotation from a quaternion (w, x, y, z); ParseError if | ||q|| - 1 | > tolerance.
SO3 rotationFromQuaternion(const std::string& path, const DataLine& line, double w, double x,
                           double y, double z, double tolerance);

/// Throws ParseError if `t` is smaller than `previous_t` (timestamps going backwards).
void checkTimeOrder(const std::string& path, const DataLine& line, double t, double previous_t);

/// Throws ParseError (line 0) if `lines` is empty.
void checkNotEmpty(const std::string& path, const std::vector<DataLine>& lines);

/// Largest accepted translation coordinate (m): beyond any map on Earth, UTM included. Larger
/// finite values are corrupt input, which would overflow the metrics or the solver later.
constexpr double kMaxCoordinateM = 1e8;
/// Throws ParseError if a coordinate of `t` exceeds kMaxCoordinateM in magnitude.
void checkTranslation(const std::string& path, const DataLine& line, const Vector3& t);

/// A double written as the shortest text that reads back as exactly it (std::to_chars: 0.1,
/// not 0.10000000000000001, and several times faster than 17 digits through printf).
struct Exact {
  double value;
};
std::ostream& operator<<(std::ostream& os, Exact number);

/// `tx ty tz qx qy qz qw` of `T` (TUM column order), each Exact.
void writeTumPose(std::ostream& os, const SE3& T);

}  // namespace lcl::io::detail
