// libFuzzer harness of lcl's parsers (fuzz/README.md): the first byte picks the parser, the
// rest is the file. Any exception but lcl::Error, a crash or a sanitizer report is a bug; a
// ParseError must name the file and a line within it; a g2o graph or TUM trajectory that was
// read must come back unchanged through its writer.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "lcl/core/exceptions.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"
#include "lcl/io/extrinsics.hpp"
#include "lcl/io/g2o.hpp"
#include "lcl/io/loops.hpp"
#include "lcl/io/scr_poses.hpp"
#include "lcl/io/trajectory.hpp"

namespace {

const std::string& scratchFile() {
  static const std::string path = "/dev/shm/lcl_parsers_fuzz_" + std::to_string(getpid());
  return path;
}

const std::string& secondScratchFile() {
  static const std::string path = scratchFile() + "_written";
  return path;
}

void require(bool holds, const char* what) {
  if (holds) return;
  std::fprintf(stderr, "round trip broken: %s\n", what);
  std::abort();
}

bool samePose(const lcl::SE3& a, const lcl::SE3& b) {
  // The reader normalizes each quaternion it reads: a written unit quaternion may come back
  // renormalized by an ulp.
  return (a.translation() - b.translation()).cwiseAbs().maxCoeff() == 0.0 &&
         (a.quaternion().coeffs() - b.quaternion().coeffs()).cwiseAbs().maxCoeff() <= 4e-16;
}

/// What was read is written and read back unchanged (the writers' promise: every number exact).
void checkRoundTrip(const lcl::io::Trajectory& read) {
  lcl::io::writeTrajectory(secondScratchFile(), read, lcl::io::TrajectoryFormat::kTum);
  lcl::io::TrajectoryReadOptions tum;  // 16 digits without a point would read as nanoseconds
  tum.format = lcl::io::TrajectoryFormat::kTum;
  const lcl::io::Trajectory again = lcl::io::readTrajectory(secondScratchFile(), tum);
  require(again.size() == read.size(), "trajectory size");
  for (std::size_t k = 0; k < read.size(); ++k) {
    require(again[k].t == read[k].t, "trajectory time");
    require(samePose(again[k].T_world_body, read[k].T_world_body), "trajectory pose");
  }
}

void checkRoundTrip(const lcl::io::G2oGraph& read) {
  lcl::io::writeG2o(secondScratchFile(), read.values, read.edges);
  const lcl::io::G2oGraph again = lcl::io::readG2o(secondScratchFile());
  require(again.edges.size() == read.edges.size(), "g2o edge count");
  require(again.values.size() == read.values.size(), "g2o vertex count");
  for (const lcl::Key key : read.values.keys()) {
    require(samePose(again.values.at<lcl::SE3>(key), read.values.at<lcl::SE3>(key)), "g2o vertex");
  }
  for (std::size_t k = 0; k < read.edges.size(); ++k) {
    require(samePose(again.edges[k].T_from_to, read.edges[k].T_from_to), "g2o edge measurement");
    require(again.edges[k].information == read.edges[k].information, "g2o edge information");
  }
}

void parse(int parser, const std::string& path, const std::string& text) {
  switch (parser) {
    case 0:
      checkRoundTrip(lcl::io::readG2o(path));
      break;
    case 1: {
      lcl::io::G2oReadOptions options;
      options.repair_information = true;
      checkRoundTrip(lcl::io::readG2o(path, options));
      break;
    }
    case 2: {
      lcl::io::TrajectoryFormat format = lcl::io::TrajectoryFormat::kAuto;
      const lcl::io::Trajectory read = lcl::io::readTrajectory(path, {}, &format);
      // KITTI rows are rotation matrices, NCLT's roll-pitch-yaw: the quaternion of TUM is
      // another parameterization, not expected to survive to the bit.
      if (format == lcl::io::TrajectoryFormat::kTum) checkRoundTrip(read);
      break;
    }
    case 3:
      lcl::io::readScrPoses(path);
      break;
    case 4:
      lcl::io::readLoopClosures(path);
      break;
    case 5:
      lcl::io::parseBodyExtrinsic(text);
      break;
    default:
      lcl::frontends::parseFusionConfig(text, path, std::nullopt);
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const int parser = data[0] % 7;
  const std::string text(reinterpret_cast<const char*>(data + 1), size - 1);
  std::size_t lines = 1;
  for (const char c : text) lines += c == '\n' ? 1 : 0;
  const std::string& path = scratchFile();
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) std::abort();
  std::fwrite(text.data(), 1, text.size(), file);
  std::fclose(file);
  try {
    parse(parser, path, text);
  } catch (const lcl::ParseError& e) {
    if (e.file() != path || e.line() > lines) {
      std::fprintf(stderr, "ParseError at a wrong place: %s (the input has %zu lines)\n", e.what(),
                   lines);
      std::abort();
    }
  } catch (const lcl::Error&) {
  }
  return 0;
}
