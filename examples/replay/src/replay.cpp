// The replay engine: frames -> pipeline -> scores, files and pictures (docs/replay.md).

#include "otl/replay/replay.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <map>
#include <memory>

#include "otl/core/version.hpp"
#include "otl/host/build_commit.hpp"
#include "otl/kitti/label_input.hpp"
#include "otl/kitti/labels.hpp"
#include "otl/kitti/velodyne.hpp"
#include "otl/orf/format_version.hpp"
#include "otl/posix/arena_owned.hpp"
#include "otl/posix/file.hpp"
#include "otl/posix/port.hpp"
#include "otl/replay/evaluation.hpp"
#include "otl/replay/teacher.hpp"
#include "otl/report/bev.hpp"
#include "otl/report/json.hpp"
#include "otl/report/progress.hpp"
#include "otl/report/summary.hpp"
#include "otl/replay/resume_state.hpp"
#include "otl/replay/run_directory.hpp"
#include "frame_exports.hpp"
#include "run_state.hpp"
#include "text_stream.hpp"

namespace otl::replay {
namespace {

using detail::CurvePoint;
using detail::RunSummary;
using detail::PerfectCamera;
using detail::PrequentialWindow;

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_interrupt(int) { g_interrupted = 1; }

constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitInterrupted = 130;
constexpr int kExitKilled = 137;
constexpr std::size_t kTrailLength = 30;
constexpr const char* kResumeFile = "resume.state";
struct OwnedPipeline : posix::ArenaOwned<pipeline::Pipeline> {
  explicit OwnedPipeline(const pipeline::PipelineConfig& config)
      : ArenaOwned(config, &posix::monotonic_time_us), p(object) {}
  pipeline::Pipeline& p;
};

/// One frame's inputs, owning what the pipeline::Frame views.
struct LoadedFrame {
  SourceFrame source;  ///< the frame, its cloud and pose
  std::vector<label::Detection2D> detections;
  label::CameraModel camera;
  pipeline::Frame frame;
};

bool load_frame(const Source& source, std::size_t i, LoadedFrame& out, std::string& error) {
  if (!load_source_frame(source, i, out.source, error)) return false;
  const kitti::Frame& f = out.source.frame;
  const std::vector<PointXYZI>& points = out.source.points;
  out.detections = kitti::to_label_detections(f.detections);
  out.camera = camera_of(f);
  out.frame = pipeline::Frame{};
  out.frame.points = PointView(points.data(), points.size());
  out.frame.timestamp_s = f.timestamp_s;
  out.frame.index = static_cast<std::uint32_t>(f.index);
  out.frame.sensor_to_world = out.source.pose ? &*out.source.pose : nullptr;
  out.frame.detections = Span<const label::Detection2D>(out.detections.data(), out.detections.size());
  out.frame.camera = &out.camera;
  return true;
}

using detail::join;
using detail::write_text;

bool write_bytes(const std::string& path, const std::vector<std::uint8_t>& bytes, std::string& error) {
  return posix::write_file_atomic(path, bytes.data(), bytes.size(), error);
}

template <class Writer>
std::vector<std::uint8_t> serialize(std::size_t size, Writer&& write) {
  std::vector<std::uint8_t> bytes(size);
  std::size_t written = 0;
  if (write(ByteSpan(bytes.data(), bytes.size()), written) != Status::ok) return {};
  bytes.resize(written);
  return bytes;
}

/// Training / held-out frames: positions into a source's frames.
struct Split {
  std::vector<std::size_t> train;
  std::vector<std::size_t> eval;
};

std::vector<std::size_t> frames_in_range(const Source& s, const ReplayOptions& o) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < frame_count(s); ++i) {
    const int index = frame_index(s, i);
    if (!o.has_frames || (index >= o.first_frame && index < o.end_frame)) out.push_back(i);
  }
  return out;
}

class Run {
 public:
  Run(const ReplayOptions& o, const Source& train, const Source& eval, Split split, std::string out_dir,
      bool main_run)
      : o_(o), train_(train), eval_(eval), split_(std::move(split)), out_(std::move(out_dir)), main_(main_run),
        config_(replay_pipeline_config(o)) {}

  int execute(RunSummary& summary);

 private:
  bool prepare(std::string& error);
  bool restore(std::string& error);
  detail::ResumeIdentity identity() const;
  void collect_eval_rows();
  void process(LoadedFrame& lf, bool replaying);
  void skip_missing_before(std::size_t position);
  void count(Status status, std::uint32_t flags);
  void score_prequential(const std::vector<kitti::ClusterTruth>& truths);
  /// Closes the prequential window when frames_done_ reaches its end (or force: the run's end).
  void close_window(bool force);
  void teach(const std::vector<kitti::ClusterTruth>& truths, bool replaying);
  bool open_streams(std::string& error);
  void append_samples();
  void append_tracks(const kitti::Frame& f);
  void stream(detail::TextStream& to, const std::string& text);
  void export_objects(const kitti::Frame& f);
  void settle_scores(std::uint32_t frame);
  void update_trails();
  void draw(const LoadedFrame& lf, std::string& error);
  CurvePoint curve_point() const;
  /// last: the run stops here (finished or interrupted): the streamed outputs are published.
  bool save(bool finished, bool last, std::string& error);
  void finish();

  const ReplayOptions& o_;
  const Source& train_;
  const Source& eval_;
  Split split_;
  std::string out_;
  bool main_;
  pipeline::PipelineConfig config_;
  std::unique_ptr<OwnedPipeline> pipeline_;
  std::unique_ptr<GroundTruthTeacher> teacher_;
  std::vector<LabelledRow> eval_rows_;
  PseudoLabelScorer scorer_;
  /// Live track id -> its last kTrailLength tracking-frame positions (update_trails() drops
  /// the tracks that died).
  std::map<std::uint32_t, std::deque<Vec2f>> trails_;
  /// samples.libsvm and tracks.txt, streamed to disk as the frames run (text_stream.hpp).
  detail::TextStream samples_;
  detail::TextStream tracks_;
  detail::StreamMark samples_mark_;  ///< --resume: where they stood at the checkpoint
  detail::StreamMark tracks_mark_;
  std::string frame_text_;           ///< one frame's lines, reused (its capacity is a frame's)
  std::string stream_error_;         ///< the first failed append (the run then stops)
  std::size_t frames_done_ = 0;
  std::size_t resume_frames_ = 0;
  std::vector<std::size_t> picture_positions_;
  RunSummary s_;
  PrequentialWindow window_;  ///< the open window of the prequential series
};

