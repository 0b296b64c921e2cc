#include "lcl/frontends/strategies/strategy_config.hpp"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "lcl/core/exceptions.hpp"

namespace lcl::frontends {
namespace {

/// Selects no frame: the `none` strategy (SLAM only).
class NoSelector final : public Selector {
 public:
  std::size_t delay() const override { return 0; }
  bool select(FrameAccess& /*frames*/, std::size_t /*i*/) override { return false; }
  std::string name() const override { return "none"; }
};

/// Reads typed keys of one YAML mapping; every error names the file, line and key.
class SectionReader {
 public:
  SectionReader(const std::string& source, const YAML::Node& root, const std::string& section)
      : source_(source), section_(section), node_(section.empty() ? root : root[section]) {
    if (node_ && !node_.IsMap()) fail(node_, "section '" + section_ + "' must be a mapping");
  }

  template <class T>
  void read(const char* key, T& out) {
    known_.push_back(key);
    if (!node_) return;
    const YAML::Node value = node_[key];
    if (!value) return;
    try {
      out = value.as<T>();
    } catch (const YAML::Exception&) {
      const std::string got = value.IsNull() ? "no value" : "'" + YAML::Dump(value) + "'";
      fail(keyNode(key),
           "key '" + qualified(key) + "': expected " + typeName<T>() + ", got " + got);
    }
  }

  /// Runs `validate`, turning its InvalidArgument into a ParseError at the line of the key
  /// its message names (the section's line if it names none given in the file).
  template <class F>
  void validate(F&& validate_fn) {
    try {
      validate_fn();
    } catch (const InvalidArgument& e) {
      const std::string* key = keyNamedIn(e.what());
      if (key) fail(keyNode(*key), "key '" + qualified(key->c_str()) + "': " + e.what());
      fail(node_, "section '" + (section_.empty() ? std::string("top level") : section_) +
                      "': " + e.what());
    }
  }

  /// Throws for a key of this section that no read() asked for (a typo), and for a key given
  /// twice (YAML parsers keep one of the two silently).
  void rejectUnknownKeys(const std::vector<std::string>& subsections = {}) {
    if (!node_) return;
    std::vector<std::pair<std::string, YAML::Mark>> seen;
    for (const auto& entry : node_) {
      if (!entry.first.IsScalar()) fail(entry.first, "a key must be a plain name");
      const std::string key = entry.first.as<std::string>();
      const auto first =
          std::find_if(seen.begin(), seen.end(), [&key](const auto& s) { return s.first == key; });
      if (first != seen.end()) {
        fail(entry.first, "key '" + qualified(key.c_str()) + "' given twice (first on line " +
                              std::to_string(first->second.line + 1) + ")");
      }
      seen.emplace_back(key, entry.first.Mark());
      const bool known =
          std::find(known_.begin(), known_.end(), key) != known_.end() ||
          std::find(subsections.begin(), subsections.end(), key) != subsections.end();
      if (!known) fail(entry.first, "unknown key '" + qualified(key.c_str()) + "'");
    }
  }

 private:
  /// The node of `key` itself, for its line: an empty value's node is marked at the next token.
  YAML::Node keyNode(const std::string& key) const {
    for (const auto& entry : node_) {
      if (entry.first.IsScalar() && entry.first.Scalar() == key) return entry.first;
    }
    return node_[key];
  }
  template <class T>
  static std::string typeName() {
    if constexpr (std::is_same_v<T, bool>) return "true or false";
    if constexpr (std::is_integral_v<T>) return "an integer";
    if constexpr (std::is_floating_point_v<T>) return "a number";
    return "a string";
  }
  std::string qualified(const char* key) const {
    return section_.empty() ? std::string(key) : section_ + "." + key;
  }
  /// The key given in this section that `message` names first (the longest of those starting
  /// there), or null: "min_inliers must be in [1, num_samples = 8]" is about min_inliers. A key
  /// is also found by its name without the unit ("rmse_ref" for rmse_ref_m, as the parameter
  /// structs name their fields) and with spaces for underscores ("kernel parameter").
  const std::string* keyNamedIn(const std::string& message) const {
    const std::string* best = nullptr;
    std::size_t best_at = std::string::npos;
    std::size_t best_length = 0;
    for (const std::string& key : known_) {
      if (!node_ || !node_[key]) continue;
      for (const std::string& name : spellingsOf(key)) {
        const std::size_t at = message.find(name);
        if (at == std::string::npos) continue;
        if (!best || at < best_at || (at == best_at && name.size() > best_length)) {
          best = &key;
          best_at = at;
          best_length = name.size();
        }
      }
    }
    return best;
  }
  static std::vector<std::string> spellingsOf(const std::string& key) {
    std::vector<std::string> names{key};
    for (const char* unit : {"_rad", "_m", "_frames", "_s"}) {
      const std::size_t n = std::strlen(unit);
      if (key.size() > n && key.compare(key.size() - n, n, unit) == 0) {
        names.push_back(key.substr(0, key.size() - n));
      }
    }
    for (std::size_t k = 0, count = names.size(); k < count; ++k) {
      std::string spaced = names[k];
      std::replace(spaced.begin(), spaced.end(), '_', ' ');
      if (spaced != names[k]) names.push_back(spaced);
    }
    return names;
  }
  [[noreturn]] void fail(const YAML::Node& node, const std::string& problem) const {
    const YAML::Mark mark = node ? node.Mark() : YAML::Mark::null_mark();
    throw ParseError(source_, mark.is_null() ? 0 : static_cast<std::size_t>(mark.line + 1),
                     problem);
  }

