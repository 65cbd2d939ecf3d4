// Oracle for the C API: the same frames through otl.h and through otl::pipeline::Pipeline
// directly give the same clusters, classes, confidences and track ids, bit for bit.  The
// frames are the C example's (examples/c_ecu_loop/ecu_scene.c), so this also proves that
// the example prints what the C++ pipeline computes.

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "ecu_scene.h"
#include "otl/core/arena.hpp"
#include "otl/otl.h"
#include "otl/pipeline/pipeline.hpp"

namespace {

using otl::pipeline::Pipeline;
using otl::pipeline::PipelineConfig;

otl::label::CameraModel cpp_camera(const otl_camera& c) {
  otl::label::CameraModel camera;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) camera.velo_to_camera.rotation(r, k) = c.velo_to_camera_rotation[3 * r + k];
    camera.velo_to_camera.translation[r] = c.velo_to_camera_translation_m[r];
    for (int k = 0; k < 4; ++k) camera.projection(r, k) = c.projection[4 * r + k];
  }
  camera.image_width_px = c.image_width_px;
  camera.image_height_px = c.image_height_px;
  return camera;
}

struct Comparison {
  std::size_t frames = 0;
  std::size_t clusters = 0;
  std::size_t predicted = 0;  ///< clusters with a known predicted class
  std::size_t tracked = 0;    ///< clusters with a track id
};

/// Steps `frames` frames of the built-in drive through both APIs and compares every output.
Comparison compare(const otl_config& c_config, const PipelineConfig& cpp_config, std::uint32_t frames) {
  Comparison seen;
  std::vector<unsigned char> c_buffer(otl_pipeline_required_bytes(&c_config) + OTL_PIPELINE_ALIGNMENT);
  void* c_memory = c_buffer.data() + (OTL_PIPELINE_ALIGNMENT - reinterpret_cast<std::uintptr_t>(c_buffer.data()) %
                                                                   OTL_PIPELINE_ALIGNMENT) % OTL_PIPELINE_ALIGNMENT;
  otl_pipeline* c_pipeline = nullptr;
  REQUIRE(otl_pipeline_init(c_memory, c_buffer.size() - OTL_PIPELINE_ALIGNMENT, &c_config, &c_pipeline) == OTL_OK);
  std::vector<unsigned char> cpp_buffer(Pipeline::required_bytes(cpp_config));
  otl::Arena arena(cpp_buffer.data(), cpp_buffer.size());
  const auto cpp_owner = std::make_unique<Pipeline>();
  Pipeline& cpp_pipeline = *cpp_owner;
  REQUIRE(cpp_pipeline.init(cpp_config, arena) == otl::Status::ok);

  otl_camera camera;
  ecu_scene_camera(&camera);
  const otl::label::CameraModel cpp_cam = cpp_camera(camera);
  std::vector<float> xyzi(4U * ECU_SCENE_MAX_POINTS);
  std::vector<otl_cluster> c_clusters(1024);
  for (std::uint32_t i = 0; i < frames; ++i) {
    otl_detection detections[ECU_SCENE_OBJECTS];
    otl_frame f{};
    f.points.data = xyzi.data();
    f.points.count = ecu_scene_points(i, xyzi.data(), ECU_SCENE_MAX_POINTS);
    f.points.stride_bytes = 16;
    f.timestamp_s = ecu_scene_time_s(i);
    f.index = i;
    f.detection_count = ecu_scene_detections(i, detections, ECU_SCENE_OBJECTS);
    f.detections = detections;
    f.camera = &camera;

    std::vector<otl::PointXYZI> points(f.points.count);
    for (std::size_t k = 0; k < points.size(); ++k) {
      points[k] = otl::PointXYZI{xyzi[4 * k], xyzi[4 * k + 1], xyzi[4 * k + 2], xyzi[4 * k + 3]};
    }
    std::vector<otl::label::Detection2D> cpp_detections(f.detection_count);
    for (std::size_t k = 0; k < cpp_detections.size(); ++k) {
      cpp_detections[k].box = otl::Box2{detections[k].x1_px, detections[k].y1_px, detections[k].x2_px, detections[k].y2_px};
      cpp_detections[k].class_id = detections[k].class_id;
      cpp_detections[k].score = detections[k].score;
    }
    otl::pipeline::Frame cpp_frame;
    cpp_frame.points = otl::PointView(points.data(), points.size());
    cpp_frame.timestamp_s = f.timestamp_s;
    cpp_frame.index = i;
    cpp_frame.detections = otl::Span<const otl::label::Detection2D>(cpp_detections.data(), cpp_detections.size());
    cpp_frame.camera = &cpp_cam;

    const int c_status = otl_pipeline_step(c_pipeline, &f);
    const otl::Status cpp_status = cpp_pipeline.step(cpp_frame);
    INFO("frame " << i);
    REQUIRE(c_status == static_cast<int>(cpp_status));
    std::uint32_t flags = 0;
    REQUIRE(otl_pipeline_frame_flags(c_pipeline, &flags) == OTL_OK);
    REQUIRE(flags == cpp_pipeline.flags());
    std::uint32_t n = 0;
    REQUIRE(otl_pipeline_clusters(c_pipeline, c_clusters.data(), static_cast<std::uint32_t>(c_clusters.size()), &n) ==
            OTL_OK);
    const auto cpp_clusters = cpp_pipeline.clusters();
    REQUIRE(n == cpp_clusters.size());
    for (std::size_t k = 0; k < n; ++k) {
      const otl_cluster& c = c_clusters[k];
      const otl::pipeline::ClusterOutput& o = cpp_clusters[k];
      CHECK(c.point_count == o.cluster.count);
      CHECK(c.track_id == o.track_id);
      CHECK(c.camera_class == o.annotation.class_id);
      CHECK(c.predicted_class == o.predicted_class);
      CHECK(std::memcmp(&c.confidence, &o.confidence, sizeof(float)) == 0);
      CHECK(std::memcmp(c.distribution, o.distribution, sizeof(c.distribution)) == 0);
      CHECK(std::memcmp(&c.centroid_m[0], &o.cluster.centroid[0], sizeof(float)) == 0);
      seen.predicted += c.predicted_class != OTL_CLASS_UNKNOWN ? 1U : 0U;
      seen.tracked += c.track_id != 0 ? 1U : 0U;
    }
    seen.clusters += n;
    ++seen.frames;
  }
  std::uint64_t learned = 0;
  REQUIRE(otl_pipeline_samples_learned(c_pipeline, &learned) == OTL_OK);
  CHECK(learned == cpp_pipeline.forest().stats().samples_learned);
  std::size_t c_model = 0;
  REQUIRE(otl_pipeline_model_bytes(c_pipeline, &c_model) == OTL_OK);
  std::vector<unsigned char> a(c_model), b(cpp_pipeline.compact_model_bytes());
  std::size_t written_a = 0, written_b = 0;
  REQUIRE(otl_pipeline_save_model(c_pipeline, a.data(), a.size(), &written_a) == OTL_OK);
  REQUIRE(cpp_pipeline.write_compact_model(otl::ByteSpan(b.data(), b.size()), written_b) == otl::Status::ok);
  CHECK(a == b);
  return seen;
}

}  // namespace