/// Makes root/relative level by level without ever making root itself: a run directory that
/// vanished is not brought back by its sub-folders.
void make_subdirectories(const std::string& root, const std::string& relative, std::error_code& ec) {
  std::filesystem::path at(root);
  for (const std::filesystem::path& part : std::filesystem::path(relative)) {
    at /= part;
    if (!std::filesystem::is_directory(at, ec)) std::filesystem::create_directory(at, ec);
    if (ec) return;
  }
}

bool Run::prepare(std::string& error) {
  pipeline_ = std::make_unique<OwnedPipeline>(config_);
  teacher_ = std::make_unique<GroundTruthTeacher>(config_);
  if (pipeline_->status != Status::ok || teacher_->status() != Status::ok) {
    error = "pipeline initialisation failed";
    return false;
  }
  s_.wiring = o_.wiring;
  s_.has_truth = train_.has_labels;
  const std::size_t n = split_.train.size();
  for (std::uint32_t k = 1; main_ && k <= o_.pictures && n > 0; ++k) {
    picture_positions_.push_back(std::min(n - 1, static_cast<std::size_t>(k) * n / (o_.pictures + 1)));
  }
  std::error_code ec;
  // The main run's directory was made and probed by prepare_output(); one that vanished since
  // is an error, never silently made again (the ablation's sub-runs make their own).
  if (main_ && !std::filesystem::is_directory(out_, ec)) {
    error = out_ + ": the output directory vanished";
    return false;
  }
  std::filesystem::create_directories(out_, ec);
  if (ec) {
    error = out_ + ": cannot create (" + ec.message() + ")";
    return false;
  }
  if (!o_.model_in.empty() && !o_.resume) {
    std::vector<std::uint8_t> bytes;
    if (!posix::read_file(o_.model_in, bytes, error)) return false;
    const Status st = pipeline_->p.restore_checkpoint(ConstByteSpan(bytes.data(), bytes.size()));
    if (st != Status::ok) {
      char why[256];
      orf::describe_refusal(ConstByteSpan(bytes.data(), bytes.size()), st, why, sizeof why);
      error = o_.model_in + ": not a usable otl checkpoint for this configuration (" + why + ")";
      return false;
    }
  }
  if (o_.resume && !restore(error)) return false;
  if (!open_streams(error)) return false;
  // The export folders only once the run can start: a refused --model-in leaves OUT empty.
  for (const char* dir : {detail::kObjectExportDir, detail::kTrackingExportDir, detail::kCloudExportDir}) {
    if (main_ && !ec) make_subdirectories(out_, dir, ec);
  }
  if (ec) error = out_ + ": cannot create the export folders (" + ec.message() + ")";
  return !ec;
}

/// --resume: the forests from their checkpoints, the scores that depend on the forest at the
/// time from resume.state; the frames before the checkpoint are replayed without learning.
bool Run::restore(std::string& error) {
  std::vector<std::uint8_t> file;
  const std::string path = join(out_, kResumeFile);
  if (!posix::read_file(path, file, error)) return false;
  detail::ResumeState state;
  if (!detail::decode_resume_state(file, state, error) || !detail::check_progress(state.progress, identity(), error)) {
    error = path + ": " + error;
    return false;
  }
  Status st = pipeline_->p.restore_checkpoint(ConstByteSpan(state.checkpoint.data(), state.checkpoint.size()));
  if (st == Status::ok) st = teacher_->forest().restore_checkpoint(ConstByteSpan(state.teacher.data(), state.teacher.size()));
  if (st != Status::ok) {
    error = path + ": damaged checkpoint inside the resume state (" + std::string(to_string(st)) + ")";
    return false;
  }
  const report::Json& progress = state.progress;
  resume_frames_ = static_cast<std::size_t>(detail::count_value(*progress.find("frames_done")));
  samples_mark_ = detail::stream_mark_of(progress, "samples.libsvm");
  tracks_mark_ = detail::stream_mark_of(progress, "tracks.txt");
  const report::Json& preq = *progress.find("prequential");
  for (std::size_t t = 0; t < preq.size(); ++t) {
    for (std::size_t p = 0; p < preq.at(t).size(); ++p) {
      s_.prequential.add(static_cast<std::uint32_t>(t), static_cast<std::uint32_t>(p), detail::count_value(preq.at(t).at(p)));
    }
  }
  const report::Json* windows = progress.find("prequential_windows");
  const report::Json* open = progress.find("open_window");
  bool windows_ok = windows != nullptr && windows->is_array() && open != nullptr &&
                    detail::window_from_json(*open, window_);
  for (std::size_t i = 0; windows_ok && i < windows->size(); ++i) {
    PrequentialWindow w;
    windows_ok = detail::window_from_json(windows->at(i), w);
    s_.prequential_windows.push_back(w);
  }
  if (!windows_ok) {
    error = path + ": damaged progress (prequential_windows)";
    return false;
  }
  const report::Json& curve = *progress.find("curve");
  for (std::size_t i = 0; i < curve.size(); ++i) {  // check_progress: counts integral <= 2^53, scores in [0, 1]
    const report::Json& c = curve.at(i);
    const auto num = [&](const char* key) { return c.find(key)->as_double(); };
    // The prequential scores are optional (null before the first prediction): anything but a
    // score in [0, 1] leaves a gap in the curve rather than a wrong point.
    const auto optional_score = [&](const char* key) {
      const report::Json* v = c.find(key);
      const double d = v != nullptr && v->is_number() ? v->as_double() : std::nan("");
      return d >= 0.0 && d <= 1.0 ? d : std::nan("");
    };
    s_.curve.push_back(CurvePoint{static_cast<std::uint64_t>(num("frames")), static_cast<std::uint64_t>(num("samples")),
                                  static_cast<std::uint64_t>(num("teacher_samples")), num("accuracy"),
                                  num("macro_f1"), num("teacher_accuracy"), num("teacher_macro_f1"),
                                  optional_score("prequential_accuracy"), optional_score("prequential_macro_f1")});
  }
  return true;
}

detail::ResumeIdentity Run::identity() const {
  detail::ResumeIdentity id;
  id.dir = o_.dir;
  id.sequence = train_.sequence.name;
  id.train_frames = split_.train.size();
  id.first_frame = split_.train.empty() ? 0 : frame_index(train_, split_.train.front());
  id.last_frame = split_.train.empty() ? 0 : frame_index(train_, split_.train.back());
  id.classes = label::kClassCount;
  return id;
}

