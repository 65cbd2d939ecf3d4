// The classifier commands: orf-synth, orf-curve (paper Fig. 3), orf-train, orf-predict and
// model info / verify.  Host code: files, text, std containers.  Models and checkpoints
// are written with the atomic write of ports/posix, so a crash never loses the old file.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "args.hpp"
#include "command.hpp"
#include "libsvm.hpp"
#include "otl/core/random.hpp"
#include "otl/orf/compact_model.hpp"
#include "otl/orf/forest.hpp"
#include "otl/orf/forest_merge.hpp"
#include "otl/orf/format_version.hpp"
#include "otl/posix/file.hpp"
#include "otl/report/json.hpp"
#include "otl/report/metrics.hpp"

namespace otl::cli {
namespace {

using orf::ForestConfig;

// ---- LIBSVM ---------------------------------------------------------------------------

bool read_libsvm(const std::string& path, std::uint32_t features, std::uint32_t classes, Dataset& out) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    std::fprintf(stderr, "%s: cannot open\n", path.c_str());
    return false;
  }
  std::ostringstream text;
  text << file.rdbuf();
  std::string error;
  if (!file.good() && !file.eof()) {
    std::fprintf(stderr, "%s: read error\n", path.c_str());
    return false;
  }
  if (!parse_libsvm(text.str(), path, features, classes, out, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  return true;
}

bool write_text_atomic(const std::string& path, const std::string& text) {
  std::string error;
  if (!posix::write_file_atomic(path, text.data(), text.size(), error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  return true;
}

// ---- options ----------------------------------------------------------------------------

/// "--name value" options and positionals; flags without a value are not used here.
struct Options {
  std::vector<std::pair<std::string, std::string>> named;
  Args positional;

  const std::string* find(const std::string& name) const {
    for (const auto& kv : named) {
      if (kv.first == name) return &kv.second;
    }
    return nullptr;
  }
  std::string text(const std::string& name, const std::string& fallback) const {
    const std::string* v = find(name);
    return v != nullptr ? *v : fallback;
  }
};

/// Reads args against the command's flag table (args.hpp: names, kinds and ranges are
/// checked there); out holds the values given, by name without the leading "--".
bool parse_options(const char* command, const Args& args, Options& out, int& exit_code) {
  ParsedArgs p;
  exit_code = parse_or_report(spec_of(command), args, p);
  if (exit_code >= 0) return false;
  out.positional = p.inputs;
  for (const auto& [name, value] : p.given) out.named.emplace_back(name.substr(2), value);
  exit_code = kExitOk;
  return true;
}

/// Unsigned option value; false (with a usage error) when it is not a number.
bool number_option(const char* command, const Options& o, const std::string& name, std::uint64_t& value,
                   int& exit_code) {
  const std::string* text = o.find(name);
  if (text == nullptr) return true;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text->c_str(), &end, 10);
  if (text->empty() || *end != '\0' || (*text)[0] == '-') {
    exit_code = usage_error(command, "--" + name + " wants a non-negative integer, got '" + *text + "'");
    return false;
  }
  value = v;
  return true;
}

bool forest_config(const char* command, const Options& o, ForestConfig& c, int& exit_code) {
  struct Field {
    const char* name;
    std::uint32_t* value;
  };
  const Field fields[] = {{"trees", &c.num_trees},
                          {"depth", &c.max_depth},
                          {"tests", &c.num_random_tests},
                          {"projection", &c.num_projection_features},
                          {"counter", &c.counter_threshold},
                          {"epochs", &c.num_epochs},
                          {"classes", &c.num_classes},
                          {"features", &c.num_features},
                          {"warmup", &c.scaling_warmup_samples},
                          {"replace-interval", &c.replacement_interval_samples},
                          {"replay", &c.replay_capacity_samples},
                          {"replay-updates", &c.replay_updates_per_sample}};
  for (const Field& f : fields) {
    std::uint64_t v = *f.value;
    if (!number_option(command, o, f.name, v, exit_code)) return false;
    *f.value = static_cast<std::uint32_t>(v > 0xFFFFFFFFULL ? 0xFFFFFFFFULL : v);
  }
  std::uint64_t seed = c.seed;
  if (!number_option(command, o, "seed", seed, exit_code)) return false;
  c.seed = seed;
  const std::string score = o.text("score", "gain");
  const std::string scaling = o.text("scaling", "per-feature");
  if (score != "gain" && score != "reference") return (exit_code = usage_error(command, "--score gain|reference")), false;
  if (scaling != "per-feature" && scaling != "common") {
    return (exit_code = usage_error(command, "--scaling per-feature|common")), false;
  }
  c.score_formula = score == "gain" ? orf::ScoreFormula::information_gain : orf::ScoreFormula::reference;
  c.feature_scaling = scaling == "common" ? orf::FeatureScaling::common : orf::FeatureScaling::per_feature;
  if (const std::string* g = o.find("min-gain")) c.min_gain = std::strtof(g->c_str(), nullptr);
  if (const std::string* e = o.find("replace-oob-error")) c.replacement_max_oob_error = std::strtof(e->c_str(), nullptr);
  std::uint64_t budget = c.memory_budget_bytes;
  if (!number_option(command, o, "memory-bytes", budget, exit_code)) return false;
  c.memory_budget_bytes = budget;
  // --nodes N: the budget of N nodes per tree on average ((N + 1) / 2 leaf slots per tree).
  std::uint64_t nodes = 0;
  if (!number_option(command, o, "nodes", nodes, exit_code)) return false;
  if (nodes > 0) {
    const std::uint64_t slots = c.num_trees * ((nodes > 65535 ? 65535 : nodes) + 1U) / 2U;
    c.memory_budget_bytes = orf::Forest::budget_for_leaf_slots(c, static_cast<std::uint32_t>(slots));
  }
  if (c.validate() != Status::ok) {
    exit_code = usage_error(command, "forest parameters out of range (see docs/design/orf.md)");
    return false;
  }
  return true;
}

/// A forest with its arena.
struct HostForest {
  std::vector<std::uint8_t> buffer;
  std::unique_ptr<Arena> arena;
  orf::Forest forest;
  Status init(const ForestConfig& c) {
    buffer.assign(orf::Forest::required_bytes(c), 0);
    arena = std::make_unique<Arena>(buffer.data(), buffer.size());
    return forest.init(c, *arena);
  }
};

// ---- metrics -----------------------------------------------------------------------------

using report::ConfusionMatrix;

/// Confusion matrix [true][predicted] of a labelled test set (metrics in otl/report/metrics.hpp).
ConfusionMatrix score(const std::vector<std::uint32_t>& truth, const std::vector<std::uint32_t>& predicted,
                      std::uint32_t classes) {
  ConfusionMatrix m(classes);
  for (std::size_t i = 0; i < truth.size(); ++i) m.add(truth[i], predicted[i]);
  return m;
}

template <class Model>
bool predict_all(const Model& model, const Dataset& test, std::uint32_t classes, std::vector<std::uint32_t>& labels,
                 std::vector<float>* confidence) {
  labels.assign(test.size(), 0);
  std::vector<float> distribution(classes);
  for (std::size_t i = 0; i < test.size(); ++i) {
    if (model.predict(test.row(i), Span<float>(distribution.data(), classes), labels[i]) != Status::ok) return false;
    if (confidence != nullptr) confidence->push_back(distribution[labels[i]]);
  }
  return true;
}

void print_confusion(const ConfusionMatrix& m) {
  std::printf("confusion (rows = true class, columns = predicted):\n");
  for (const auto& row : m.rows()) {
    for (std::uint64_t v : row) std::printf(" %7llu", static_cast<unsigned long long>(v));
    std::printf("\n");
  }
}

double mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}
/// Sample standard deviation (n - 1); 0 for one value.
double stddev(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = mean(v);
  double s = 0.0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// ---- orf-synth ----------------------------------------------------------------------------

/// Three overlapping, imbalanced classes (car 60 %, pedestrian 25 %, cyclist 15 %) in F
/// dimensions laid out like the descriptor: a point count (100s), metres (10s), a
/// position-dominated covariance block (up to 10^3), fractions.  Each class has a mean per
/// feature; the noise makes about a fifth of the samples ambiguous.
Dataset synthesize(std::size_t n, std::uint32_t features, std::uint64_t seed) {
  Pcg32 rng(seed, 17);
  Dataset d;
  d.num_features = features;
  for (std::size_t i = 0; i < n; ++i) {
    const float u = rng.uniform_float();
    const std::uint32_t label = u < 0.6F ? 0U : (u < 0.85F ? 1U : 2U);
    const float distance_m = 5.0F + 60.0F * rng.uniform_float();
    for (std::uint32_t f = 0; f < features; ++f) {
      const std::uint32_t block = f == 0 ? 0U : (f == 1 ? 1U : (f < 8 ? 2U : (f < 34 ? 3U : 4U)));
      const float scale = block == 0 ? 300.0F : (block == 1 ? 1.0F : (block == 2 ? 200.0F : (block == 3 ? 0.5F : 5.0F)));
      // Class signal: a per-(class, feature) offset in units of the noise, small for most features.
      const std::uint32_t h = (label * 2654435761U) ^ (f * 40503U);
      const float offset = static_cast<float>(h % 7U) * 0.25F - 0.75F;
      float v = scale * (1.5F + offset + 0.9F * static_cast<float>(rng.normal()));
      if (block == 0) v *= 20.0F / distance_m;  // point counts fall with distance
      if (block == 1) v = distance_m + 0.5F * static_cast<float>(rng.normal());
      d.rows.push_back(block == 4 || block == 0 ? std::fabs(v) : v);
    }
    d.labels.push_back(label);
  }
  return d;
}

int run_orf_synth_impl(const Args& args) {
  Options o;
  int exit_code = kExitOk;
  if (!parse_options("orf-synth", args, o, exit_code)) {
    return exit_code;
  }
  if (o.positional.size() != 2) return usage_error("orf-synth", "expected TRAIN.libsvm TEST.libsvm");
  std::uint64_t train_n = 1000;
  std::uint64_t test_n = 2000;
  std::uint64_t seed = 2021;
  std::uint64_t features = 61;
  if (!number_option("orf-synth", o, "train-samples", train_n, exit_code) ||
      !number_option("orf-synth", o, "test-samples", test_n, exit_code) ||
      !number_option("orf-synth", o, "seed", seed, exit_code) ||
      !number_option("orf-synth", o, "features", features, exit_code)) {
    return exit_code;
  }
  if (features < 2 || features > orf::kMaxFeatures) return usage_error("orf-synth", "--features in 2..255");
  constexpr std::uint64_t kMaxSamples = 10000000;  // also keeps the count a size_t on 32-bit hosts
  if (train_n > kMaxSamples || test_n > kMaxSamples) return usage_error("orf-synth", "at most 10000000 samples");
  const auto f = static_cast<std::uint32_t>(features);
  if (!write_text_atomic(o.positional[0], to_libsvm(synthesize(static_cast<std::size_t>(train_n), f, seed))) ||
      !write_text_atomic(o.positional[1],
                         to_libsvm(synthesize(static_cast<std::size_t>(test_n), f, seed + 1000003U)))) {
    return kExitFailure;
  }
  std::printf("wrote %llu training and %llu test samples, %u features\n", static_cast<unsigned long long>(train_n),
              static_cast<unsigned long long>(test_n), f);
  return kExitOk;
}

// ---- orf-curve ----------------------------------------------------------------------------

struct CurveStep {
  std::size_t samples = 0;
  std::vector<double> accuracy;
  std::vector<double> macro_f1;
  ConfusionMatrix confusion;  // summed over seeds
};

/// Learns samples [begin, end): the online pass, or E epochs over them.
void learn_step(orf::Forest& forest, const Dataset& train, std::size_t begin, std::size_t end,
                std::uint64_t per_step_epochs, std::vector<std::uint32_t>& order) {
  if (per_step_epochs == 0) {
    for (std::size_t i = begin; i < end; ++i) (void)forest.update(train.row(i), train.labels[i]);
    return;
  }
  const std::size_t n = end - begin;
  (void)forest.train(Span<const float>(train.rows.data() + begin * train.num_features, n * train.num_features),
                     Span<const std::uint32_t>(train.labels.data() + begin, n), Span<std::uint32_t>(order.data(), n),
                     static_cast<std::uint32_t>(per_step_epochs));
}

/// The learning curve as metrics.json writes its numbers (report::Json, the one JSON writer).
std::string curve_json(const std::vector<CurveStep>& steps) {
  report::Json list = report::Json::array();
  for (const CurveStep& st : steps) {
    report::Json confusion = report::Json::array();
    for (const std::vector<std::uint64_t>& row : st.confusion.rows()) confusion.push(report::Json::array_of(row));
    report::Json step = report::Json::object();
    step.set("samples", st.samples)
        .set("acc_mean", mean(st.accuracy))
        .set("acc_std", stddev(st.accuracy))
        .set("macro_f1_mean", mean(st.macro_f1))
        .set("macro_f1_std", stddev(st.macro_f1))
        .set("confusion", std::move(confusion));
    list.push(std::move(step));
  }
  report::Json root = report::Json::object();
  root.set("steps", std::move(list));
  return report::to_json(root);  // ends in a newline
}

int run_orf_curve_impl(const Args& args) {
  Options o;
  int exit_code = kExitOk;
  if (!parse_options("orf-curve", args, o, exit_code)) {
    return exit_code;
  }
  ForestConfig c;
  std::uint64_t step = 100;
  std::uint64_t step_count = 10;
  std::uint64_t seeds = 10;
  std::uint64_t per_step_epochs = 0;
  if (!forest_config("orf-curve", o, c, exit_code) || !number_option("orf-curve", o, "step", step, exit_code) ||
      !number_option("orf-curve", o, "steps", step_count, exit_code) ||
      !number_option("orf-curve", o, "seeds", seeds, exit_code) ||
      !number_option("orf-curve", o, "per-step-epochs", per_step_epochs, exit_code)) {
    return exit_code;
  }
  if (step == 0 || seeds == 0) return usage_error("orf-curve", "--step and --seeds must be positive");
  const std::string epochs_over = o.text("epochs-over", "step");
  if (epochs_over != "step" && epochs_over != "all") return usage_error("orf-curve", "--epochs-over step|all");
  const bool over_all = epochs_over == "all" && per_step_epochs > 0;
  Dataset train;
  Dataset test;
  if (!read_libsvm(o.positional[0], c.num_features, c.num_classes, train) ||
      !read_libsvm(o.positional[1], c.num_features, c.num_classes, test)) {
    return kExitFailure;
  }
  std::vector<CurveStep> steps;
  for (std::uint64_t k = 1; k <= step_count && (k - 1) * step < train.size(); ++k) {
    CurveStep s;
    s.samples = static_cast<std::size_t>(std::min<std::uint64_t>(k * step, train.size()));
    s.confusion = ConfusionMatrix(c.num_classes);
    steps.push_back(s);
  }
  HostForest host;
  std::vector<std::uint32_t> order(train.size());
  std::vector<std::uint32_t> predicted;
  const std::uint64_t base_seed = c.seed;
  for (std::uint64_t seed = 0; seed < seeds; ++seed) {
    c.seed = base_seed + seed;
    if (host.init(c) != Status::ok) {
      std::fprintf(stderr, "orf-curve: cannot initialise the forest (%zu bytes)\n", orf::Forest::required_bytes(c));
      return kExitFailure;
    }
    std::size_t learned = 0;
    for (CurveStep& s : steps) {
      learn_step(host.forest, train, over_all ? 0 : learned, s.samples, per_step_epochs, order);
      learned = s.samples;
      predict_all(host.forest, test, c.num_classes, predicted, nullptr);
      const ConfusionMatrix m = score(test.labels, predicted, c.num_classes);
      s.accuracy.push_back(report::accuracy(m));
      s.macro_f1.push_back(report::macro_f1(m));
      s.confusion.merge(m);
    }
  }
  std::printf("%8s  %-17s  %-17s\n", "samples", "accuracy", "macro-F1");
  for (const CurveStep& s : steps) {
    std::printf("%8zu  %.4f +- %.4f  %.4f +- %.4f\n", s.samples, mean(s.accuracy), stddev(s.accuracy), mean(s.macro_f1),
                stddev(s.macro_f1));
  }
  std::printf("(%llu seeds from %llu, %s; confusion in the JSON is summed over seeds)\n",
              static_cast<unsigned long long>(seeds), static_cast<unsigned long long>(base_seed),
              per_step_epochs == 0 ? "pure online pass"
                                   : (over_all ? "epochs over all samples so far" : "epochs over each new step"));
  if (const std::string* json = o.find("json")) {
    if (!write_text_atomic(*json, curve_json(steps))) return kExitFailure;
  }
  return kExitOk;
}

// ---- orf-train / orf-predict ------------------------------------------------------------------

bool read_bytes(const std::string& path, std::vector<std::uint8_t>& bytes) {
  std::string error;
  if (!posix::read_file(path, bytes, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return false;
  }
  return true;
}

/// Why a model file was refused: for a format version this build does not read, which
/// otl wrote it and which versions this one reads; else the status name.
std::string refusal(const std::vector<std::uint8_t>& bytes, Status s) {
  char text[256];
  orf::describe_refusal(ConstByteSpan(bytes.data(), bytes.size()), s, text, sizeof text);
  return text;
}

/// "writer otl 0.3.0, content fingerprint 1a2b3c4d" for `otl model info` (docs/model-format.md).
void print_writer(ConstByteSpan bytes) {
  char writer[128];
  orf::describe_writer(bytes, writer, sizeof writer);
  std::printf("writer %s, content fingerprint %08x\n", writer, orf::content_fingerprint(bytes));
}

/// A forest restored from a checkpoint file (its config wins over the flags).
bool resume(const std::string& path, HostForest& host) {
  std::vector<std::uint8_t> bytes;
  if (!read_bytes(path, bytes)) return false;
  ForestConfig stored;
  Status s = orf::Forest::read_checkpoint_config(ConstByteSpan(bytes.data(), bytes.size()), stored);
  if (s == Status::ok) s = host.init(stored);
  if (s == Status::ok) s = host.forest.restore_checkpoint(ConstByteSpan(bytes.data(), bytes.size()));
  if (s != Status::ok) std::fprintf(stderr, "%s: not a usable checkpoint (%s)\n", path.c_str(), refusal(bytes, s).c_str());
  return s == Status::ok;
}

int run_orf_train_impl(const Args& args) {
  Options o;
  int exit_code = kExitOk;
  if (!parse_options("orf-train", args, o, exit_code)) {
    return exit_code;
  }
  ForestConfig c;
  if (!forest_config("orf-train", o, c, exit_code)) return exit_code;
  const bool batch = o.find("epochs") != nullptr;  // --epochs E: batch epochs; default the online pass
  if (o.positional.size() != 1 || o.find("out") == nullptr) {
    return usage_error("orf-train", "expected TRAIN.libsvm --out MODEL");
  }
  // An output that cannot be written is an error before the training, not after it.
  for (const char* key : {"out", "checkpoint-out"}) {
    std::string error;
    if (o.find(key) != nullptr && !posix::check_writable(*o.find(key), error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return kExitFailure;
    }
  }
  HostForest host;
  if (const std::string* from = o.find("resume")) {
    if (!resume(*from, host)) return kExitFailure;
  } else if (host.init(c) != Status::ok) {
    std::fprintf(stderr, "orf-train: cannot initialise the forest\n");
    return kExitFailure;
  }
  const ForestConfig& used = host.forest.config();
  Dataset train;
  if (!read_libsvm(o.positional[0], used.num_features, used.num_classes, train)) return kExitFailure;
  std::vector<std::uint32_t> order(train.size());
  if (batch) {
    (void)host.forest.train(Span<const float>(train.rows.data(), train.rows.size()),
                            Span<const std::uint32_t>(train.labels.data(), train.size()),
                            Span<std::uint32_t>(order.data(), order.size()), c.num_epochs);
  } else {
    for (std::size_t i = 0; i < train.size(); ++i) (void)host.forest.update(train.row(i), train.labels[i]);
  }
  std::vector<std::uint8_t> model(host.forest.compact_model_bytes());
  std::size_t written = 0;
  if (host.forest.write_compact_model(ByteSpan(model.data(), model.size()), written) != Status::ok) {
    std::fprintf(stderr, "orf-train: serialising the model failed\n");
    return kExitFailure;
  }
  // The model and its checkpoint are one result: both are replaced, or neither.
  std::vector<posix::FileContent> files{{*o.find("out"), model.data(), model.size()}};
  std::vector<std::uint8_t> checkpoint;
  if (const std::string* checkpoint_path = o.find("checkpoint-out")) {
    checkpoint.resize(host.forest.checkpoint_bytes());
    if (host.forest.write_checkpoint(ByteSpan(checkpoint.data(), checkpoint.size()), written) != Status::ok) {
      std::fprintf(stderr, "orf-train: serialising the checkpoint failed\n");
      return kExitFailure;
    }
    files.push_back({*checkpoint_path, checkpoint.data(), checkpoint.size()});
  }
  std::string error;
  if (!posix::write_files_atomic(files, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitFailure;
  }
  const orf::ForestStats& st = host.forest.stats();
  std::printf("learned %llu samples (%llu in this run), %llu splits, %llu split attempts refused by full pools; "
              "model %zu bytes\n",
              static_cast<unsigned long long>(st.samples_learned), static_cast<unsigned long long>(train.size()),
              static_cast<unsigned long long>(st.splits), static_cast<unsigned long long>(st.splits_refused),
              model.size());
  return kExitOk;
}

/// Opens a compact model file; prints why not.
bool open_model(const std::string& path, std::vector<std::uint8_t>& bytes, orf::CompactModel& model) {
  if (!read_bytes(path, bytes)) return false;
  const Status s = model.open(ConstByteSpan(bytes.data(), bytes.size()));
  if (s != Status::ok) {
    std::fprintf(stderr, "%s: not a valid compact model (%s)\n", path.c_str(), refusal(bytes, s).c_str());
  }
  return s == Status::ok;
}

int run_orf_predict_impl(const Args& args) {
  Options o;
  int exit_code = kExitOk;
  if (!parse_options("orf-predict", args, o, exit_code)) return exit_code;
  if (o.positional.size() != 1 || o.find("model") == nullptr) {
    return usage_error("orf-predict", "expected --model MODEL TEST.libsvm");
  }
  std::vector<std::uint8_t> bytes;
  orf::CompactModel model;
  if (!open_model(*o.find("model"), bytes, model)) return kExitFailure;
  Dataset test;
  if (!read_libsvm(o.positional[0], model.num_features(), model.num_classes(), test)) return kExitFailure;
  std::vector<std::uint32_t> predicted;
  std::vector<float> confidence;
  predict_all(model, test, model.num_classes(), predicted, &confidence);
  const ConfusionMatrix m = score(test.labels, predicted, model.num_classes());
  std::printf("samples %zu  accuracy %.4f  macro-F1 %.4f\n", test.size(), report::accuracy(m), report::macro_f1(m));
  print_confusion(m);
  if (const std::string* out = o.find("predictions")) {
    std::string text;
    char line[64];
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      std::snprintf(line, sizeof line, "%u %.6f\n", predicted[i], static_cast<double>(confidence[i]));
      text += line;
    }
    if (!write_text_atomic(*out, text)) return kExitFailure;
  }
  return kExitOk;
}

// ---- model info / verify ---------------------------------------------------------------------

void print_model_info(const orf::CompactModel& model) {
  std::printf("compact model v%u: K %u classes, F %u features, T %u trees, %u-feature tests\n",
              model.format_version(), model.num_classes(), model.num_features(), model.num_trees(),
              model.projection_features());
  std::printf("nodes %u (%u leaves, %u splits), %zu bytes: %zu per node record, %zu per leaf payload\n",
              model.total_nodes(), model.total_leaves(), model.total_nodes() - model.total_leaves(), model.size_bytes(),
              model.node_record_bytes(), model.leaf_record_bytes());
  std::vector<std::uint32_t> histogram(orf::kMaxDepth + 1, 0);
  std::uint32_t deepest = 0;
  for (std::size_t t = 0; t < model.num_trees(); ++t) {
    (void)model.add_depth_histogram(t, Span<std::uint32_t>(histogram.data(), histogram.size()));
    const orf::CompactTreeShape shape = model.tree_shape(t);
    deepest = std::max(deepest, shape.depth);
    if (t < 5 || t + 1 == model.num_trees()) {
      std::printf("  tree %3zu: %5u nodes, depth %u\n", t, shape.node_count, shape.depth);
    } else if (t == 5) {
      std::printf("  ...\n");
    }
  }
  std::printf("leaves per depth:");
  for (std::uint32_t d = 0; d <= deepest; ++d) std::printf(" %u:%u", d, histogram[d]);
  std::printf("\n");
  print_writer(model.bytes());
}

/// Reads a checkpoint fully (CRC and structure); prints its config when info is set.
bool check_checkpoint(const std::string& path, const std::vector<std::uint8_t>& bytes, bool info) {
  ForestConfig c;
  const ConstByteSpan span(bytes.data(), bytes.size());
  Status s = orf::Forest::read_checkpoint_config(span, c);
  HostForest host;
  if (s == Status::ok) s = host.init(c);
  if (s == Status::ok) s = host.forest.restore_checkpoint(span);
  if (s != Status::ok) {
    std::fprintf(stderr, "%s: invalid checkpoint (%s)\n", path.c_str(), refusal(bytes, s).c_str());
    return false;
  }
  if (info) {
    const orf::ForestStats& st = host.forest.stats();
    const orf::ForestPools pools = orf::Forest::pools(c);
    std::printf("checkpoint v%u: K %u, F %u, T %u, depth %u, tests %u, projection %u, counter %u, budget %llu bytes "
                "(%u leaf slots, %u nodes per tree), warm-up %u, replacement every %u samples above OOB error %.3f, "
                "seed %llu\n",
                orf::identify_model_file(span).version, c.num_classes, c.num_features, c.num_trees, c.max_depth,
                c.num_random_tests, c.num_projection_features, c.counter_threshold, static_cast<unsigned long long>(c.memory_budget_bytes), pools.leaf_slots,
                pools.nodes_per_tree, c.scaling_warmup_samples, c.replacement_interval_samples,
                static_cast<double>(c.replacement_max_oob_error), static_cast<unsigned long long>(c.seed));
    std::printf("trees replaced %llu, split attempts refused %llu, samples lost %llu\n",
                static_cast<unsigned long long>(st.trees_replaced), static_cast<unsigned long long>(st.splits_refused),
                static_cast<unsigned long long>(st.samples_lost()));
    std::printf("learned %llu samples, %llu splits, OOB error %llu / %llu, %zu bytes\n",
                static_cast<unsigned long long>(st.samples_learned), static_cast<unsigned long long>(st.splits),
                static_cast<unsigned long long>(st.oob_errors), static_cast<unsigned long long>(st.oob_samples),
                bytes.size());
    print_writer(span);
  }
  return true;
}

// ---- model merge ------------------------------------------------------------------------------

/// "A.ckpt: what is wrong" for a refused merge (report.problem says what, problem_input where).
void print_merge_problem(const Args& inputs, const std::vector<std::vector<std::uint8_t>>& bytes,
                         const orf::MergeReport& report, Status s) {
  const std::string& file = inputs[report.problem_input];
  const std::string& base = inputs[0];
  ForestConfig mine;
  ForestConfig theirs;
  const auto config_of = [&bytes](std::size_t i, ForestConfig& c) {
    (void)orf::Forest::read_checkpoint_config(ConstByteSpan(bytes[i].data(), bytes[i].size()), c);
  };
  config_of(report.problem_input, mine);
  config_of(0, theirs);
  switch (report.problem) {
    case orf::MergeProblem::damaged_checkpoint:
      std::fprintf(stderr, "%s: not a usable checkpoint (%s)\n", file.c_str(),
                   refusal(bytes[report.problem_input], report.input_status).c_str());
      break;
    case orf::MergeProblem::classes_differ:
      std::fprintf(stderr, "%s: a forest of %u classes, but %s has %u: class sets differ\n", file.c_str(),
                   mine.num_classes, base.c_str(), theirs.num_classes);
      break;
    case orf::MergeProblem::features_differ:
      std::fprintf(stderr, "%s: a forest of %u features, but %s has %u: feature layouts differ\n", file.c_str(),
                   mine.num_features, base.c_str(), theirs.num_features);
      break;
    case orf::MergeProblem::config_differs:
      std::fprintf(stderr, "%s: forest parameters differ from %s's (only the seed may; see otl model info)\n",
                   file.c_str(), base.c_str());
      break;
    case orf::MergeProblem::feature_scaling_differs:
      std::fprintf(stderr,
                   "%s: its feature scaling (the warm-up ranges) differs from %s's: merge vehicles that started "
                   "from one base checkpoint (docs/design/orf.md, \"Fleet merge\")\n",
                   file.c_str(), base.c_str());
      break;
    default:
      std::fprintf(stderr, "otl model merge: %s (%s)\n", orf::to_string(report.problem), to_string(s));
  }
}

/// o: the parsed `otl model merge ...` with "merge" taken off the inputs.
int run_model_merge(const Options& o) {
  int exit_code = kExitOk;
  const std::string ranking = o.text("ranking", "relative");
  if (ranking != "relative" && ranking != "absolute") return usage_error("model", "--ranking wants relative or absolute");
  if (o.positional.empty() || o.find("out") == nullptr) {
    return usage_error("model", "merge expects A.ckpt [B.ckpt ...] --out MERGED.ckpt");
  }
  orf::MergeOptions options;
  std::uint64_t trees = 0;
  std::uint64_t budget = 0;
  if (!number_option("model", o, "trees", trees, exit_code) ||
      !number_option("model", o, "memory-bytes", budget, exit_code) ||
      !number_option("model", o, "min-age", options.min_age_samples, exit_code)) {
    return exit_code;
  }
  if (trees > orf::kMaxTrees) return usage_error("model", "--trees wants 1.." + std::to_string(orf::kMaxTrees));
  if (o.positional.size() > orf::kMaxMergeInputs) {
    return usage_error("model", "merge takes at most " + std::to_string(orf::kMaxMergeInputs) + " checkpoints");
  }
  options.ranking = ranking == "absolute" ? orf::MergeRanking::absolute : orf::MergeRanking::relative_to_own_forest;
  options.num_trees = static_cast<std::uint32_t>(trees);
  options.memory_budget_bytes = budget;
  for (const char* key : {"out", "model-out"}) {
    std::string error;
    if (o.find(key) != nullptr && !posix::check_writable(*o.find(key), error)) {
      std::fprintf(stderr, "%s\n", error.c_str());
      return kExitFailure;
    }
  }
  const Args& inputs = o.positional;
  std::vector<std::vector<std::uint8_t>> bytes(inputs.size());
  std::vector<ConstByteSpan> spans;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    if (!read_bytes(inputs[i], bytes[i])) return kExitFailure;
    spans.emplace_back(bytes[i].data(), bytes[i].size());
  }
  const Span<const ConstByteSpan> view(spans.data(), spans.size());
  std::vector<std::uint8_t> scratch(orf::ForestMerge::scratch_bytes(view, options));
  Arena arena(scratch.data(), scratch.size());
  orf::ForestMerge merge;
  orf::MergeReport report;
  const Status s = merge.merge(view, options, arena, report);
  if (s != Status::ok) {
    print_merge_problem(inputs, bytes, report, s);
    return kExitFailure;
  }
  const orf::Forest& merged = merge.forest();
  std::vector<std::uint8_t> checkpoint(merged.checkpoint_bytes());
  std::vector<std::uint8_t> model(merged.compact_model_bytes());
  std::size_t written = 0;
  if (merged.write_checkpoint(ByteSpan(checkpoint.data(), checkpoint.size()), written) != Status::ok ||
      merged.write_compact_model(ByteSpan(model.data(), model.size()), written) != Status::ok) {
    std::fprintf(stderr, "otl model merge: serialising the merged forest failed\n");
    return kExitFailure;
  }
  // The merged checkpoint must read back as any other (every field validated) before it
  // replaces anything.
  HostForest check;
  Status verified = check.init(merged.config());
  if (verified == Status::ok) verified = check.forest.restore_checkpoint(ConstByteSpan(checkpoint.data(), checkpoint.size()));
  if (verified != Status::ok) {
    std::fprintf(stderr, "%s: the merged checkpoint does not read back (%s)\n", o.find("out")->c_str(), to_string(verified));
    return kExitFailure;
  }
  std::vector<posix::FileContent> files{{*o.find("out"), checkpoint.data(), checkpoint.size()}};
  if (const std::string* model_out = o.find("model-out")) files.push_back({*model_out, model.data(), model.size()});
  std::string error;
  if (!posix::write_files_atomic(files, error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return kExitFailure;
  }
  std::printf("merged %u checkpoint(s) into %u trees:", report.inputs, merged.config().num_trees);
  for (std::size_t i = 0; i < inputs.size(); ++i) std::printf(" %s %u,", inputs[i].c_str(), report.chosen_from[i]);
  std::printf(" fresh %u\n", report.fresh);
  std::printf("candidates %u: %u duplicates skipped, %u did not fit the pools (%u by nodes, %u by leaf slots), "
              "%u chosen below the age floor of %llu samples\n",
              report.candidates, report.duplicates, report.did_not_fit_nodes + report.did_not_fit_slots,
              report.did_not_fit_nodes, report.did_not_fit_slots, report.below_age_floor,
              static_cast<unsigned long long>(options.min_age_samples));
  std::printf("wrote %s (%zu bytes)", o.find("out")->c_str(), checkpoint.size());
  if (const std::string* model_out = o.find("model-out")) std::printf(" and %s (%zu bytes)", model_out->c_str(), model.size());
  std::printf("\n");
  return kExitOk;
}

int run_model_impl(const Args& all_args) {
  Options o;
  int exit_code = kExitOk;
  if (!parse_options("model", all_args, o, exit_code)) return exit_code;
  const std::string sub = o.positional.front();
  o.positional.erase(o.positional.begin());
  if (sub == "merge") return run_model_merge(o);
  if (sub != "info" && sub != "verify") {
    const std::string near = closest_name({"info", "verify", "merge"}, sub);
    return usage_error("model", "unknown subcommand '" + sub + "': expected info, verify or merge" +
                                    (near.empty() ? std::string() : "; did you mean " + near + "?"));
  }
  if (o.positional.size() != 1) return usage_error("model", sub + " takes one FILE");
  if (!o.named.empty()) return usage_error("model", "--" + o.named.front().first + " is a flag of merge, not of " + sub);
  const Args args = {sub, o.positional.front()};
  std::vector<std::uint8_t> bytes;
  if (!read_bytes(args[1], bytes)) return kExitFailure;
  const bool is_checkpoint = bytes.size() >= 4 && bytes[0] == 'O' && bytes[1] == 'T' && bytes[2] == 'L' && bytes[3] == 'C';
  const bool info = args[0] == "info";
  if (is_checkpoint) {
    if (!check_checkpoint(args[1], bytes, info)) return kExitFailure;
  } else {
    orf::CompactModel model;
    const Status s = model.open(ConstByteSpan(bytes.data(), bytes.size()));
    if (s != Status::ok) {
      std::fprintf(stderr, "%s: invalid compact model (%s)\n", args[1].c_str(), refusal(bytes, s).c_str());
      return kExitFailure;
    }
    if (info) print_model_info(model);
  }
  if (!info) std::printf("%s: ok (CRC and structure)\n", args[1].c_str());
  return kExitOk;
}

}  // namespace

int run_orf_synth(const Args& args) { return run_orf_synth_impl(args); }
int run_orf_curve(const Args& args) { return run_orf_curve_impl(args); }
int run_orf_train(const Args& args) { return run_orf_train_impl(args); }
int run_orf_predict(const Args& args) { return run_orf_predict_impl(args); }
int run_model(const Args& args) { return run_model_impl(args); }

}  // namespace otl::cli