TEST_CASE("the ECU preset through the C API equals PipelineConfig::ecu() through C++", "[capi]") {
  otl_config c;
  REQUIRE(otl_config_ecu(&c) == OTL_OK);
  const PipelineConfig ecu = PipelineConfig::ecu();
  const std::size_t c_bytes = otl_pipeline_required_bytes(&c);
  const std::size_t cpp_bytes = Pipeline::required_bytes(ecu);
  // The C API adds its handle (the Pipeline object) and the detection staging, nothing per point.
  WARN("required bytes: C API ecu " << c_bytes << ", C++ Pipeline::required_bytes(ecu) " << cpp_bytes);
  CHECK(c_bytes > cpp_bytes);
  CHECK(c_bytes - cpp_bytes < 64U * 1024U);
  // 40 frames: the C example's loop.
  const Comparison seen = compare(c, ecu, 40);
  CHECK(seen.clusters == 40U * ECU_SCENE_OBJECTS);
  CHECK(seen.predicted > 0);
  CHECK(seen.tracked > 0);
}

TEST_CASE("a small C config equals the same fields set on PipelineConfig::paper()", "[capi]") {
  otl_config c;
  REQUIRE(otl_config_paper(&c) == OTL_OK);
  c.max_input_points = ECU_SCENE_MAX_POINTS;
  c.max_clustered_points = ECU_SCENE_MAX_POINTS;
  c.max_clusters = 16;
  c.max_tracks = 8;
  c.num_trees = 4;
  c.counter_threshold = 5;
  c.memory_budget_bytes = 256U * 1024U;
  c.balance = OTL_BALANCE_NONE;
  c.wiring = OTL_WIRING_NO_TRACKER;
  PipelineConfig cpp = PipelineConfig::paper();
  cpp.preprocess.max_input_points = ECU_SCENE_MAX_POINTS;
  cpp.cluster.max_input_points = ECU_SCENE_MAX_POINTS;
  cpp.cluster.max_clusters = 16;
  cpp.annotator.max_clusters = 16;
  cpp.tracker.max_tracks = 8;
  cpp.discriminator.max_tracks = 8;
  cpp.forest.num_trees = 4;
  cpp.forest.counter_threshold = 5;
  cpp.forest.memory_budget_bytes = 256U * 1024U;
  cpp.selection.balance = otl::label::Balance::none;
  cpp.wiring = otl::pipeline::Wiring::no_tracker;
  const Comparison seen = compare(c, cpp, 30);
  CHECK(seen.predicted > 0);
}