void Run::collect_eval_rows() {
  if (!eval_.has_labels || split_.eval.empty()) return;
  pipeline::PipelineConfig c = config_;
  c.forest.num_trees = 1;  // never learns: only its clusters and descriptors are used
  OwnedPipeline eval(c);
  eval.p.set_learning_enabled(false);
  for (const std::size_t i : split_.eval) {
    LoadedFrame lf;
    std::string error;
    if (!load_frame(eval_, i, lf, error)) {
      std::fprintf(stderr, "warning: %s (held-out frame skipped)\n", error.c_str());
      continue;
    }
    // Held-out frames are only described: consecutive times keep single frames (an object
    // benchmark directory) from looking like time gaps to the tracker.
    lf.frame.timestamp_s = static_cast<double>(s_.eval_frames + 1) * kitti::kFramePeriodS;
    eval.p.step(lf.frame);
    if ((eval.p.flags() & pipeline::kFrameRefused) != 0U) continue;
    collect_labelled_rows(eval.p, truth_of_step(eval.p, lf.source.frame), eval_rows_);
    ++s_.eval_frames;
  }
  s_.eval_rows = eval_rows_.size();
}

void Run::count(Status status, std::uint32_t flags) {
  ++s_.status_counts[std::string("status_") + to_string(status)];
  for (std::size_t bit = 0; bit < pipeline::kFrameFlagCount; ++bit) {
    if ((flags >> bit) & 1U) ++s_.status_counts[std::string("flag_") + pipeline::frame_flag_name(bit)];
  }
}

void Run::score_prequential(const std::vector<kitti::ClusterTruth>& truths) {
  const auto clusters = pipeline_->p.clusters();
  for (std::size_t c = 0; c < truths.size() && c < clusters.size(); ++c) {
    std::uint32_t truth = 0;
    if (!truth_class(truths[c], truth) || truth == report::kUnlabelled) continue;
    if (clusters[c].predicted_class < 0) continue;  // nothing learned yet
    s_.prequential.add(truth, static_cast<std::uint32_t>(clusters[c].predicted_class));
    window_.scores.add(truth, static_cast<std::uint32_t>(clusters[c].predicted_class));
  }
}

void Run::close_window(bool force) {
  const std::uint64_t done = frames_done_;
  if (done == window_.first_frame || (!force && done - window_.first_frame < o_.prequential_window)) return;
  const orf::Forest& forest = pipeline_->p.forest();
  window_.end_frame = done;
  window_.samples_learned = forest.stats().samples_learned;
  window_.nodes = 0;
  for (std::size_t t = 0; t < forest.config().num_trees; ++t) window_.nodes += forest.tree_info(t).node_count;
  window_.trees_replaced = forest.stats().trees_replaced;
  window_.splits_refused = forest.stats().splits_refused;
  window_.samples_lost = forest.stats().samples_lost() + pipeline_->p.counters().samples_lost;
  window_.peak_rss_kb = static_cast<std::uint64_t>(std::max(0L, posix::peak_rss_kb()));
  s_.prequential_windows.push_back(window_);
  window_ = PrequentialWindow{};
  window_.first_frame = done;
}

/// The gt_balanced_teacher sees the frame (replayed frames rebuild its balance and pending
/// state without learning, as the pipeline's do); the training truths count for the majority.
void Run::teach(const std::vector<kitti::ClusterTruth>& truths, bool replaying) {
  teacher_->observe(pipeline_->p, truths, !replaying);
  const auto clusters = pipeline_->p.clusters();
  for (std::size_t c = 0; c < truths.size() && c < clusters.size(); ++c) {  // the rows collect_labelled_rows keeps
    std::uint32_t cls = 0;
    if (truth_class(truths[c], cls) && cls != report::kUnlabelled && clusters[c].descriptor_status == Status::ok) {
      ++s_.train_truth[cls];
    }
  }
}

bool Run::open_streams(std::string& error) {
  if (!o_.resume) return samples_.start(out_, "samples.libsvm", error) && tracks_.start(out_, "tracks.txt", error);
  return samples_.resume(out_, "samples.libsvm", samples_mark_, error) &&
         tracks_.resume(out_, "tracks.txt", tracks_mark_, error);
}

void Run::stream(detail::TextStream& to, const std::string& text) {
  std::string error;
  if (!to.append(text, error) && stream_error_.empty()) stream_error_ = error;
}

void Run::append_samples() {
  const label::SampleBatch& kept = pipeline_->p.samples();
  char buffer[48];
  std::string& text = frame_text_;
  text.clear();
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const label::SampleInfo& info = kept.info(i);
    text += std::to_string(info.label);
    const Span<const float> f = kept.features(i);
    for (std::size_t k = 0; k < f.size(); ++k) {
      std::snprintf(buffer, sizeof(buffer), " %zu:%.9g", k + 1, static_cast<double>(f[k]));
      text += buffer;
    }
    std::uint32_t truth = 0;
    const bool known = scorer_.truth(info.frame, info.cluster, truth);
    std::snprintf(buffer, sizeof(buffer), " # frame %u cluster %u track %u", info.frame, info.cluster, info.track_id);
    text += buffer;
    text += !known                         ? " truth unknown\n"
            : truth == report::kUnlabelled ? " truth none\n"
                                           : " truth " + std::to_string(truth) + "\n";
  }
  stream(samples_, text);
}

/// KITTI tracking results: the output tracks associated this frame, with their cluster's box.
void Run::append_tracks(const kitti::Frame& f) {
  const pipeline::Pipeline& p = pipeline_->p;
  std::string& text = frame_text_;
  text.clear();
  for (const pipeline::TrackOutput& t : p.tracks()) {
    if (t.cluster < 0) continue;
    const std::int32_t cls = t.accepted_class >= 0 ? t.accepted_class : t.predicted_class;
    if (cls < 0) continue;  // neither the camera nor the learned classifier knows it yet
    const char* type = kitti::kitti_type_name(cls);
    const float score = t.accepted_class >= 0 ? t.probability : t.confidence;
    text += kitti::format_tracking_result(f.index, static_cast<int>(t.track.id), type,
                                          p.clusters()[static_cast<std::size_t>(t.cluster)].cluster.box, score,
                                          *f.calibration);
  }
  stream(tracks_, text);
}

/// The frame's predictions as KITTI object results (an empty file when there are none: the
/// devkit wants one file per frame).  A write failure is a warning: the run goes on.
void Run::export_objects(const kitti::Frame& f) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06d.txt", f.index);
  std::string error;
  if (!write_text(join(join(out_, detail::kObjectExportDir), name), detail::object_results(pipeline_->p, *f.calibration),
                  error)) {
    std::fprintf(stderr, "warning: %s\n", error.c_str());
  }
}

void Run::update_trails() {
  std::map<std::uint32_t, std::deque<Vec2f>> alive;
  for (const pipeline::TrackOutput& t : pipeline_->p.tracks()) {
    std::deque<Vec2f>& trail = trails_[t.track.id];
    trail.push_back(t.track.position);
    if (trail.size() > kTrailLength) trail.pop_front();
    alive[t.track.id] = trail;
  }
  trails_.swap(alive);
}

