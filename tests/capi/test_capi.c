/* C API tests, written in C: run on the host, under qemu-aarch64 and in the Cortex-M7 image
 * (qemu-system-arm).  The built-in drive (examples/c_ecu_loop/ecu_scene.c) is stepped
 * through a small pipeline: learning, read-out, prediction from the saved compact model, the
 * checkpoint round trip, and every kind of bad argument.
 *   OTL_CAPI_LARGE_BUFFERS: also initialise the ECU preset (needs ~17 MiB: not on the M7)
 *   OTL_CAPI_ALLOC_PROBE:   count heap calls through tests/support (hosts) */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "capi_check.h"
#include "ecu_scene.h"
#include "otl/otl.h"
#ifdef OTL_CAPI_ALLOC_PROBE
#include "alloc_probe.h"
#endif

int g_capi_checks = 0;
int g_capi_failures = 0;

#define SMALL_BYTES (2048u * 1024u)
#define MODEL_BYTES (64u * 1024u)
#define CHECKPOINT_BYTES (512u * 1024u)
#define LEARN_FRAMES 30u
#define MAX_OUT 32u

typedef union aligned_bytes {
  unsigned char bytes[SMALL_BYTES];
  uint64_t align_u64;
  double align_double;
  void* align_pointer;
} aligned_bytes;

/* One pipeline buffer (the M7 has 4 MiB of RAM): round trips re-initialise it. */
static aligned_bytes g_a __attribute__((aligned(OTL_PIPELINE_ALIGNMENT)));
static unsigned char g_zeros[4096] __attribute__((aligned(OTL_PIPELINE_ALIGNMENT)));
static float g_points[4u * ECU_SCENE_MAX_POINTS];
static unsigned char g_model[MODEL_BYTES] __attribute__((aligned(8)));
static unsigned char g_checkpoint[CHECKPOINT_BYTES];
static otl_cluster g_clusters[MAX_OUT];
static otl_cluster g_clusters_b[MAX_OUT];
static otl_track g_tracks[MAX_OUT];
static otl_camera g_camera;
static otl_detection g_detections[ECU_SCENE_OBJECTS];

/* A pipeline for a 4 MiB target: 4 trees, 16 clusters, 8 tracks; paper algorithm otherwise. */
static otl_config small_config(void) {
  otl_config c;
  otl_config_paper(&c);
  c.max_input_points = ECU_SCENE_MAX_POINTS;
  c.max_clustered_points = ECU_SCENE_MAX_POINTS;
  c.max_clusters = 16;
  c.max_detections = 8;
  c.max_candidates = 64;
  c.max_tracks = 8;
  c.max_measurements = 16;
  c.max_pending_per_track = 16;
  c.max_samples_per_frame = 32;
  c.balance = OTL_BALANCE_NONE;
  c.num_trees = 4;
  c.counter_threshold = 5;
  c.memory_budget_bytes = 256u * 1024u;
  return c;
}

/* Frame i of the built-in drive, its points in g_points. */
static otl_frame scene_frame(uint32_t i) {
  otl_frame f;
  memset(&f, 0, sizeof f);
  f.points.data = g_points;
  f.points.count = ecu_scene_points(i, g_points, ECU_SCENE_MAX_POINTS);
  f.points.stride_bytes = 16;
  f.timestamp_s = ecu_scene_time_s(i);
  f.index = i;
  f.detection_count = ecu_scene_detections(i, g_detections, ECU_SCENE_OBJECTS);
  f.detections = g_detections;
  f.camera = &g_camera;
  return f;
}

static otl_pipeline* init_small(aligned_bytes* buffer, const otl_config* cfg) {
  otl_pipeline* p = NULL;
  CHECK_STATUS(otl_pipeline_init(buffer->bytes, sizeof buffer->bytes, cfg, &p), OTL_OK);
  CHECK(p == (otl_pipeline*)buffer->bytes);
  return p;
}

