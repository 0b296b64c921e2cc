// Reading the YAML configuration: values, defaults and error messages naming key and line.
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>
#include <utility>
#include <vector>

#include "lcl/core/exceptions.hpp"
#include "lcl/frontends/strategies/strategy_config.hpp"

namespace lcl::frontends {
namespace {

std::string errorOf(const std::string& yaml) {
  try {
    parseFusionConfig(yaml, "test.yaml");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(StrategyConfig, ReadsThePapersParameterNames) {
  const FusionConfig c = parseFusionConfig(
      "strategy: turning\n"
      "turning:\n"
      "  keyframe_win_len: 25\n"
      "  angle_thresh_rad: 0.75\n"
      "  post_turn_skip_frames: 100\n"
      "odometry: {rotation_sigma_rad: 0.003, translation_sigma_m: 0.05}\n"
      "gate: {enabled: false}\n"
      "anchor: {mode: gt-first}\n");
  EXPECT_EQ(c.strategy, StrategyKind::kTurning);
  EXPECT_EQ(c.turning.keyframe_win_len, 25);
  EXPECT_DOUBLE_EQ(c.turning.angle_thresh_rad, 0.75);
  EXPECT_EQ(c.turning.post_turn_skip_frames, 100);
  EXPECT_DOUBLE_EQ(c.fusion.odometry.translation_sigma_m, 0.05);
  EXPECT_FALSE(c.gate_enabled);
  EXPECT_EQ(c.fusion.anchor_mode, AnchorMode::kGroundTruthFirst);
  EXPECT_EQ(makeStrategy(c).name(), "turning+window_mean");
}

TEST(StrategyConfig, AnEmptyFileGivesTheDefaults) {
  const FusionConfig c = parseFusionConfig("");
  EXPECT_EQ(c.strategy, StrategyKind::kDense);
  EXPECT_EQ(makeStrategy(c).name(), "dense+segment+motion_consistency+mahalanobis_gate");
}

TEST(StrategyConfig, TheShippedFilesLoad) {
  const std::string config_dir = std::string(LCL_BUNDLED_DATA_DIR) + "/../config/";
  const FusionConfig defaults = loadFusionConfig(config_dir + "fusion.yaml");
  EXPECT_EQ(makeStrategy(defaults).name(), makeStrategy(FusionConfig{}).name());
  EXPECT_DOUBLE_EQ(defaults.segment.release_sigmas, SegmentFilterParams{}.release_sigmas);
  const FusionConfig cross = loadFusionConfig(config_dir + "cross-domain.yaml");
  EXPECT_FALSE(cross.motion_consistency_enabled);
  EXPECT_EQ(makeStrategy(cross).name(), "dense+segment+mahalanobis_gate");
  const FusionConfig no_segment = parseFusionConfig("segment: {enabled: false}\n");
  EXPECT_EQ(makeStrategy(no_segment).name(), "dense+motion_consistency+mahalanobis_gate");
  EXPECT_NE(errorOf("segment:\n  release_sigmas: 0\n").find("test.yaml:2:"), std::string::npos);
  EXPECT_EQ(defaults.fusion.loops.kernel, "huber");
  EXPECT_EQ(parseFusionConfig("loops: {kernel: cauchy}\n").fusion.loops.kernel, "cauchy");
  EXPECT_NE(errorOf("loops:\n  kernel: bogus\n").find("test.yaml:2:"), std::string::npos);
  const RecoveryParams& recovery = defaults.fusion.recovery;
  EXPECT_EQ(recovery.enabled, RecoveryParams{}.enabled);
  EXPECT_EQ(recovery.window_frames, RecoveryParams{}.window_frames);
  EXPECT_EQ(recovery.decision_frames, RecoveryParams{}.decision_frames);
  EXPECT_DOUBLE_EQ(recovery.win_ratio, RecoveryParams{}.win_ratio);
  EXPECT_EQ(recovery.win_margin, RecoveryParams{}.win_margin);
  EXPECT_DOUBLE_EQ(recovery.adopt_quantile, RecoveryParams{}.adopt_quantile);
  EXPECT_FALSE(parseFusionConfig("recovery: {enabled: false}\n").fusion.recovery.enabled);
  const std::string ratio = errorOf("recovery:\n  win_ratio: 0.5\n");
  EXPECT_NE(ratio.find("test.yaml:2:"), std::string::npos) << ratio;
  EXPECT_NE(ratio.find("win_ratio"), std::string::npos) << ratio;
  const std::string frames = errorOf("recovery:\n  window_frames: 200\n  decision_frames: 100\n");
  EXPECT_NE(frames.find("decision_frames"), std::string::npos) << frames;
}

TEST(StrategyConfig, NamesTheKeyTheValueAndTheLine) {
  const std::string range = errorOf("turning:\n  keyframe_win_len: 0\n");
  EXPECT_NE(range.find("test.yaml:2:"), std::string::npos) << range;
  EXPECT_NE(range.find("keyframe_win_len"), std::string::npos) << range;
  EXPECT_NE(range.find("got 0"), std::string::npos) << range;

  const std::string type = errorOf("strategy: dense\nturning:\n  angle_thresh_rad: abc\n");
  EXPECT_NE(type.find("test.yaml:3:"), std::string::npos) << type;
  EXPECT_NE(type.find("turning.angle_thresh_rad"), std::string::npos) << type;
  EXPECT_NE(type.find("abc"), std::string::npos) << type;

  const std::string typo = errorOf("turning:\n  keyframe_window: 30\n");
  EXPECT_NE(typo.find("test.yaml:2:"), std::string::npos) << typo;
  EXPECT_NE(typo.find("unknown key 'turning.keyframe_window'"), std::string::npos) << typo;

  const std::string kernel = errorOf("scr_prior:\n  kernel: hubr\n");
  EXPECT_NE(kernel.find("test.yaml:2:"), std::string::npos) << kernel;
  EXPECT_NE(kernel.find("unknown robust kernel 'hubr' (expected huber, cauchy, geman_mcclure, "
                        "tukey, dcs or none)"),
            std::string::npos)
      << kernel;

  const std::string strategy = errorOf("strategy: sparse\n");
  EXPECT_NE(strategy.find("unknown strategy 'sparse'"), std::string::npos) << strategy;

  const std::string negative = errorOf("odometry:\n  translation_sigma_m: -1\n");
  EXPECT_NE(negative.find("translation_sigma_m"), std::string::npos) << negative;
  EXPECT_NE(negative.find("-1"), std::string::npos) << negative;

  // An information of 1e16 against the SCR priors' made the smoother's system singular, found
  // hundreds of frames into the run and without the config's line.
  const std::string tiny = errorOf("odometry:\n  rotation_sigma_rad: 1e-8\n");
  EXPECT_NE(tiny.find("test.yaml:2: key 'odometry.rotation_sigma_rad': odometry "
                      "rotation_sigma_rad must be at least 1e-6, got 1e-08"),
            std::string::npos)
      << tiny;
  EXPECT_NE(errorOf("anchor:\n  first_pose_sigma_m: 1e-9\n").find("at least 1e-6"),
            std::string::npos);
}

TEST(StrategyConfig, ARangeErrorNamesTheLineOfItsKey) {
  // Not the section's first key: the one whose value is out of range.
  const std::string below = errorOf(
      "odometry:\n  rotation_sigma_rad: 0.002\n\nanchor:\n  mode: estimate\n"
      "  num_samples: 8\n  translation_tol_m: -3.0\n");
  EXPECT_NE(below.find("test.yaml:7:"), std::string::npos) << below;
  EXPECT_NE(below.find("translation_tol_m"), std::string::npos) << below;
  const std::string strategy = errorOf("# comment\n\nstrategy: sparse\n");
  EXPECT_NE(strategy.find("test.yaml:3:"), std::string::npos) << strategy;
  // The key the message is about, not another it mentions.
  const std::string inliers = errorOf("anchor:\n  num_samples: 8\n  min_inliers: 12\n");
  EXPECT_NE(inliers.find("test.yaml:3:"), std::string::npos) << inliers;
  // Validated with the anchor's section, not later without a file.
  const std::string sigma = errorOf("anchor:\n  mode: gt-first\n  first_pose_sigma_m: 0\n");
  EXPECT_NE(sigma.find("test.yaml:3:"), std::string::npos) << sigma;
}

// Every numeric key of the shipped fusion.yaml (those commented out too: their defaults
// depend on the strategy), set to each of a few bad values in place: an error must name that
// key (section.key, as the file spells it) at its own line, never the section's or another
// key's.
TEST(StrategyConfig, EveryRangeErrorOfTheShippedFileNamesItsKeyAndLine) {
  std::ifstream file(std::string(LCL_BUNDLED_DATA_DIR) + "/../config/fusion.yaml");
  ASSERT_TRUE(file.good());
  std::vector<std::string> lines;
  for (std::string line; std::getline(file, line);) lines.push_back(line);
  const std::regex section_line(R"(^(\w+):.*)");
  const std::regex key_line(R"(^  (?:# )?(\w+):\s*(-?[0-9][0-9.e-]*)\b.*)");
  std::string section;
  int rejected = 0;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::smatch match;
    if (std::regex_match(lines[i], match, section_line)) section = match[1];
    if (!std::regex_match(lines[i], match, key_line)) continue;
    const std::string key = section + "." + match[1].str();
    for (const std::string bad : {"-1", "0", "1e12"}) {
      std::vector<std::string> edited = lines;
      edited[i] = "  " + match[1].str() + ": " + bad;
      std::ostringstream text;
      for (const std::string& line : edited) text << line << "\n";
      const std::string error = errorOf(text.str());
      if (error.empty()) continue;
      ++rejected;
      EXPECT_NE(error.find("test.yaml:" + std::to_string(i + 1) + ": key '" + key + "'"),
                std::string::npos)
          << key << " = " << bad << ": " << error;
    }
  }
  EXPECT_GT(rejected, 40);  // the file's numeric keys mostly have a range
}

TEST(StrategyConfig, ReadsTheTopLevelRetryBudget) {
  EXPECT_EQ(parseFusionConfig("scr_retry_frames: 0\n").scr_retry_frames, 0);
  EXPECT_EQ(FusionConfig{}.scr_retry_frames, 10);
  const std::string negative = errorOf("strategy: interval\nscr_retry_frames: -1\n");
  EXPECT_NE(
      negative.find("test.yaml:2: key 'scr_retry_frames': scr_retry_frames must be >= 0, got -1"),
      std::string::npos)
      << negative;
  EXPECT_NE(errorOf("scr_retry_frames: 2.5\n").find("test.yaml:1: key 'scr_retry_frames'"),
            std::string::npos);
}

TEST(StrategyConfig, ReadsTheQueryBudgetAndTheTurningRefinementWindow) {
  EXPECT_DOUBLE_EQ(FusionConfig{}.fusion.max_query_fraction, 0.0);
  EXPECT_DOUBLE_EQ(parseFusionConfig("max_query_fraction: 0.005\n").fusion.max_query_fraction,
                   0.005);
  for (const char* bad : {"-0.1", "1.5", ".nan"}) {
    const std::string error = errorOf(std::string("strategy: turning\nmax_query_fraction: ") + bad);
    EXPECT_NE(error.find("test.yaml:2: key 'max_query_fraction': max_query_fraction must be in "
                         "[0, 1], got"),
              std::string::npos)
        << error;
  }
  EXPECT_EQ(FusionConfig{}.turning_refine_window_len, 1);
  EXPECT_EQ(parseFusionConfig("turning: {refine_window_len: 3}\n").turning_refine_window_len, 3);
  const std::string window = errorOf("turning:\n  refine_window_len: 0\n");
  EXPECT_NE(window.find("test.yaml:2: key 'turning.refine_window_len'"), std::string::npos)
      << window;
  FusionParams params;
  params.max_query_fraction = 2.0;
  EXPECT_THROW(params.validate(), InvalidArgument);
}

TEST(StrategyConfig, TurningHasItsOwnQueryBudgetAndAnchorDefaults) {
  const FusionConfig turning = FusionConfig::defaultsFor(StrategyKind::kTurning);
  EXPECT_EQ(turning.strategy, StrategyKind::kTurning);
  EXPECT_DOUBLE_EQ(turning.fusion.max_query_fraction, 0.005);
  EXPECT_EQ(turning.fusion.anchor.num_samples, 4);
  EXPECT_EQ(turning.fusion.anchor.sample_spacing_frames, 50);
  EXPECT_EQ(turning.fusion.anchor.min_inliers, 3);
  EXPECT_EQ(turning.scr_defer_frames, 400);
  for (StrategyKind other : {StrategyKind::kDense, StrategyKind::kInterval,
                             StrategyKind::kUncertainty, StrategyKind::kNone}) {
    const FusionConfig c = FusionConfig::defaultsFor(other);
    EXPECT_EQ(c.strategy, other);
    EXPECT_DOUBLE_EQ(c.fusion.max_query_fraction, 0.0);
    EXPECT_EQ(c.fusion.anchor.num_samples, AnchorParams{}.num_samples);
    EXPECT_EQ(c.scr_defer_frames, 0);
  }
  // A file naming turning starts from turning's defaults; its keys win over them.
  const FusionConfig from_file = parseFusionConfig("strategy: turning\nanchor: {num_samples: 6}\n");
  EXPECT_DOUBLE_EQ(from_file.fusion.max_query_fraction, 0.005);
  EXPECT_EQ(from_file.fusion.anchor.num_samples, 6);
  EXPECT_EQ(from_file.fusion.anchor.sample_spacing_frames, 50);
  EXPECT_DOUBLE_EQ(
      parseFusionConfig("strategy: turning\nmax_query_fraction: 0\n").fusion.max_query_fraction,
      0.0);
  // The strategy given by the caller (lcl fuse --strategy) replaces the file's, defaults too.
  const FusionConfig overridden =
      parseFusionConfig("strategy: dense\nscr_retry_frames: 3\n", "x.yaml", StrategyKind::kTurning);
  EXPECT_EQ(overridden.strategy, StrategyKind::kTurning);
  EXPECT_EQ(overridden.scr_retry_frames, 3);
  EXPECT_DOUBLE_EQ(overridden.fusion.max_query_fraction, 0.005);
  const FusionConfig to_dense =
      parseFusionConfig("strategy: turning\n", "x.yaml", StrategyKind::kDense);
  EXPECT_DOUBLE_EQ(to_dense.fusion.max_query_fraction, 0.0);
  EXPECT_EQ(parseFusionConfig("", "x.yaml", StrategyKind::kTurning).fusion.anchor.min_inliers, 3);
  EXPECT_EQ(parseFusionConfig("scr_defer_frames: 50\n").scr_defer_frames, 50);
  EXPECT_NE(errorOf("scr_defer_frames: -1\n")
                .find("test.yaml:1: key 'scr_defer_frames': scr_defer_frames must be >= 0, got -1"),
            std::string::npos)
      << errorOf("scr_defer_frames: -1\n");
  // A bad strategy name in the file is an error even when the caller names one.
  try {
    parseFusionConfig("scr_retry_frames: 3\nstrategy: sparse\n", "x.yaml", StrategyKind::kTurning);
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("x.yaml:2: key 'strategy': unknown strategy 'sparse'"),
              std::string::npos)
        << e.what();
  }
}

TEST(StrategyConfig, RejectsASectionOrAFileThatIsNotAMapping) {
  EXPECT_NE(
      errorOf("strategy: dense\ngate: 5\n").find("test.yaml:2: section 'gate' must be a mapping"),
      std::string::npos);
  EXPECT_NE(errorOf("- a\n- b\n").find("test.yaml:1: the configuration must be a YAML mapping"),
            std::string::npos);
  EXPECT_NE(
      errorOf("just a string\n").find("test.yaml:1: the configuration must be a YAML mapping"),
      std::string::npos);
}

TEST(StrategyConfig, RejectsAComplexKeyWithItsLine) {
  const std::string error = errorOf("gate:\n  ? [a, b]\n  : 1\n");
  EXPECT_NE(error.find("test.yaml:2: a key must be a plain name"), std::string::npos) << error;
}

TEST(StrategyConfig, RejectsAKeyGivenTwice) {
  // yaml-cpp keeps the first of two equal keys; the user meant one of them.
  const std::string section = errorOf(
      "odometry:\n  rotation_sigma_rad: 0.002\nodometry:\n"
      "  rotation_sigma_rad: 0.5\n");
  EXPECT_NE(section.find("test.yaml:3: key 'odometry' given twice (first on line 1)"),
            std::string::npos)
      << section;
  const std::string key = errorOf("gate:\n  enabled: true\n  quantile: 0.99\n  enabled: false\n");
  EXPECT_NE(key.find("test.yaml:4: key 'gate.enabled' given twice (first on line 2)"),
            std::string::npos)
      << key;
}

TEST(StrategyConfig, AnEmptyValueIsNamedAtItsKeysLine) {
  const std::string error =
      errorOf("odometry:\n  rotation_sigma_rad:\n  translation_sigma_m: 0.01\n");
  EXPECT_NE(error.find("test.yaml:2: key 'odometry.rotation_sigma_rad': expected a number, got no "
                       "value"),
            std::string::npos)
      << error;
}

TEST(StrategyConfig, RejectsASecondDocument) {
  for (const std::string& text :
       {std::string("gate:\n  quantile: 0.9\n---\ngate:\n  quantile: 2\n"),
        std::string("gate:\n  quantile: 0.9\n...\ngarbage\n")}) {
    const std::string error = errorOf(text);
    EXPECT_NE(error.find("test.yaml:4: a second YAML document"), std::string::npos) << error;
  }
}

TEST(StrategyConfig, RejectsMalformedYamlWithItsLine) {
  const std::string error = errorOf("strategy: dense\nturning: [1, 2\n");
  EXPECT_NE(error.find("test.yaml:3:"), std::string::npos) << error;
  // yaml-cpp says "illegal map value" or "illegal tab when looking for indentation".
  for (const std::string& tabbed :
       {std::string("scr_prior:\n\tkernel: huber\n"),
        std::string("scr_prior:\n  kernel: huber\n \trmse_power: 2\n")}) {
    const std::string tab = errorOf(tabbed);
    const std::string line = tabbed.find(" \t") == std::string::npos ? "2" : "3";
    EXPECT_NE(tab.find("test.yaml:" + line + ": a tab in the indentation"), std::string::npos)
        << tab;
  }
  // A stray ',' outside any collection: yaml-cpp's LoadAll never returned on it, growing its
  // memory without bound (found by fuzzing).
  for (const auto& [text, line] : {std::pair<std::string, int>{",", 1},
                                   {", x: 1", 1},
                                   {"# comment\n\n ,\n", 3},
                                   {"'a' ,", 1}}) {
    const std::string stray = errorOf(text);
    EXPECT_NE(
        stray.find("test.yaml:" + std::to_string(line) + ": ',' where no YAML value can start"),
        std::string::npos)
        << stray;
  }
  // yaml-cpp says "bad file" when its nesting limit stops it.
  const std::string deep = errorOf("odometry: " + std::string(3000, '[') + std::string(3000, ']'));
  EXPECT_NE(deep.find("test.yaml:1: nested 500 levels deep, beyond what yaml-cpp reads"),
            std::string::npos)
      << deep;
  try {
    loadFusionConfig("/nonexistent/config.yaml");
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  EXPECT_THROW(loadFusionConfig(::testing::TempDir()), Error);  // a directory
}

}  // namespace
}  // namespace lcl::frontends
