// libFuzzer harness of lcl's parsers (fuzz/README.md): the first byte picks the parser, the
// rest is the file. Any exception but lcl::Error, a crash or a sanitizer report is a bug; a
// ParseError must name the file and a line within it.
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

void parse(int parser, const std::string& path, const std::string& text) {
  switch (parser) {
    case 0:
      lcl::io::readG2o(path);
      break;
    case 1: {
      lcl::io::G2oReadOptions options;
      options.repair_information = true;
      lcl::io::readG2o(path, options);
      break;
    }
    case 2:
      lcl::io::readTrajectory(path);
      break;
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