static void test_version_and_status(void) {
  const char* v = otl_version();
  int dots = 0, k;
  CHECK(v != NULL && v[0] >= '0' && v[0] <= '9');
  for (; *v; ++v) dots += *v == '.';
  CHECK(dots == 2);
  CHECK(strcmp(otl_status_string(OTL_OK), "ok") == 0);
  CHECK(strcmp(otl_status_string(OTL_CHECKSUM_MISMATCH), "checksum_mismatch") == 0);
  CHECK(strcmp(otl_status_string(OTL_BUFFER_TOO_SMALL), "buffer_too_small") == 0);
  CHECK(strcmp(otl_status_string(OTL_MISALIGNED), "misaligned") == 0);
  CHECK(strcmp(otl_status_string(OTL_NULL_POINTER), "null_pointer") == 0);
  for (k = OTL_OK; k <= OTL_NOT_FOUND; ++k) CHECK(strcmp(otl_status_string(k), "unknown_status") != 0);
  CHECK(strcmp(otl_status_string(16), "unknown_status") == 0);
  CHECK(strcmp(otl_status_string(-1), "unknown_status") == 0);
}

static void test_config(void) {
  otl_config paper, ecu, bad;
  size_t paper_bytes, ecu_bytes, small_bytes;
  CHECK_STATUS(otl_config_paper(NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_config_validate(NULL), OTL_NULL_POINTER);
  CHECK(otl_pipeline_required_bytes(NULL) == 0);
  CHECK_STATUS(otl_config_paper(&paper), OTL_OK);
  CHECK_STATUS(otl_config_ecu(&ecu), OTL_OK);
  CHECK_STATUS(otl_config_validate(&paper), OTL_OK);
  CHECK_STATUS(otl_config_validate(&ecu), OTL_OK);
  CHECK(paper.num_trees == 100 && paper.track_probability_min > 0.69f && paper.track_probability_min < 0.71f);
  CHECK(ecu.memory_budget_bytes < paper.memory_budget_bytes && ecu.max_clusters == 512);
  paper_bytes = otl_pipeline_required_bytes(&paper);
  ecu_bytes = otl_pipeline_required_bytes(&ecu);
  bad = small_config();
  small_bytes = otl_pipeline_required_bytes(&bad);
  printf("required bytes: paper %lu, ecu %lu, small (tests) %lu\n", (unsigned long)paper_bytes,
         (unsigned long)ecu_bytes, (unsigned long)small_bytes);
  CHECK(paper_bytes > ecu_bytes && ecu_bytes > small_bytes && small_bytes > 0);
  CHECK(ecu_bytes <= (17u << 20));
  CHECK(small_bytes <= SMALL_BYTES);

  bad = paper;
  bad.num_trees = 0;
  CHECK_STATUS(otl_config_validate(&bad), OTL_INVALID_CONFIG);
  CHECK(otl_pipeline_required_bytes(&bad) == 0);
  bad = paper;
  bad.wiring = 7;
  CHECK_STATUS(otl_config_validate(&bad), OTL_INVALID_CONFIG);
  bad = paper;
  bad.learn_mode = -1;
  CHECK_STATUS(otl_config_validate(&bad), OTL_INVALID_CONFIG);
  bad = paper;
  bad.cluster_tolerance_m = (float)NAN;
  CHECK_STATUS(otl_config_validate(&bad), OTL_INVALID_CONFIG);
  bad = paper;
  bad.max_strided_points = bad.max_input_points + 1;
  CHECK_STATUS(otl_config_validate(&bad), OTL_INVALID_CONFIG);
  bad = paper;
  bad.max_tracks = 0;
  CHECK_STATUS(otl_config_validate(&bad), OTL_INVALID_CONFIG);
}

static void test_init_bad_arguments(void) {
  const otl_config cfg = small_config();
  const size_t need = otl_pipeline_required_bytes(&cfg);
  otl_config bad = cfg;
  otl_pipeline* p = (otl_pipeline*)g_zeros;
  CHECK_STATUS(otl_pipeline_init(g_a.bytes, need, &cfg, NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_init(NULL, need, &cfg, &p), OTL_NULL_POINTER);
  CHECK(p == NULL);
  CHECK_STATUS(otl_pipeline_init(g_a.bytes, need, NULL, &p), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_init(g_a.bytes + 4, need, &cfg, &p), OTL_MISALIGNED);
  CHECK_STATUS(otl_pipeline_init(g_a.bytes, need - 1, &cfg, &p), OTL_BUFFER_TOO_SMALL);
  CHECK_STATUS(otl_pipeline_init(g_a.bytes, 0, &cfg, &p), OTL_BUFFER_TOO_SMALL);
  bad.num_trees = 0;
  CHECK_STATUS(otl_pipeline_init(g_a.bytes, sizeof g_a.bytes, &bad, &p), OTL_INVALID_CONFIG);
  CHECK(p == NULL);
  CHECK(need <= sizeof g_a.bytes);
  if (need > sizeof g_a.bytes) return;
  CHECK_STATUS(otl_pipeline_init(g_a.bytes, need, &cfg, &p), OTL_OK); /* exactly enough */
  CHECK(p != NULL);
  /* a failed re-init leaves no usable handle behind */
  CHECK_STATUS(otl_pipeline_init(g_a.bytes, sizeof g_a.bytes, &bad, &p), OTL_INVALID_CONFIG);
  CHECK_STATUS(otl_pipeline_reset((otl_pipeline*)g_a.bytes), OTL_NOT_INITIALIZED);
}

static void test_handle_checks(void) {
  uint32_t n = 0, flags = 0;
  size_t bytes = 0;
  uint64_t samples = 0;
  float features[OTL_FEATURE_COUNT];
  otl_frame f = scene_frame(0);
  CHECK_STATUS(otl_pipeline_step(NULL, &f), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_step((otl_pipeline*)g_zeros, &f), OTL_NOT_INITIALIZED);
  CHECK_STATUS(otl_pipeline_step((otl_pipeline*)(g_zeros + 8), &f), OTL_MISALIGNED);
  CHECK_STATUS(otl_pipeline_learn(NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_reset(NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_frame_flags(NULL, &flags), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_clusters(NULL, g_clusters, MAX_OUT, &n), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_tracks((const otl_pipeline*)g_zeros, g_tracks, MAX_OUT, &n), OTL_NOT_INITIALIZED);
  CHECK_STATUS(otl_pipeline_cluster_features(NULL, 0, features, OTL_FEATURE_COUNT), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_samples_learned(NULL, &samples), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_model_bytes(NULL, &bytes), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_save_model(NULL, g_model, sizeof g_model, &bytes), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_checkpoint_bytes((const otl_pipeline*)g_zeros, &bytes), OTL_NOT_INITIALIZED);
  CHECK_STATUS(otl_pipeline_save_checkpoint(NULL, g_checkpoint, sizeof g_checkpoint, &bytes), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_load_checkpoint(NULL, g_checkpoint, 16), OTL_NULL_POINTER);
}

/* Steps LEARN_FRAMES frames of the drive through p: every one processed cleanly. */
static void learn_drive(otl_pipeline* p, uint32_t* tracked, uint32_t* camera_agrees, uint32_t* camera_labelled) {
  uint32_t i, k, n = 0;
  *tracked = *camera_agrees = *camera_labelled = 0;
  for (i = 0; i < LEARN_FRAMES; ++i) {
    const otl_frame f = scene_frame(i);
    CHECK_STATUS(otl_pipeline_step(p, &f), OTL_OK);
    CHECK_STATUS(otl_pipeline_clusters(p, g_clusters, MAX_OUT, &n), OTL_OK);
    CHECK(n == ECU_SCENE_OBJECTS); /* the ground is removed, each object one cluster */
    for (k = 0; k < n && k < MAX_OUT; ++k) {
      *tracked += g_clusters[k].track_id != 0;
      if (g_clusters[k].camera_class != OTL_CLASS_UNKNOWN) {
        ++*camera_labelled;
        /* the car is the only object longer than 3 m */
        *camera_agrees += (g_clusters[k].camera_class == 0) == (g_clusters[k].size_m[0] > 3.0f);
      }
    }
  }
}

static void test_step_and_read_out(void) {
  const otl_config cfg = small_config();
  otl_pipeline* p = init_small(&g_a, &cfg);
  uint32_t tracked, agrees, labelled, n = 0, k, known = 0, accepted = 0;
  uint64_t samples = 0;
  learn_drive(p, &tracked, &agrees, &labelled);
  printf("drive: %u tracked clusters, %u camera labels (%u of the right size)\n", (unsigned)tracked,
         (unsigned)labelled, (unsigned)agrees);
  CHECK(tracked > LEARN_FRAMES);
  CHECK(labelled > LEARN_FRAMES && agrees == labelled);
  CHECK_STATUS(otl_pipeline_samples_learned(p, &samples), OTL_OK);
  CHECK(samples > 0);
  CHECK_STATUS(otl_pipeline_clusters(p, g_clusters, MAX_OUT, &n), OTL_OK);
  for (k = 0; k < n; ++k) {
    const otl_cluster* c = &g_clusters[k];
    const float sum = c->distribution[0] + c->distribution[1] + c->distribution[2];
    known += c->predicted_class >= 0 && c->predicted_class < OTL_CLASS_COUNT;
    CHECK(c->point_count > 0 && c->confidence >= 0.0f && c->confidence <= 1.0f);
    CHECK(sum > 0.99f && sum < 1.01f);
  }
  CHECK(known == n);
  CHECK_STATUS(otl_pipeline_tracks(p, g_tracks, MAX_OUT, &n), OTL_OK);
  CHECK(n > 0);
  for (k = 0; k < n; ++k) accepted += g_tracks[k].accepted_class != OTL_CLASS_UNKNOWN;
  CHECK(accepted > 0);
  /* read-out sizes: a count query, a short array */
  CHECK_STATUS(otl_pipeline_clusters(p, NULL, 0, &n), OTL_OK);
  CHECK(n == ECU_SCENE_OBJECTS);
  CHECK_STATUS(otl_pipeline_clusters(p, g_clusters, 1, &n), OTL_BUFFER_TOO_SMALL);
  CHECK(n == ECU_SCENE_OBJECTS);
  CHECK_STATUS(otl_pipeline_clusters(p, NULL, 4, &n), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_clusters(p, g_clusters, MAX_OUT, NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_clusters(p, (otl_cluster*)(g_model + 2), 1, &n), OTL_MISALIGNED);
  {
    float features[OTL_FEATURE_COUNT];
    CHECK_STATUS(otl_pipeline_cluster_features(p, 0, features, OTL_FEATURE_COUNT), OTL_OK);
    CHECK_STATUS(otl_pipeline_cluster_features(p, 0, features, OTL_FEATURE_COUNT - 1), OTL_BUFFER_TOO_SMALL);
    CHECK_STATUS(otl_pipeline_cluster_features(p, 99, features, OTL_FEATURE_COUNT), OTL_NOT_FOUND);
    CHECK_STATUS(otl_pipeline_cluster_features(p, 0, NULL, OTL_FEATURE_COUNT), OTL_NULL_POINTER);
  }
}

static void test_step_bad_input(void) {
  const otl_config cfg = small_config();
  otl_pipeline* p = init_small(&g_a, &cfg);
  uint32_t flags = 0, n = 0;
  otl_frame f = scene_frame(0);
  otl_camera broken = g_camera;
  CHECK_STATUS(otl_pipeline_step(p, NULL), OTL_NULL_POINTER);
  f.points.data = NULL;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_NULL_POINTER);
  f = scene_frame(0);
  f.points.stride_bytes = 12;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_INVALID_ARGUMENT);
  f.points.stride_bytes = 18;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_INVALID_ARGUMENT);
  f.points.stride_bytes = 32; /* strided input needs max_strided_points */
  f.points.count /= 2;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_INVALID_ARGUMENT);
  f = scene_frame(0);
  f.points.data = (const unsigned char*)g_points + 2;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_MISALIGNED);
  f = scene_frame(0);
  f.detections = NULL;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_NULL_POINTER);
  /* nothing ran: no frame result yet */
  CHECK_STATUS(otl_pipeline_frame_flags(p, &flags), OTL_OK);
  CHECK(flags == 0);
  CHECK_STATUS(otl_pipeline_frame_flags(p, NULL), OTL_NULL_POINTER);

  /* NaN points: dropped, flagged, the frame processed as usual */
  f = scene_frame(0);
  g_points[0] = (float)NAN;
  g_points[4 * 7 + 2] = (float)INFINITY;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_OK);
  CHECK_STATUS(otl_pipeline_frame_flags(p, &flags), OTL_OK);
  CHECK((flags & OTL_FRAME_NON_FINITE_POINTS) != 0 && (flags & OTL_FRAME_REFUSED) == 0);
  CHECK_STATUS(otl_pipeline_clusters(p, g_clusters, MAX_OUT, &n), OTL_OK);
  CHECK(n == ECU_SCENE_OBJECTS);
  /* the same timestamp again: refused */
  f = scene_frame(0);
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_TIME_NOT_INCREASING);
  CHECK_STATUS(otl_pipeline_frame_flags(p, &flags), OTL_OK);
  CHECK((flags & OTL_FRAME_REFUSED) != 0);
  /* NaN timestamp: refused */
  f = scene_frame(1);
  f.timestamp_s = (double)NAN;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_NON_FINITE_INPUT);
  /* a broken camera: processed, nothing annotated, flagged */
  f = scene_frame(1);
  broken.projection[10] = 0.0f; /* third row (0, 0, s, t) needs s > 0 */
  f.camera = &broken;
  (void)otl_pipeline_step(p, &f);
  CHECK_STATUS(otl_pipeline_frame_flags(p, &flags), OTL_OK);
  CHECK((flags & OTL_FRAME_BAD_CAMERA) != 0);
  /* malformed detections: skipped and flagged */
  f = scene_frame(2);
  g_detections[0].x2_px = (float)NAN;
  g_detections[1].class_id = 9;
  (void)otl_pipeline_step(p, &f);
  CHECK_STATUS(otl_pipeline_frame_flags(p, &flags), OTL_OK);
  CHECK((flags & OTL_FRAME_BAD_DETECTIONS) != 0);
  /* an empty frame: tracks coast */
  f = scene_frame(3);
  f.points.count = 0;
  f.points.data = NULL;
  (void)otl_pipeline_step(p, &f);
  CHECK_STATUS(otl_pipeline_frame_flags(p, &flags), OTL_OK);
  CHECK((flags & OTL_FRAME_EMPTY) != 0);
}