void Run::draw(const LoadedFrame& lf, std::string& error) {
  const kitti::Frame& f = lf.source.frame;
  const pipeline::Pipeline& p = pipeline_->p;
  report::BevFrame bev;
  bev.points = lf.frame.points;
  for (const pipeline::ClusterOutput& c : p.clusters()) {
    report::BevBox box;
    box.box = c.cluster.box;
    if (c.predicted_class >= 0) box.predicted_class = static_cast<std::uint32_t>(c.predicted_class);
    if (c.annotation.class_id >= 0) box.pseudo_label = static_cast<std::uint32_t>(c.annotation.class_id);
    bev.boxes.push_back(box);
  }
  const RigidTransform world_to_sensor =
      lf.frame.sensor_to_world == nullptr ? RigidTransform{} : lf.frame.sensor_to_world->inverse();
  for (const pipeline::TrackOutput& t : p.tracks()) {
    report::BevTrack track;
    track.id = t.track.id;
    const std::int32_t cls = t.accepted_class >= 0 ? t.accepted_class : t.predicted_class;
    if (cls >= 0) track.class_id = static_cast<std::uint32_t>(cls);
    for (const Vec2f& w : trails_[t.track.id]) {
      track.trail_m.push_back(world_to_sensor.apply(Vec3f(w.x(), w.y(), 0.0F)).head<2>());
    }
    bev.tracks.push_back(track);
  }
  bev.draw_fov = kitti::camera_fov_yaw(lf.camera, bev.fov_left_yaw_rad, bev.fov_right_yaw_rad);
  bev.truth = detail::truth_boxes(f);
  bev.caption = train_.sequence.name + " frame " + std::to_string(f.index) + "  " + pipeline::to_string(o_.wiring);
  report::BevImage image;
  if (image.init(report::BevConfig{}) != Status::ok) return;
  report::render(bev, image);
  char name[32];
  std::snprintf(name, sizeof(name), "bev_%06d.png", f.index);
  if (image.write_png(join(out_, name), error)) s_.pictures.push_back(name);
  std::snprintf(name, sizeof(name), "%06d.pcd", f.index);
  std::string pcd_error;
  if (!write_text(join(join(out_, detail::kCloudExportDir), name), report::pcd_ascii(detail::cluster_points(p)),
                  pcd_error)) {
    error += (error.empty() ? "" : "; ") + pcd_error;
  }
}

CurvePoint Run::curve_point() const {
  CurvePoint c;
  c.frames = frames_done_;
  c.samples = pipeline_->p.forest().stats().samples_learned;
  c.teacher_samples = teacher_->forest().stats().samples_learned;
  const report::ConfusionMatrix learned = score_forest(pipeline_->p.forest(), eval_rows_);
  const report::ConfusionMatrix teacher = score_forest(teacher_->forest(), eval_rows_);
  c.accuracy = report::accuracy(learned);
  c.macro_f1 = report::macro_f1_present(learned);
  c.teacher_accuracy = report::accuracy(teacher);
  c.teacher_macro_f1 = report::macro_f1_present(teacher);
  if (s_.prequential.total() > 0) {
    c.prequential_accuracy = report::accuracy(s_.prequential);
    c.prequential_macro_f1 = report::macro_f1_present(s_.prequential);
  }
  return c;
}

bool Run::save(bool finished, bool last, std::string& error) {
  const pipeline::Pipeline& p = pipeline_->p;
  const auto model = serialize(p.compact_model_bytes(),
                               [&](ByteSpan out, std::size_t& n) { return p.write_compact_model(out, n); });
  const auto checkpoint =
      serialize(p.checkpoint_bytes(), [&](ByteSpan out, std::size_t& n) { return p.write_checkpoint(out, n); });
  const orf::Forest& t = teacher_->forest();
  const auto teacher =
      serialize(t.checkpoint_bytes(), [&](ByteSpan out, std::size_t& n) { return t.write_checkpoint(out, n); });
  if (model.empty() || checkpoint.empty() || teacher.empty()) {
    error = "serialising the forest failed";
    return false;
  }
  detail::ResumeState state;
  report::Json& progress = state.progress;
  progress = report::Json::object();
  progress.set("version", detail::kResumeFormat);
  progress.set("dataset", detail::identity_json(identity()));
  progress.set("args", report::Json::array_of(o_.args));
  progress.set("frames_done", static_cast<std::uint64_t>(frames_done_));
  progress.set("finished", finished);
  progress.set("commit_to", o_.commit_to);
  progress.set("prequential", [&] {
    report::Json rows = report::Json::array();
    for (const auto& row : s_.prequential.rows()) rows.push(report::Json::array_of(row));
    return rows;
  }());
  report::Json curve = report::Json::array();
  for (const CurvePoint& c : s_.curve) {
    report::Json point = report::Json::object();
    point.set("frames", c.frames).set("samples", c.samples).set("teacher_samples", c.teacher_samples);
    point.set("accuracy", c.accuracy).set("macro_f1", c.macro_f1);
    point.set("teacher_accuracy", c.teacher_accuracy).set("teacher_macro_f1", c.teacher_macro_f1);
    point.set("prequential_accuracy", c.prequential_accuracy).set("prequential_macro_f1", c.prequential_macro_f1);
    curve.push(point);
  }
  progress.set("curve", curve);
  report::Json windows = report::Json::array();
  for (const PrequentialWindow& w : s_.prequential_windows) windows.push(detail::window_json(w));
  progress.set("prequential_windows", windows);
  progress.set("open_window", detail::window_json(window_));
  // The streamed outputs are made durable (and, when the run stops, published under their
  // names) before the state that records their marks: a kill in between leaves more bytes
  // than recorded, which a resume cuts.
  if (!stream_error_.empty()) {
    error = stream_error_;
    return false;
  }
  if (!samples_.sync(error) || !tracks_.sync(error)) return false;
  report::Json streams = report::Json::object();
  streams.set("samples.libsvm", detail::stream_mark_json(samples_.mark()));
  streams.set("tracks.txt", detail::stream_mark_json(tracks_.mark()));
  progress.set("streams", streams);
  if (last && (!samples_.publish(error) || !tracks_.publish(error))) return false;
  if (last && main_ &&
      !posix::copy_file_atomic(tracks_.final_path(),
                               join(join(out_, detail::kTrackingExportDir), train_.sequence.name + ".txt"), error)) {
    return false;
  }
  // resume.state holds the progress and both checkpoints in one atomic file, so a kill at
  // any moment leaves a consistent state to resume from; the separate files are for users.
  state.checkpoint = checkpoint;
  state.teacher = teacher;
  const std::vector<std::uint8_t> resume = detail::encode_resume_state(state);
  return write_bytes(join(out_, "checkpoint.otl"), checkpoint, error) &&
         write_bytes(join(out_, "teacher.otl"), teacher, error) && write_bytes(join(out_, "model.otl"), model, error) &&
         write_bytes(join(out_, kResumeFile), resume, error);
}