  const std::string& source_;
  std::string section_;
  const YAML::Node node_;
  std::vector<std::string> known_;
};

void readWindow(const std::string& source, const YAML::Node& root, const char* section,
                WindowFilterParams& p, bool* enabled = nullptr) {
  SectionReader r(source, root, section);
  if (enabled) r.read("enabled", *enabled);
  r.read("window_len", p.window_len);
  r.read("translation_thresh_m", p.translation_thresh_m);
  r.read("rotation_thresh_rad", p.rotation_thresh_rad);
  if (std::string(section) == "window_mean") r.read("uncertainty_scale", p.uncertainty_scale);
  if (std::string(section) == "motion_consistency") r.read("bypass_sigma_m", p.bypass_sigma_m);
  r.rejectUnknownKeys();
  r.validate([&] { p.validate(); });
}

}  // namespace

const char* toString(StrategyKind kind) {
  switch (kind) {
    case StrategyKind::kDense:
      return "dense";
    case StrategyKind::kInterval:
      return "interval";
    case StrategyKind::kTurning:
      return "turning";
    case StrategyKind::kUncertainty:
      return "uncertainty";
    case StrategyKind::kNone:
      return "none";
  }
  return "?";
}

StrategyKind parseStrategyKind(const std::string& name) {
  for (StrategyKind kind : {StrategyKind::kDense, StrategyKind::kInterval, StrategyKind::kTurning,
                            StrategyKind::kUncertainty, StrategyKind::kNone}) {
    if (name == toString(kind)) return kind;
  }
  throw InvalidArgument("unknown strategy '" + name +
                        "' (expected dense, interval, turning, uncertainty or none)");
}

namespace {

void requireAtLeast(const char* name, int value, int least) {
  if (value < least) {
    throw InvalidArgument(std::string(name) + " must be >= " + std::to_string(least) + ", got " +
                          std::to_string(value));
  }
}

}  // namespace

void FusionConfig::validate() const {
  requireAtLeast("scr_retry_frames", scr_retry_frames, 0);
  requireAtLeast("scr_defer_frames", scr_defer_frames, 0);
  requireAtLeast("interval_frames", interval_frames, 1);
  turning.validate();
  requireAtLeast("refine_window_len", turning_refine_window_len, 1);
  uncertainty.validate();
  motion_consistency.validate();
  window_mean.validate();
  segment.validate();
  gate.validate();
  fusion.validate();
}

FusionConfig FusionConfig::defaultsFor(StrategyKind kind) {
  FusionConfig c;
  c.strategy = kind;
  if (kind == StrategyKind::kTurning) {
    c.fusion.max_query_fraction = 0.005;
    c.scr_defer_frames = 400;
    c.fusion.anchor.num_samples = 4;
    c.fusion.anchor.sample_spacing_frames = 50;
    c.fusion.anchor.min_inliers = 3;
  }
  return c;
}

namespace {

/// Every section of a configuration whose root is a mapping, over the defaults of `strategy`
/// or else of the file's strategy.
FusionConfig readSections(const std::string& source, const YAML::Node& root,
                          std::optional<StrategyKind> strategy) {
  SectionReader top(source, root, "");
  std::string strategy_name = toString(StrategyKind::kDense);
  top.read("strategy", strategy_name);
  StrategyKind file_strategy = StrategyKind::kDense;
  top.validate([&] { file_strategy = parseStrategyKind(strategy_name); });
  FusionConfig c = FusionConfig::defaultsFor(strategy.value_or(file_strategy));
  top.read("scr_retry_frames", c.scr_retry_frames);
  top.read("scr_defer_frames", c.scr_defer_frames);
  top.read("max_query_fraction", c.fusion.max_query_fraction);
  top.validate([&] {
    requireAtLeast("scr_retry_frames", c.scr_retry_frames, 0);
    requireAtLeast("scr_defer_frames", c.scr_defer_frames, 0);
    c.fusion.validateQueryBudget();
  });
  top.rejectUnknownKeys({"odometry", "scr_prior", "anchor", "interval", "turning", "uncertainty",
                         "motion_consistency", "window_mean", "segment", "gate", "retraction",
                         "recovery", "loops", "smoother"});

  FusionParams& f = c.fusion;
  SectionReader odometry(source, root, "odometry");
  odometry.read("rotation_sigma_rad", f.odometry.rotation_sigma_rad);
  odometry.read("translation_sigma_m", f.odometry.translation_sigma_m);
  odometry.read("translation_sigma_per_m", f.odometry.translation_sigma_per_m);
  odometry.read("max_step_m", f.odometry.max_step_m);
  odometry.read("max_step_rad", f.odometry.max_step_rad);
  odometry.read("bias_window_frames", f.odometry_bias.window_frames);
  odometry.read("bias_min_prior_fraction", f.odometry_bias.min_prior_fraction);
  odometry.read("bias_smoothing", f.odometry_bias.smoothing);
  odometry.rejectUnknownKeys();
  odometry.validate([&] {
    f.odometry.validate();
    f.odometry_bias.validate();
  });

  SectionReader scr(source, root, "scr_prior");
  ScaledCovarianceParams& cov = f.scr.covariance;
  scr.read("base_sigma_rotation_rad", cov.base_sigma_rotation);
  scr.read("base_sigma_translation_m", cov.base_sigma_translation);
  scr.read("rmse_ref_m", cov.rmse_ref);
  scr.read("rmse_power", cov.rmse_power);
  scr.read("ratio_power", cov.ratio_power);
  scr.read("min_scale", cov.min_scale);
  scr.read("max_scale", cov.max_scale);
  scr.read("kernel", f.scr.kernel);
  scr.read("kernel_parameter", f.scr.kernel_parameter);
  scr.rejectUnknownKeys();
  scr.validate([&] { f.scr.validate(); });

  SectionReader anchor(source, root, "anchor");
  std::string mode = f.anchor_mode == AnchorMode::kEstimate ? "estimate" : "gt-first";
  anchor.read("mode", mode);
  anchor.read("num_samples", f.anchor.num_samples);
  anchor.read("sample_spacing_frames", f.anchor.sample_spacing_frames);
  anchor.read("translation_tol_m", f.anchor.translation_tol_m);
  anchor.read("rotation_tol_rad", f.anchor.rotation_tol_rad);
  anchor.read("min_inliers", f.anchor.min_inliers);
  anchor.read("first_pose_sigma_rad", f.first_pose_sigma_rad);
  anchor.read("first_pose_sigma_m", f.first_pose_sigma_m);
  anchor.rejectUnknownKeys();
  anchor.validate([&] {
    if (mode != "estimate" && mode != "gt-first") {
      throw InvalidArgument("mode must be 'estimate' or 'gt-first', got '" + mode + "'");
    }
    f.anchor_mode = mode == "estimate" ? AnchorMode::kEstimate : AnchorMode::kGroundTruthFirst;
    f.validateAnchor();
  });

  SectionReader interval(source, root, "interval");
  interval.read("interval_frames", c.interval_frames);
  interval.rejectUnknownKeys();
  interval.validate([&] { requireAtLeast("interval_frames", c.interval_frames, 1); });

  SectionReader turning(source, root, "turning");
  turning.read("keyframe_win_len", c.turning.keyframe_win_len);
  turning.read("angle_thresh_rad", c.turning.angle_thresh_rad);
  turning.read("post_turn_skip_frames", c.turning.post_turn_skip_frames);
  turning.read("refine_window_len", c.turning_refine_window_len);
  turning.rejectUnknownKeys();
  turning.validate([&] {
    c.turning.validate();
    requireAtLeast("refine_window_len", c.turning_refine_window_len, 1);
  });

  SectionReader uncertainty(source, root, "uncertainty");
  uncertainty.read("sigma_budget_m", c.uncertainty.sigma_budget_m);
  uncertainty.read("min_gap_frames", c.uncertainty.min_gap_frames);
  uncertainty.rejectUnknownKeys();
  uncertainty.validate([&] { c.uncertainty.validate(); });

  readWindow(source, root, "motion_consistency", c.motion_consistency,
             &c.motion_consistency_enabled);
  readWindow(source, root, "window_mean", c.window_mean);

  SectionReader segment(source, root, "segment");
  segment.read("enabled", c.segment_enabled);
  segment.read("jump_translation_m", c.segment.jump_translation_m);
  segment.read("jump_rotation_rad", c.segment.jump_rotation_rad);
  segment.read("max_link_gap_frames", c.segment.max_link_gap_frames);
  segment.read("release_sigmas", c.segment.release_sigmas);
  segment.rejectUnknownKeys();
  segment.validate([&] { c.segment.validate(); });

  SectionReader gate(source, root, "gate");
  gate.read("enabled", c.gate_enabled);
  gate.read("quantile", c.gate.quantile);
  gate.rejectUnknownKeys();
  gate.validate([&] { c.gate.validate(); });

  SectionReader retraction(source, root, "retraction");
  retraction.read("enabled", f.retraction.enabled);
  retraction.read("recheck_after_frames", f.retraction.recheck_after_frames);
  retraction.read("quantile", f.retraction.quantile);
  retraction.rejectUnknownKeys();
  retraction.validate([&] { f.retraction.validate(); });

  SectionReader recovery(source, root, "recovery");
  recovery.read("enabled", f.recovery.enabled);
  recovery.read("window_frames", f.recovery.window_frames);
  recovery.read("decision_frames", f.recovery.decision_frames);
  recovery.read("win_ratio", f.recovery.win_ratio);
  recovery.read("win_margin", f.recovery.win_margin);
  recovery.read("adopt_quantile", f.recovery.adopt_quantile);
  recovery.rejectUnknownKeys();
  recovery.validate([&] { f.recovery.validate(); });

  SectionReader loops(source, root, "loops");
  loops.read("kernel", f.loops.kernel);
  loops.read("kernel_parameter", f.loops.kernel_parameter);
  loops.rejectUnknownKeys();
  loops.validate([&] { f.loops.validate(); });

  SectionReader smoother(source, root, "smoother");
  smoother.read("relinearize_threshold", f.smoother.relinearize_threshold);
  smoother.read("relinearize_skip", f.smoother.relinearize_skip);
  smoother.read("wildfire_threshold", f.smoother.wildfire_threshold);
  smoother.rejectUnknownKeys();
  smoother.validate([&] { f.smoother.validate(); });
  return c;
}

/// Whether the indentation of line `number` (from 1) of `text` holds a tab.
bool lineIndentedWithTab(const std::string& text, std::size_t number) {
  std::size_t begin = 0;
  for (std::size_t line = 1; line < number; ++line) {
    begin = text.find('\n', begin);
    if (begin == std::string::npos) return false;
    ++begin;
  }
  const std::size_t indent_end = text.find_first_not_of(" \t", begin);
  return text.find('\t', begin) < std::min(indent_end, text.size());
}

/// Where each YAML document of a text starts, and its first node.
class DocumentScan : public YAML::EventHandler {
 public:
  struct Document {
    YAML::Mark start;
    std::optional<YAML::Mark> first_node;
  };
  std::vector<Document> documents;