/* Points in a driver's own record layout (stride 24) give the same clusters as packed ones
 * (the same frame through a fresh pipeline each time). */
static void test_strided_points(void) {
  static float records[6u * ECU_SCENE_MAX_POINTS];
  otl_config cfg = small_config();
  otl_pipeline* p;
  uint32_t i, na = 0, nb = 0, flags = 0;
  otl_frame f;
  cfg.max_strided_points = ECU_SCENE_MAX_POINTS;
  p = init_small(&g_a, &cfg);
  f = scene_frame(5);
  for (i = 0; i < f.points.count; ++i) {
    memcpy(&records[6u * i], &g_points[4u * i], 4u * sizeof(float));
    records[6u * i + 4] = -1.0f; /* a ring number and a time the pipeline does not read */
    records[6u * i + 5] = 1e9f;
  }
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_OK);
  CHECK_STATUS(otl_pipeline_clusters(p, g_clusters, MAX_OUT, &na), OTL_OK);
  p = init_small(&g_a, &cfg);
  f.points.data = records;
  f.points.stride_bytes = 24;
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_OK);
  CHECK_STATUS(otl_pipeline_clusters(p, g_clusters_b, MAX_OUT, &nb), OTL_OK);
  CHECK(na == nb && na == ECU_SCENE_OBJECTS);
  for (i = 0; i < na && i < nb; ++i) {
    CHECK(g_clusters[i].point_count == g_clusters_b[i].point_count);
    CHECK(memcmp(g_clusters[i].centroid_m, g_clusters_b[i].centroid_m, sizeof g_clusters[i].centroid_m) == 0);
  }
  /* more strided points than max_strided_points: what fits is processed, and reported */
  cfg.max_strided_points = 1000;
  p = init_small(&g_a, &cfg);
  CHECK_STATUS(otl_pipeline_step(p, &f), OTL_CAPACITY_EXCEEDED);
  CHECK_STATUS(otl_pipeline_frame_flags(p, &flags), OTL_OK);
  CHECK((flags & OTL_FRAME_POINTS_CAPPED) != 0);
}