void Run::process(LoadedFrame& lf, bool replaying) {
  pipeline::Pipeline& p = pipeline_->p;
  const kitti::Frame& f = lf.source.frame;
  p.set_learning_enabled(!replaying);
  const Status status = p.step(lf.frame);
  count(status, p.flags());
  if ((p.flags() & pipeline::kFrameRefused) != 0U) {
    std::fprintf(stderr, "warning: %s: frame refused (%s)\n", f.cloud_path.c_str(), to_string(status));
    return;
  }
  for (std::size_t st = 0; st < pipeline::StageTimes::kCount; ++st) s_.stage_times[st].add(p.times().us[st]);
  const label::AnnotatorStats& a = p.annotator_stats();
  s_.status_counts["detections_used"] += a.detections_used;
  s_.status_counts["detections_below_score"] += a.detections_below_score;
  s_.status_counts["detections_malformed"] += a.detections_malformed;
  const std::vector<kitti::ClusterTruth> truths = truth_of_step(p, f);
  scorer_.add_frame(lf.frame.index, truths);
  scorer_.add_samples(p.emitted_samples());
  if (!replaying) score_prequential(truths);
  teach(truths, replaying);
  if (!replaying) {  // a resumed run restored both texts up to the checkpoint
    append_samples();
    append_tracks(f);
    if (main_) export_objects(f);
  }
  settle_scores(lf.frame.index);
  update_trails();
}

/// After frame `frame` (its samples scored and written): no later step can emit a sample of
/// an earlier frame than the discriminator's oldest pending one, nor of this frame once the
/// next has begun (training frames are in increasing order), so the scorer forgets the rest.
void Run::settle_scores(std::uint32_t frame) {
  std::uint32_t open_from = frame + 1;
  std::uint32_t oldest_pending = 0;
  if (pipeline_->p.oldest_pending_frame(oldest_pending)) open_from = std::min(open_from, oldest_pending);
  scorer_.settle_before(open_from);
}

/// A frame number between the previous training frame and this one has no cloud file (the
/// sequence walker lists the files that exist): warn and count it like an unreadable one.
void Run::skip_missing_before(std::size_t position) {
  if (position == 0) return;
  const int index = frame_index(train_, split_.train[position]);
  const int previous = frame_index(train_, split_.train[position - 1]);
  if (index <= previous + 1) return;  // also every synthetic drive: its frames are 0, 1, 2 ...
  const kitti::Frame& f = train_.sequence.frames[split_.train[position]];
  const std::string dir = std::filesystem::path(f.cloud_path).parent_path().string();
  for (int missing = previous + 1; missing < index; ++missing) {
    std::fprintf(stderr, "warning: %s: no cloud file for frame %d (frame skipped)\n", dir.c_str(), missing);
    ++s_.frames_skipped;
    ++s_.status_counts["frames_skipped"];
    ++s_.status_counts["frames_missing"];
  }
}

void Run::finish() {
  const pipeline::Pipeline& p = pipeline_->p;
  s_.frames = frames_done_;
  for (std::size_t k = 0; k < label::kClassCount; ++k) {
    s_.samples_learned[k] = p.selector().learned(static_cast<std::int32_t>(k));
  }
  const orf::ForestStats& forest = p.forest().stats();
  s_.trees_replaced = forest.trees_replaced;
  s_.splits_refused = forest.splits_refused;
  s_.forest_samples_lost = forest.samples_lost();
  s_.pipeline_samples_lost = p.counters().samples_lost;
  s_.required_bytes = pipeline::Pipeline::required_bytes(config_);
  s_.teacher_samples = teacher_->forest().stats().samples_learned;
  for (std::size_t k = 0; k < label::kClassCount; ++k) {
    s_.teacher_offered[k] = teacher_->offered()[k];
    s_.teacher_samples_learned[k] = teacher_->kept(k);
  }
  const label::DiscriminatorStats& d = p.discriminator_stats();
  s_.status_counts["tracks_accepted"] = d.tracks_accepted;
  s_.status_counts["track_label_changes"] = d.label_changes;
  s_.status_counts["pending_dropped"] = d.pending_dropped;
  s_.status_counts["pending_discarded"] = d.pending_discarded;
  s_.status_counts["discriminator_table_full"] = d.track_table_full;
  s_.pseudo_labels = scorer_.quality();
  if (scorer_.late_samples() > 0) s_.status_counts["pseudo_label_samples_late"] = scorer_.late_samples();
  s_.learned = score_forest(p.forest(), eval_rows_);
  s_.teacher = score_forest(teacher_->forest(), eval_rows_);
  const auto most = std::max_element(s_.train_truth.begin(), s_.train_truth.end());
  if (*most > 0) {
    s_.majority_class = static_cast<std::int32_t>(most - s_.train_truth.begin());
    for (const LabelledRow& row : eval_rows_) s_.majority.add(row.class_id, static_cast<std::uint32_t>(s_.majority_class));
  }
}