  void OnDocumentStart(const YAML::Mark& mark) override { documents.push_back({mark, {}}); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override { node(mark); }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                const std::string&) override {
    node(mark);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    node(mark);
  }
  void OnMapEnd() override {}

 private:
  void node(const YAML::Mark& mark) {
    if (!documents.empty() && !documents.back().first_node) documents.back().first_node = mark;
  }
};

/// The first three documents of `text`. Not YAML::LoadAll: yaml-cpp 0.7's never returns on a
/// stray ',' outside any [...] or {...} (found by fuzzing): its parser starts a document there
/// again and again without reading on, so a document that starts where the one before did is
/// the sign of it.
std::vector<DocumentScan::Document> firstDocuments(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentScan scan;
  while (scan.documents.size() < 3 && parser.HandleNextDocument(scan)) {
  }
  return scan.documents;
}

std::size_t lineOf(const YAML::Mark& mark) {
  return mark.is_null() ? 0 : static_cast<std::size_t>(mark.line + 1);
}

}  // namespace

FusionConfig parseFusionConfig(const std::string& yaml_text, const std::string& source,
                               std::optional<StrategyKind> strategy) {
  YAML::Node root;
  try {
    const std::vector<DocumentScan::Document> documents = firstDocuments(yaml_text);
    for (std::size_t d = 1; d < documents.size(); ++d) {
      const YAML::Mark& at = documents[d].start;
      if (at.pos != documents[d - 1].start.pos) continue;
      const std::size_t pos = static_cast<std::size_t>(at.pos);
      throw ParseError(source, lineOf(at),
                       "'" + yaml_text.substr(pos, pos < yaml_text.size() ? 1 : 0) +
                           "' where no YAML value can start (a ',' separates the entries of "
                           "[...] or {...} only)");
    }
    if (documents.size() > 1) {
      throw ParseError(source, lineOf(documents[1].first_node.value_or(documents[1].start)),
                       "a second YAML document (after '---' or '...'): a configuration is one "
                       "document");
    }
    if (!documents.empty()) root = YAML::Load(yaml_text);
  } catch (const YAML::DeepRecursion& e) {  // yaml-cpp's message for it is "bad file"
    throw ParseError(source, static_cast<std::size_t>(e.mark.line + 1),
                     "nested " + std::to_string(e.depth()) +
                         " levels deep, beyond what yaml-cpp reads (a configuration is two "
                         "levels: sections of keys)");
  } catch (const YAML::ParserException& e) {
    const std::size_t line = static_cast<std::size_t>(e.mark.line + 1);
    // yaml-cpp's words for it ("illegal map value", ...) do not say what is wrong.
    if (!e.mark.is_null() && lineIndentedWithTab(yaml_text, line)) {
      throw ParseError(source, line, "a tab in the indentation (YAML indents with spaces)");
    }
    throw ParseError(source, line, e.msg);
  }
  if (!root || root.IsNull())
    return FusionConfig::defaultsFor(strategy.value_or(StrategyKind::kDense));
  if (!root.IsMap()) throw ParseError(source, 1, "the configuration must be a YAML mapping");
  try {
    return readSections(source, root, strategy);
  } catch (const YAML::Exception& e) {  // what the section readers do not name themselves
    throw ParseError(source, e.mark.is_null() ? 0 : static_cast<std::size_t>(e.mark.line + 1),
                     e.msg);
  }
}

FusionConfig loadFusionConfig(const std::string& path, std::optional<StrategyKind> strategy) {
  std::error_code error;
  if (std::filesystem::is_directory(path, error)) {
    throw Error("cannot read configuration file '" + path + "': it is a directory");
  }
  std::ifstream in(path);
  if (!in) {
    throw Error("cannot read configuration file '" + path + "': " + std::strerror(errno));
  }
  std::ostringstream text;
  text << in.rdbuf();
  return parseFusionConfig(text.str(), path, strategy);
}

Strategy makeStrategy(const FusionConfig& config) {
  config.validate();
  std::unique_ptr<Selector> selector;
  std::vector<std::unique_ptr<Filter>> filters;
  switch (config.strategy) {
    case StrategyKind::kDense:
      selector = std::make_unique<DenseSelector>();
      if (config.segment_enabled)
        filters.push_back(std::make_unique<SegmentFilter>(config.segment));
      if (config.motion_consistency_enabled) {
        filters.push_back(std::make_unique<MotionConsistencyFilter>(config.motion_consistency));
      }
      break;
    case StrategyKind::kInterval:
      selector =
          std::make_unique<IntervalSelector>(static_cast<std::size_t>(config.interval_frames));
      filters.push_back(std::make_unique<WindowMeanFilter>(config.window_mean));
      break;
    case StrategyKind::kTurning: {
      selector = std::make_unique<TurningSelector>(config.turning);
      WindowFilterParams refine = config.window_mean;
      refine.window_len = config.turning_refine_window_len;
      filters.push_back(std::make_unique<WindowMeanFilter>(refine));
      break;
    }
    case StrategyKind::kUncertainty:
      selector = std::make_unique<UncertaintySelector>(config.uncertainty);
      break;
    case StrategyKind::kNone:
      selector = std::make_unique<NoSelector>();
      break;
  }
  if (config.gate_enabled && config.strategy != StrategyKind::kNone) {
    filters.push_back(std::make_unique<MahalanobisGate>(config.gate));
  }
  return Strategy(std::move(selector), std::move(filters),
                  ScrRetryParams{static_cast<std::size_t>(config.scr_retry_frames),
                                 static_cast<std::size_t>(config.scr_defer_frames)});
}

FusionPipeline makeFusionPipeline(const FusionConfig& config, ScrSource scr_source,
                                  std::optional<SE3> T_world_body_first) {
  return FusionPipeline(
      config.fusion, [config] { return makeStrategy(config); }, std::move(scr_source),
      T_world_body_first);
}

}  // namespace lcl::frontends