namespace {

std::vector<unsigned char> read_golden(const char* name) {
  const std::string path = std::string(OTL_GOLDEN_DIR) + "/" + name;
  std::ifstream in(path, std::ios::binary);
  INFO("golden file " << path);
  REQUIRE(in.good());
  return std::vector<unsigned char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

TEST_CASE("golden model files through the C API: format and writer's release, both formats predict alike",
          "[capi][golden]") {
  alignas(OTL_MODEL_ALIGNMENT) static unsigned char handles[2][256];
  REQUIRE(otl_model_required_bytes() <= sizeof handles[0]);
  const std::vector<unsigned char> v1 = read_golden("model-v1.otlm");
  const std::vector<unsigned char> v2 = read_golden("model-v2.otlm");
  otl_model* m1 = nullptr;
  otl_model* m2 = nullptr;
  REQUIRE(otl_model_open(handles[0], sizeof handles[0], v1.data(), v1.size(), &m1) == OTL_OK);
  REQUIRE(otl_model_open(handles[1], sizeof handles[1], v2.data(), v2.size(), &m2) == OTL_OK);
  otl_file_info i1{};
  otl_file_info i2{};
  REQUIRE(otl_model_info(m1, &i1) == OTL_OK);
  REQUIRE(otl_model_info(m2, &i2) == OTL_OK);
  CHECK(i1.kind == OTL_FILE_COMPACT_MODEL);
  CHECK(i1.format_version == 1U);
  CHECK((i1.writer_major | i1.writer_minor | i1.writer_patch) == 0U);  // format 1 records no release
  CHECK(i2.format_version == 2U);
  CHECK(i2.writer_major == 0U);  // make_golden.sh ran with otl 0.3.0
  CHECK(i2.writer_minor == 3U);
  CHECK(i2.writer_patch == 0U);
  CHECK(i1.content_fingerprint == i2.content_fingerprint);  // one forest
  float x[OTL_FEATURE_COUNT];
  for (int probe = 0; probe < 50; ++probe) {
    for (int f = 0; f < OTL_FEATURE_COUNT; ++f) x[f] = static_cast<float>((probe * 37 + f * 11) % 23) * 0.5F - 3.0F;
    float d1[OTL_CLASS_COUNT];
    float d2[OTL_CLASS_COUNT];
    std::int32_t c1 = -1;
    std::int32_t c2 = -2;
    REQUIRE(otl_model_predict(m1, x, OTL_FEATURE_COUNT, d1, OTL_CLASS_COUNT, &c1) == OTL_OK);
    REQUIRE(otl_model_predict(m2, x, OTL_FEATURE_COUNT, d2, OTL_CLASS_COUNT, &c2) == OTL_OK);
    CHECK(c1 == c2);
    CHECK(std::memcmp(d1, d2, sizeof d1) == 0);
  }
  const char* const checkpoints[] = {"checkpoint-v2.otlc", "checkpoint-v3.otlc", "checkpoint-v4.otlc"};
  for (std::uint32_t v = 2; v <= 4; ++v) {
    const std::vector<unsigned char> bytes = read_golden(checkpoints[v - 2]);
    otl_file_info info{};
    REQUIRE(otl_identify_file(bytes.data(), bytes.size(), &info) == OTL_OK);
    CHECK(info.kind == OTL_FILE_CHECKPOINT);
    CHECK(info.format_version == v);
    CHECK(info.writer_minor == (v == 4 ? 3U : 0U));
  }
}