int Run::execute(RunSummary& summary) {
  std::string error;
  if (!prepare(error)) {
    std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return kExitFailure;
  }
  collect_eval_rows();
  const std::size_t n = split_.train.size();
  s_.train_frames = n;
  const std::size_t curve_every = std::max<std::size_t>(1, n / 10);
  report::ProgressReporter progress = report::ProgressReporter::for_stderr(main_ ? 10 : 0);
  for (std::size_t k = 0; k < n; ++k) {
    if (g_interrupted != 0) {
      s_.interrupted = true;
      break;
    }
    skip_missing_before(k);
    LoadedFrame lf;
    if (!load_frame(train_, split_.train[k], lf, error)) {
      std::fprintf(stderr, "warning: %s (frame skipped)\n", error.c_str());
      ++s_.frames_skipped;
      ++s_.status_counts["frames_skipped"];
      ++frames_done_;
      s_.last_frame = frame_index(train_, split_.train[k]);
      continue;
    }
    const bool replaying = k < resume_frames_;
    process(lf, replaying);
    if (!stream_error_.empty()) {  // a full disk is said at the frame it happens, not after the last
      std::fprintf(stderr, "otl replay: %s\n", stream_error_.c_str());
      return kExitFailure;
    }
    ++frames_done_;
    s_.last_frame = frame_index(train_, split_.train[k]);
    if (!replaying) {
      close_window(false);
      if (std::find(picture_positions_.begin(), picture_positions_.end(), k) != picture_positions_.end()) {
        error.clear();
        draw(lf, error);
        if (!error.empty()) std::fprintf(stderr, "warning: %s\n", error.c_str());
      }
      if (!eval_rows_.empty() && (frames_done_ % curve_every == 0 || frames_done_ == n)) s_.curve.push_back(curve_point());
      if (o_.checkpoint_every > 0 && frames_done_ % o_.checkpoint_every == 0 && !save(false, false, error)) {
        std::fprintf(stderr, "otl replay: %s\n", error.c_str());
        return kExitFailure;
      }
    }
    if (o_.crash_after_frames != 0 && frames_done_ == o_.crash_after_frames) {
      std::fflush(nullptr);
      ::_exit(kExitKilled);
    }
    if (main_ && !o_.quiet) {
      progress.update(report::ProgressState{frames_done_, n, pipeline_->p.forest().stats().samples_learned,
                                            pipeline_->p.tracks().size()},
                      posix::monotonic_time_us());
    }
  }
  if (main_ && !o_.quiet) progress.finish(posix::monotonic_time_us());
  if (!eval_rows_.empty() && (s_.curve.empty() || s_.curve.back().frames != frames_done_)) {
    s_.curve.push_back(curve_point());
  }
  close_window(true);
  finish();
  if (!save(!s_.interrupted, true, error)) {
    std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return kExitFailure;
  }
  summary = std::move(s_);
  return summary.interrupted ? kExitInterrupted : kExitOk;
}

report::Json source_json(const ReplayOptions& o, const Source& train, const Split& split) {
  report::Json j = report::Json::object();
  j.set("otl_version", otl::kVersion).set("otl_commit", otl::host::kBuildCommit);
  j.set("dir", o.dir).set("kind", kitti::to_string(train.sequence.kind)).set("sequence", train.sequence.name);
  if (train.synthetic != nullptr) {  // the drive's identity: what `otl synth` would be given
    const synth::SynthConfig& c = o.synth_config;
    j.set("synth", report::Json::object()
                       .set("seed", c.seed)
                       .set("frames", static_cast<std::uint64_t>(c.frames))
                       .set("cars", static_cast<std::uint64_t>(c.scene.cars))
                       .set("pedestrians", static_cast<std::uint64_t>(c.scene.pedestrians))
                       .set("cyclists", static_cast<std::uint64_t>(c.scene.cyclists))
                       .set("parked_cars", static_cast<std::uint64_t>(c.scene.parked_cars))
                       .set("object_scale", c.scene.object_scale)
                       .set("object_height_scale", c.scene.object_height_scale)
                       .set("intensity_scale", c.sensor.intensity_scale)
                       .set("detector", synth::to_string(c.detector.mode)));
  }
  j.set("detector", train.detector);
  report::Json files = report::Json::array();
  for (const DetectionFileUse& f : train.detection_files) {
    report::Json file = report::Json::object();
    file.set("path", f.path).set("format", kitti::to_string(f.format));
    file.set("class", f.has_class ? kitti::to_string(f.cls) : "from the file");
    file.set("used", static_cast<std::uint64_t>(f.used)).set("other_class", static_cast<std::uint64_t>(f.other_class));
    file.set("no_frame", static_cast<std::uint64_t>(f.no_frame));
    files.push(file);
  }
  j.set("detections", files);
  j.set("train_frames", static_cast<std::uint64_t>(split.train.size()));
  j.set("eval_frames", static_cast<std::uint64_t>(split.eval.size()));
  char held_out[96];
  if (o.has_eval_frames) {
    std::snprintf(held_out, sizeof(held_out), "frames %d <= n < %d of the sequence", o.eval_first_frame,
                  o.eval_end_frame);
  } else {
    std::snprintf(held_out, sizeof(held_out), "the last %g %% of the frames", o.eval_split * 100.0);
  }
  j.set("eval", o.eval_dir.empty() ? std::string(held_out) : o.eval_dir);
  j.set("ground_truth", train.has_labels).set("ego_poses", !train.poses.empty() || train.synthetic != nullptr);
  j.set("seed", o.seed).set("wiring", pipeline::to_string(o.wiring));
  return j;
}

/// Re-reads the options a resumed run was started with.
/// Re-reads the options a resumed run was started with (the state is checked in full,
/// against the reopened dataset, by Run::restore()).  finished: the state is of a run that
/// completed (nothing to resume).
bool resume_options(const ReplayOptions& given, ReplayOptions& out, bool& finished, std::string& error) {
  // A --force run that died before it replaced OUT left its state in OUT.partial.
  const std::string partial = given.out + ".partial";
  std::error_code ec;
  const std::string dir = std::filesystem::exists(join(partial, kResumeFile), ec) ? partial : given.out;
  std::vector<std::uint8_t> bytes;
  const std::string path = join(dir, kResumeFile);
  if (!posix::read_file(path, bytes, error)) return false;
  detail::ResumeState state;
  if (!detail::decode_resume_state(bytes, state, error)) {
    error = path + ": " + error;
    return false;
  }
  const report::Json* args = state.progress.find("args");
  const report::Json* commit_to = state.progress.find("commit_to");
  const report::Json* done = state.progress.find("finished");
  if (args == nullptr || !args->is_array() || commit_to == nullptr || !commit_to->is_string() || done == nullptr) {
    error = path + ": damaged progress (no saved arguments)";
    return false;
  }
  std::vector<std::string> saved;
  for (std::size_t i = 0; i < args->size(); ++i) {
    if (!args->at(i).is_string()) {
      error = path + ": damaged progress (an argument is not a string)";
      return false;
    }
    saved.push_back(args->at(i).as_string());
  }
  ReplayOptions saved_options;  // fresh: `otl replay DIR --resume OUT` gives DIR a second time
  if (!parse_replay_options(saved, saved_options, error)) {
    error = path + ": saved arguments: " + error;
    return false;
  }
  std::error_code same_ec;
  if (!given.dir.empty() && given.dir != saved_options.dir &&
      !std::filesystem::equivalent(given.dir, saved_options.dir, same_ec)) {
    error = given.out + " is a run of '" + saved_options.dir + "', not of '" + given.dir + "' (otl replay --resume " +
            given.out + " continues it)";
    return false;
  }
  out = saved_options;
  out.quiet = given.quiet;
  out.out = dir;
  out.commit_to = commit_to->as_string();
  out.resume = true;
  out.crash_after_frames = given.crash_after_frames;
  finished = done->as_bool();
  return true;
}

bool has_entries(const std::string& dir) {
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) && !std::filesystem::is_empty(dir, ec);
}