/* otl_version() as numbers: the release the writers stamp. */
static int stamped_by_this_release(const otl_file_info* info) {
  uint32_t release[3] = {0, 0, 0};
  const char* v = otl_version();
  int part = 0;
  for (; *v != '\0' && part < 3; ++v) {
    if (*v == '.') {
      ++part;
    } else {
      release[part] = release[part] * 10u + (uint32_t)(*v - '0');
    }
  }
  return info->writer_major == release[0] && info->writer_minor == release[1] && info->writer_patch == release[2];
}

static void test_model_and_checkpoint(void) {
  static unsigned char model_handle[256] __attribute__((aligned(OTL_MODEL_ALIGNMENT)));
  const otl_config cfg = small_config();
  otl_config other = cfg;
  otl_pipeline *a = init_small(&g_a, &cfg), *b;
  otl_model* model = NULL;
  otl_file_info info, peek;
  uint32_t tracked, agrees, labelled, na = 0, nb = 0, k, same_class = 0;
  size_t model_size = 0, written = 0, checkpoint_size = 0;
  float features[OTL_FEATURE_COUNT], distribution[OTL_CLASS_COUNT];
  int32_t class_id = -5;
  otl_frame f;
  learn_drive(a, &tracked, &agrees, &labelled);

  /* the compact model: size first, then save; a short buffer is refused */
  CHECK_STATUS(otl_pipeline_model_bytes(a, &model_size), OTL_OK);
  CHECK(model_size > 24 && model_size <= sizeof g_model);
  CHECK_STATUS(otl_pipeline_model_bytes(a, NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_save_model(a, g_model, model_size - 1, &written), OTL_BUFFER_TOO_SMALL);
  CHECK(written == 0);
  CHECK_STATUS(otl_pipeline_save_model(a, NULL, model_size, &written), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_save_model(a, g_model, model_size, NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_save_model(a, g_model, sizeof g_model, &written), OTL_OK);
  CHECK(written == model_size);

  /* predict the last frame's clusters from it: the forest's classes (quantized leaves may
   * move a near tie, so at least all but one) */
  CHECK(otl_model_required_bytes() <= sizeof model_handle);
  CHECK_STATUS(otl_model_open(model_handle, sizeof model_handle, g_model, written, &model), OTL_OK);
  /* who wrote it: this release, in compact model format 2; a peek at the bytes says the same */
  CHECK_STATUS(otl_model_info(model, &info), OTL_OK);
  CHECK(info.kind == OTL_FILE_COMPACT_MODEL && info.format_version == 2u);
  CHECK(stamped_by_this_release(&info));
  CHECK(info.content_fingerprint != 0u);
  CHECK_STATUS(otl_identify_file(g_model, written, &peek), OTL_OK);
  CHECK(memcmp(&peek, &info, sizeof info) == 0);
  CHECK_STATUS(otl_model_info(NULL, &info), OTL_NULL_POINTER);
  CHECK_STATUS(otl_model_info(model, NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_model_info((const otl_model*)g_zeros, &info), OTL_NOT_INITIALIZED);
  CHECK_STATUS(otl_identify_file(NULL, written, &peek), OTL_NULL_POINTER);
  CHECK_STATUS(otl_identify_file(g_model, written, NULL), OTL_NULL_POINTER);
  CHECK_STATUS(otl_identify_file(g_model, 5, &peek), OTL_TRUNCATED);
  CHECK_STATUS(otl_identify_file(g_zeros, 64, &peek), OTL_BAD_MAGIC);
  CHECK_STATUS(otl_pipeline_clusters(a, g_clusters, MAX_OUT, &na), OTL_OK);
  for (k = 0; k < na; ++k) {
    CHECK_STATUS(otl_pipeline_cluster_features(a, k, features, OTL_FEATURE_COUNT), OTL_OK);
    CHECK_STATUS(otl_model_predict(model, features, OTL_FEATURE_COUNT, distribution, OTL_CLASS_COUNT, &class_id),
                 OTL_OK);
    same_class += class_id == g_clusters[k].predicted_class;
  }
  CHECK(na > 0 && same_class + 1 >= na);
  CHECK_STATUS(otl_model_predict(model, features, OTL_FEATURE_COUNT - 1, distribution, OTL_CLASS_COUNT, &class_id),
               OTL_INVALID_ARGUMENT);
  CHECK_STATUS(otl_model_predict(model, features, OTL_FEATURE_COUNT, distribution, 2, &class_id),
               OTL_BUFFER_TOO_SMALL);
  CHECK_STATUS(otl_model_predict(NULL, features, OTL_FEATURE_COUNT, distribution, 3, &class_id), OTL_NULL_POINTER);
  features[3] = (float)NAN;
  CHECK_STATUS(otl_model_predict(model, features, OTL_FEATURE_COUNT, distribution, 3, &class_id), OTL_NON_FINITE_INPUT);
  /* damaged model bytes */
  CHECK_STATUS(otl_model_open(model_handle, sizeof model_handle, g_model, written - 1, &model), OTL_TRUNCATED);
  CHECK(model == NULL);
  CHECK_STATUS(otl_model_open(model_handle, sizeof model_handle, g_model, 10, &model), OTL_TRUNCATED);
  g_model[written / 2] ^= 0x10u;
  CHECK_STATUS(otl_model_open(model_handle, sizeof model_handle, g_model, written, &model), OTL_CHECKSUM_MISMATCH);
  g_model[written / 2] ^= 0x10u;
  g_model[0] ^= 0xFFu;
  CHECK_STATUS(otl_model_open(model_handle, sizeof model_handle, g_model, written, &model), OTL_BAD_MAGIC);
  g_model[0] ^= 0xFFu;
  CHECK_STATUS(otl_model_predict((const otl_model*)model_handle, features, 61, distribution, 3, &class_id),
               OTL_NOT_INITIALIZED);
  CHECK_STATUS(otl_model_open(model_handle + 4, sizeof model_handle - 4, g_model, written, &model), OTL_MISALIGNED);
  CHECK_STATUS(otl_model_open(model_handle, 4, g_model, written, &model), OTL_BUFFER_TOO_SMALL);
  CHECK_STATUS(otl_model_open(model_handle, sizeof model_handle, NULL, written, &model), OTL_NULL_POINTER);

  /* checkpoint round trip: a pipeline restored from a's checkpoint predicts a's next frame
   * bit for bit (after a reset, so both trackers start afresh) */
  CHECK_STATUS(otl_pipeline_checkpoint_bytes(a, &checkpoint_size), OTL_OK);
  CHECK(checkpoint_size > 0 && checkpoint_size <= sizeof g_checkpoint);
  CHECK_STATUS(otl_pipeline_save_checkpoint(a, g_checkpoint, checkpoint_size - 1, &written), OTL_BUFFER_TOO_SMALL);
  CHECK_STATUS(otl_pipeline_save_checkpoint(a, g_checkpoint, sizeof g_checkpoint, &written), OTL_OK);
  CHECK(written == checkpoint_size);
  CHECK_STATUS(otl_identify_file(g_checkpoint, written, &info), OTL_OK);
  CHECK(info.kind == OTL_FILE_CHECKPOINT && info.format_version == 4u && stamped_by_this_release(&info));
  f = scene_frame(LEARN_FRAMES);
  CHECK_STATUS(otl_pipeline_reset(a), OTL_OK);
  CHECK_STATUS(otl_pipeline_step(a, &f), OTL_OK);
  CHECK_STATUS(otl_pipeline_clusters(a, g_clusters, MAX_OUT, &na), OTL_OK);

  b = init_small(&g_a, &cfg);
  g_checkpoint[written / 3] ^= 0x01u;
  CHECK_STATUS(otl_pipeline_load_checkpoint(b, g_checkpoint, written), OTL_CHECKSUM_MISMATCH);
  g_checkpoint[written / 3] ^= 0x01u;
  CHECK_STATUS(otl_pipeline_load_checkpoint(b, g_checkpoint, written / 2), OTL_TRUNCATED);
  CHECK_STATUS(otl_pipeline_load_checkpoint(b, NULL, written), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_load_checkpoint(b, g_checkpoint, written), OTL_OK);
  f = scene_frame(LEARN_FRAMES);
  CHECK_STATUS(otl_pipeline_step(b, &f), OTL_OK);
  CHECK_STATUS(otl_pipeline_clusters(b, g_clusters_b, MAX_OUT, &nb), OTL_OK);
  CHECK(na == nb && na > 0);
  for (k = 0; k < na && k < nb; ++k) {
    CHECK(g_clusters[k].predicted_class == g_clusters_b[k].predicted_class);
    CHECK(memcmp(g_clusters[k].distribution, g_clusters_b[k].distribution, sizeof g_clusters[k].distribution) == 0);
  }
  /* a checkpoint of a different forest is refused */
  other.num_trees = 3;
  b = init_small(&g_a, &other);
  CHECK(otl_pipeline_load_checkpoint(b, g_checkpoint, written) != OTL_OK);
}

static void test_deferred_learning(void) {
  otl_config cfg = small_config();
  otl_pipeline* p;
  uint32_t i;
  uint64_t samples = 0;
  cfg.learn_mode = OTL_LEARN_DEFERRED;
  p = init_small(&g_a, &cfg);
  for (i = 0; i < LEARN_FRAMES; ++i) {
    const otl_frame f = scene_frame(i);
    CHECK_STATUS(otl_pipeline_step(p, &f), OTL_OK);
    CHECK_STATUS(otl_pipeline_learn(p), OTL_OK);
  }
  CHECK_STATUS(otl_pipeline_samples_learned(p, &samples), OTL_OK);
  CHECK(samples > 0);
}

/* Learning switched off: frames still produce tracks, the forest learns nothing. */
static void test_learning_disabled(void) {
  const otl_config cfg = small_config();
  otl_pipeline* p = init_small(&g_a, &cfg);
  uint32_t i;
  uint64_t samples = 1;
  CHECK_STATUS(otl_pipeline_set_learning(NULL, false), OTL_NULL_POINTER);
  CHECK_STATUS(otl_pipeline_set_learning(p, false), OTL_OK);
  for (i = 0; i < LEARN_FRAMES; ++i) {
    const otl_frame f = scene_frame(i);
    CHECK_STATUS(otl_pipeline_step(p, &f), OTL_OK);
  }
  CHECK_STATUS(otl_pipeline_samples_learned(p, &samples), OTL_OK);
  CHECK(samples == 0);
}

#ifdef OTL_CAPI_LARGE_BUFFERS
/* The ECU preset initialises in exactly its required bytes and runs the drive. */
static void test_ecu_preset(void) {
  static unsigned char buffer[18u << 20] __attribute__((aligned(OTL_PIPELINE_ALIGNMENT)));
  otl_config cfg;
  otl_pipeline* p = NULL;
  uint32_t i, n = 0;
  otl_config_ecu(&cfg);
  CHECK(otl_pipeline_required_bytes(&cfg) <= sizeof buffer);
  CHECK_STATUS(otl_pipeline_init(buffer, otl_pipeline_required_bytes(&cfg), &cfg, &p), OTL_OK);
  for (i = 0; i < 5; ++i) {
    const otl_frame f = scene_frame(i);
    CHECK_STATUS(otl_pipeline_step(p, &f), OTL_OK);
  }
  CHECK_STATUS(otl_pipeline_clusters(p, g_clusters, MAX_OUT, &n), OTL_OK);
  CHECK(n == ECU_SCENE_OBJECTS);
}
#endif

#ifdef OTL_CAPI_ALLOC_PROBE
/* init, steps, read-out, save and load: no heap call at all. */
static void test_no_allocation(void) {
  const otl_config cfg = small_config();
  otl_pipeline* p = NULL;
  uint32_t i, n = 0;
  size_t written = 0, before, after;
  if (!otl_test_alloc_counting_available()) {
    printf("SKIPPED: allocation counting is compiled out in sanitizer builds\n");
    return;
  }
  /* control: the probe sees a C malloc (the --wrap covers this object too) */
  before = otl_test_allocations_so_far();
  {
    void* volatile block = malloc(16);
    free(block);
  }
  CHECK(otl_test_allocations_so_far() == before + 1);
  before = otl_test_allocations_so_far();
  (void)otl_pipeline_init(g_a.bytes, sizeof g_a.bytes, &cfg, &p);
  for (i = 0; i < LEARN_FRAMES; ++i) {
    const otl_frame f = scene_frame(i);
    (void)otl_pipeline_step(p, &f);
    (void)otl_pipeline_clusters(p, g_clusters, MAX_OUT, &n);
    (void)otl_pipeline_tracks(p, g_tracks, MAX_OUT, &n);
  }
  (void)otl_pipeline_save_model(p, g_model, sizeof g_model, &written);
  (void)otl_pipeline_save_checkpoint(p, g_checkpoint, sizeof g_checkpoint, &written);
  (void)otl_pipeline_load_checkpoint(p, g_checkpoint, written);
  after = otl_test_allocations_so_far();
  printf("heap calls during init + %u frames + save + load: %lu\n", (unsigned)LEARN_FRAMES,
         (unsigned long)(after - before));
  CHECK(after == before);
  CHECK(written > 0);
}
#endif

int main(void) {
  setvbuf(stdout, NULL, _IONBF, 0); /* every line out before a crash */
  ecu_scene_camera(&g_camera);
  printf("otl C API tests, otl %s\n", otl_version());
  test_version_and_status();
  test_config();
  test_init_bad_arguments();
  test_handle_checks();
  test_step_and_read_out();
  test_step_bad_input();
  test_strided_points();
  test_model_and_checkpoint();
  test_deferred_learning();
  test_learning_disabled();
#ifdef OTL_CAPI_LARGE_BUFFERS
  test_ecu_preset();
#endif
#ifdef OTL_CAPI_ALLOC_PROBE
  test_no_allocation();
#endif
  printf("%d checks, %d failed\nRESULT: %s\n", g_capi_checks, g_capi_failures, g_capi_failures == 0 ? "PASS" : "FAIL");
  return g_capi_failures == 0 ? 0 : 1;
}