/// Where a new run writes: OUT itself when it is new or empty; over a previous run (only
/// with --force) OUT.partial, moved over OUT once everything is written, so a run that
/// fails half-way leaves the previous one whole.  Then a probe write, so a directory that
/// cannot be written is an error before the first frame rather than after the last.
int prepare_output(ReplayOptions& o, std::string& error) {
  if (!o.resume && has_entries(o.out)) {
    if (!o.force) {
      std::fprintf(stderr,
                   "otl replay: %s holds a previous run; give --force to replace it (it is replaced only once the "
                   "new run has finished) or another --out\n",
                   o.out.c_str());
      return 2;
    }
    o.commit_to = o.out;
    o.out += ".partial";
    std::error_code ec;
    std::filesystem::remove_all(o.out, ec);
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out, ec);
  const std::string probe = join(o.out, ".otl-write-probe");
  if (ec || !write_text(probe, "probe\n", error)) {
    error = o.out + ": cannot write the run there (" + (ec ? ec.message() : error) + ")";
    return kExitFailure;
  }
  std::filesystem::remove(probe, ec);
  return kExitOk;
}

/// Moves a finished --force run from OUT.partial over the previous run in OUT (run_directory.hpp).
bool commit_output(const ReplayOptions& o, std::string& error) {
  if (o.commit_to.empty()) return true;
  if (commit_run(o.out, o.commit_to, 0, error)) return true;
  error = o.out + ": cannot move the finished run over " + o.commit_to + " (" + error + ")";
  return false;
}

}  // namespace

pipeline::PipelineConfig replay_pipeline_config(const ReplayOptions& o) {
  pipeline::PipelineConfig c = replay_pipeline_config(o.wiring, o.seed, o.ecu_config);
  if (!o.tree_replacement) c.forest.replacement_interval_samples = 0;
  return c;
}

pipeline::PipelineConfig replay_pipeline_config(pipeline::Wiring wiring, std::uint64_t seed, bool ecu) {
  pipeline::PipelineConfig c = ecu ? pipeline::PipelineConfig::ecu() : pipeline::PipelineConfig::paper();
  c.wiring = wiring;
  c.forest.seed = seed;
  c.selection.seed = seed + 1U;
  c.preprocess.ground_seed = seed + 2U;
  return c;
}

namespace {

/// "the frames present are A..Z (--frames A:Z+1)": what a wrong frame range could have said.
std::string frames_present(const Source& source) {
  const std::size_t n = frame_count(source);
  if (n == 0) return "the drive has no frames";
  const int first = frame_index(source, 0), last = frame_index(source, n - 1);
  return "the frames present are " + std::to_string(first) + ".." + std::to_string(last) + " (A:B means A <= n < B: " +
         std::to_string(first) + ":" + std::to_string(last + 1) + " is all)";
}

/// Which frames teach and which are held out: another drive (--eval), a time block of this
/// one (--eval-frames A:B: the frames A <= n < B, whatever --frames says), or the last
/// eval_split of the training frames.
bool make_split(const ReplayOptions& o, const Source& train, Source& eval_source, const Source*& eval, Split& split,
                std::string& error) {
  eval = &train;
  split.train = frames_in_range(train, o);
  if (!o.eval_dir.empty()) {
    SourceOptions held_out = o.source;  // its clusters are only described: no detections needed
    held_out.layout = "auto";
    held_out.detections.clear();
    held_out.detector.clear();
    auto opened = open_source(o.eval_dir, held_out);
    if (!opened) {
      error = opened.error().message;
      return false;
    }
    eval_source = opened.take();
    eval = &eval_source;
    for (std::size_t i = 0; i < frame_count(eval_source); ++i) split.eval.push_back(i);
  } else if (o.has_eval_frames) {
    const auto held = [&](std::size_t i) {
      const int index = frame_index(train, i);
      return index >= o.eval_first_frame && index < o.eval_end_frame;
    };
    for (std::size_t i = 0; i < frame_count(train); ++i) {
      if (held(i)) split.eval.push_back(i);
    }
    split.train.erase(std::remove_if(split.train.begin(), split.train.end(), held), split.train.end());
    if (split.eval.empty()) {
      error = o.dir + ": --eval-frames " + std::to_string(o.eval_first_frame) + ":" + std::to_string(o.eval_end_frame) +
              " holds no frame; " + frames_present(train);
      return false;
    }
  } else if (train.has_labels) {
    const auto held = static_cast<std::size_t>(std::floor(static_cast<double>(split.train.size()) * o.eval_split + 0.5));
    split.eval.assign(split.train.end() - static_cast<std::ptrdiff_t>(held), split.train.end());
    split.train.resize(split.train.size() - held);
  }
  if (split.train.empty()) {
    error = o.dir + ": no frames to learn from (--frames " + std::to_string(o.first_frame) + ":" +
            std::to_string(o.end_frame) + ")" +
            (split.eval.empty() ? std::string() : "; " + std::to_string(split.eval.size()) + " frames are held out") +
            "; " + frames_present(train);
    return false;
  }
  return true;
}

/// The perfect_camera comparator: the same replay with the ground-truth 2D boxes as the
/// camera's detections, into OUT/comparators/perfect_camera.  The opened drive is copied, not
/// opened again: each frame's detections become its ground-truth boxes as it is loaded.
int run_perfect_camera(const ReplayOptions& o, const Source& train, const Source& eval, const Split& split,
                       PerfectCamera& out) {
  Source gt = train;
  gt.ground_truth_teacher = true;
  gt.detector = "ground_truth";
  gt.detection_files.clear();
  gt.warnings.clear();
  ReplayOptions variant = o;
  variant.resume = false;
  variant.crash_after_frames = 0;
  variant.checkpoint_every = 0;
  const int code =
      Run(variant, gt, eval, split, join(join(o.out, "comparators"), "perfect_camera"), false).execute(out.run);
  out.ran = code == kExitOk;
  return code;
}

std::uint64_t total(const std::array<std::uint64_t, label::kClassCount>& counts) {
  std::uint64_t n = 0;
  for (const std::uint64_t c : counts) n += c;
  return n;
}

/// What a user must be told about a run that taught or learned nothing.
std::vector<std::string> run_warnings(const Source& train, const RunSummary& main) {
  std::vector<std::string> out;
  const auto used = main.status_counts.find("detections_used");
  if (train.detection_files.empty() && train.detector != "ground_truth") {
    out.push_back("no detections file was found or given: the camera taught nothing (see --detections, --detector)");
  } else if (used == main.status_counts.end() || used->second == 0) {
    out.push_back("no camera detection was used (all below the score threshold, of other classes, or for other "
                  "frames): the camera taught nothing");
  }
  const auto late = main.status_counts.find("pseudo_label_samples_late");
  if (late != main.status_counts.end()) {
    out.push_back(std::to_string(late->second) + " samples named a frame the pseudo-label scorer had settled: they " +
                  "are missing from pseudo_labels and their samples.libsvm truth says unknown (a bug)");
  }
  if (total(main.samples_learned) == 0) {
    const auto accepted = main.status_counts.find("tracks_accepted");
    out.push_back("nothing was learned (" + std::to_string(used == main.status_counts.end() ? 0 : used->second) +
                  " detections used, " +
                  std::to_string(accepted == main.status_counts.end() ? 0 : accepted->second) +
                  " tracks accepted): the forest is untrained");
  }
  return out;
}

/// A class the held-out set holds but the camera never taught scores F1 0 whatever the rest
/// of the method does: say so, with the teacher's name.
std::vector<std::string> run_notes(const Source& train, const RunSummary& main) {
  std::vector<std::string> out;
  if (total(main.samples_learned) == 0) return out;  // the warnings say it already
  for (std::uint32_t k = 0; k < label::kClassCount; ++k) {
    const std::uint64_t held = main.learned.truth_count(k);
    if (held == 0 || main.samples_learned[k] > 0) continue;
    out.push_back(std::string("no ") + label::class_name(static_cast<std::int32_t>(k)) + " sample was learned (teacher: " +
                  train.detector + "), yet " + std::to_string(held) + " held-out clusters are " +
                  label::class_name(static_cast<std::int32_t>(k)) + ": its F1 is 0 by construction");
  }
  return out;
}

std::string f3(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3f", v);
  return b;
}

}  // namespace

int run_replay(const ReplayOptions& given) {
  ReplayOptions o = given;
  std::string error;
  bool finished = false;
  // A --force run killed while it moved itself over OUT: resolved before OUT is read or written.
  Recovery recovery;
  if (!recover_run(given.out, recovery, error)) {
    std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return kExitFailure;
  }
  if (!recovery.said.empty()) std::fprintf(stderr, "otl replay: %s\n", recovery.said.c_str());
  if (given.resume && !resume_options(given, o, finished, error)) {
    std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return kExitFailure;
  }
  if (finished) {
    std::printf("otl replay: %s: the run has finished; nothing to resume (report %s)\n", o.out.c_str(),
                join(o.out, "index.html").c_str());
    return kExitOk;
  }
  auto train = o.synth ? open_synthetic_source(o.synth_config, o.source) : open_source(o.dir, o.source);
  if (!train) {
    std::fprintf(stderr, "%s\n", train.error().message.c_str());
    return kExitFailure;
  }
  detail::ReportInputs extra;
  extra.detections = describe_detection_files(train.value());
  std::fputs(extra.detections.c_str(), stderr);
  for (const std::string& w : train.value().warnings) std::fprintf(stderr, "warning: %s\n", w.c_str());
  Split split;
  Source eval_source;
  const Source* eval = nullptr;
  if (!make_split(o, train.value(), eval_source, eval, split, error)) {
    std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return kExitFailure;
  }
  const int ready = prepare_output(o, error);
  if (ready != kExitOk) {
    if (!error.empty()) std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return ready;
  }
  g_interrupted = 0;
  std::signal(SIGINT, on_interrupt);
  RunSummary main;
  int code = Run(o, train.value(), *eval, split, o.out, true).execute(main);
  if (code != kExitOk && code != kExitInterrupted) return code;
  if (o.comparators && code == kExitOk && train.value().has_labels) {
    const int c = run_perfect_camera(o, train.value(), *eval, split, extra.perfect_camera);
    if (c != kExitOk) return c;
  }
  if (o.ablation && code == kExitOk) {
    for (const pipeline::Wiring w :
         {pipeline::Wiring::full, pipeline::Wiring::no_tracker, pipeline::Wiring::volumetric_only}) {
      if (w == o.wiring) {
        extra.ablation.push_back(main);
        continue;
      }
      ReplayOptions variant = o;
      variant.wiring = w;
      variant.resume = false;
      variant.crash_after_frames = 0;
      variant.checkpoint_every = 0;
      RunSummary s;
      const int c = Run(variant, train.value(), *eval, split, join(join(o.out, "ablation"), pipeline::to_string(w)),
                        false)
                        .execute(s);
      if (c != kExitOk) return c;
      extra.ablation.push_back(std::move(s));
    }
  }
  extra.warnings = train.value().warnings;
  const std::vector<std::string> after = run_warnings(train.value(), main);
  extra.warnings.insert(extra.warnings.end(), after.begin(), after.end());
  for (const std::string& w : after) std::fprintf(stderr, "warning: %s\n", w.c_str());
  extra.notes = run_notes(train.value(), main);
  for (const std::string& n : extra.notes) std::fprintf(stderr, "note: %s\n", n.c_str());
  const std::string title = "otl replay: " + train.value().sequence.name + " (" + pipeline::to_string(o.wiring) + ")";
  if (!detail::write_report(o.out, title, source_json(o, train.value(), split), main, extra, posix::peak_rss_kb(),
                            error)) {
    std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return kExitFailure;
  }
  if (main.interrupted) {
    std::printf("otl replay: interrupted after %llu frames, everything saved; continue with: otl replay --resume %s\n",
                static_cast<unsigned long long>(main.frames), o.out.c_str());
  } else if (!commit_output(o, error)) {
    std::fprintf(stderr, "otl replay: %s\n", error.c_str());
    return kExitFailure;
  }
  const std::string report_dir = main.interrupted || o.commit_to.empty() ? o.out : o.commit_to;
  std::string scores;
  if (main.eval_rows > 0) {
    const std::string absent = report::absent_classes(main.learned);
    scores = "; held-out macro-F1 (" + std::to_string(main.eval_rows) + " clusters" +
             (absent.empty() ? std::string() : ", no " + absent) + "): learned " +
             f3(report::macro_f1_present(main.learned)) + ", gt_balanced_teacher " +
             f3(report::macro_f1_present(main.teacher)) + ", majority " + f3(report::macro_f1_present(main.majority));
  }
  std::printf("otl replay: %llu frames, %llu samples learned%s; report %s\n",
              static_cast<unsigned long long>(main.frames), static_cast<unsigned long long>(total(main.samples_learned)),
              scores.c_str(), join(report_dir, "index.html").c_str());
  if (o.strict && !extra.warnings.empty() && code == kExitOk) {
    std::fprintf(stderr, "otl replay: --strict: %zu warning(s), exiting with 1\n", extra.warnings.size());
    return kExitFailure;
  }
  return code;
}

}  // namespace otl::replay
