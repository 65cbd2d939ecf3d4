/* otl.h: the C API of otl (C99; usable from C++).  docs/c-api.md.
 *
 * The whole pipeline (segment, annotate, track, discriminate, learn, predict) behind one
 * opaque handle that lives in memory the caller provides:
 *
 *   otl_config cfg;  otl_config_ecu(&cfg);
 *   size_t need = otl_pipeline_required_bytes(&cfg);        // static buffer of >= need bytes,
 *   otl_pipeline* p;                                         // OTL_PIPELINE_ALIGNMENT aligned
 *   otl_pipeline_init(buffer, sizeof buffer, &cfg, &p);
 *   per frame: otl_pipeline_step(p, &frame);  otl_pipeline_clusters(p, out, cap, &n);
 *   otl_pipeline_model_bytes(p, &n);  otl_pipeline_save_model(p, model, cap, &written);
 *
 * No function allocates, none lets an exception out, and every pointer, size and alignment
 * is checked: a bad argument returns a status (otl_status_string() names it), never crashes.
 * One handle is not thread-safe; distinct handles are independent. */
#ifndef OTL_OTL_H
#define OTL_OTL_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- status ---------------------------------------------------------------------- */

/* Values 0..15 are the library's otl::Status (otl/core/status.hpp), 64.. belong to the C API. */
typedef enum otl_status {
  OTL_OK = 0,                  /* did everything it was asked to */
  OTL_CAPACITY_EXCEEDED = 1,   /* a configured capacity was hit: what fitted was processed, flags say which */
  OTL_INVALID_ARGUMENT = 2,    /* an argument outside its documented domain */
  OTL_INVALID_CONFIG = 3,      /* the config failed validation (a field out of range, fields contradict) */
  OTL_NOT_INITIALIZED = 4,     /* the handle memory holds no initialised pipeline / open model */
  OTL_NON_FINITE_INPUT = 5,    /* NaN or infinite input (a frame's timestamp or pose: frame refused) */
  OTL_OUT_OF_BOUNDS = 6,       /* a read or write would cross the end of a buffer */
  OTL_TRUNCATED = 7,           /* serialized data ended early */
  OTL_BAD_MAGIC = 8,           /* serialized data is not an otl model / checkpoint */
  OTL_UNSUPPORTED_VERSION = 9, /* serialized data of a format version this build cannot read */
  OTL_CHECKSUM_MISMATCH = 10,  /* serialized data damaged (CRC-32) */
  OTL_CORRUPT_DATA = 11,       /* serialized data well framed but inconsistent */
  OTL_TIME_NOT_INCREASING = 12,/* a frame timestamp not after the previous one: frame refused */
  OTL_NUMERICAL_FAILURE = 13,  /* a numeric step failed; the state was reset or kept */
  OTL_EMPTY_INPUT = 14,        /* nothing to work on */
  OTL_NOT_FOUND = 15,          /* a looked-up item does not exist */
  OTL_NULL_POINTER = 64,       /* a required pointer argument is NULL */
  OTL_BUFFER_TOO_SMALL = 65,   /* a caller buffer is smaller than needed (the size query says how much) */
  OTL_MISALIGNED = 66          /* a caller buffer or array is not aligned as documented */
} otl_status;

/* Stable lower-case name of a status ("buffer_too_small"); "unknown_status" for other values.
 * Never NULL. */
const char* otl_status_string(int status);

/* The library version, "MAJOR.MINOR.PATCH" (project(otl VERSION ...)).  Never NULL. */
const char* otl_version(void);

/* ---- configuration --------------------------------------------------------------- */

#define OTL_CLASS_COUNT 3 /* class ids: 0 car, 1 pedestrian, 2 cyclist; -1 unknown */
#define OTL_CLASS_UNKNOWN (-1)
#define OTL_FEATURE_COUNT 61 /* descriptor length (otl_pipeline_cluster_features) */

enum otl_wiring {
  OTL_WIRING_FULL = 0,            /* annotator -> tracker -> discriminator (the paper) */
  OTL_WIRING_NO_TRACKER = 1,      /* each frame's annotated clusters learned directly */
  OTL_WIRING_VOLUMETRIC_ONLY = 2  /* no camera: clusters labelled by their size */
};
enum otl_learn_mode {
  OTL_LEARN_IN_STEP = 0,  /* otl_pipeline_step() learns the frame's samples */
  OTL_LEARN_DEFERRED = 1  /* otl_pipeline_learn() does, scheduled before the next step */
};
enum otl_balance {
  OTL_BALANCE_NONE = 0,     /* every sample learned */
  OTL_BALANCE_FIXED = 1,    /* fixed keep probability per class (the released code's) */
  OTL_BALANCE_ADAPTIVE = 2  /* keeps the classes near the rarest one's count (paper) */
};

/* The integrator's knobs of otl::pipeline::PipelineConfig; every other parameter keeps the
 * paper's value.  Fill it with otl_config_paper() or otl_config_ecu(), then change fields.
 * Pairs the C++ config keeps consistent by hand are one field here (max_clusters feeds the
 * clusterer and the annotator, max_tracks the tracker and the discriminator). */
typedef struct otl_config {
  /* input and preprocessing */
  uint32_t max_input_points;   /* points read per frame; more are ignored (OTL_FRAME_POINTS_CAPPED) */
  uint32_t max_voxels;         /* capacity after the voxel grid, 0 = max_input_points */
  uint32_t max_strided_points; /* points copied per frame when the stride is not 16 (0: only packed input) */
  float min_range_m;           /* range crop, strict: min < sqrt(x^2 + y^2) < max */
  float max_range_m;
  float voxel_leaf_m;          /* voxel grid edge */
  float z_min_m;               /* height clip, inclusive (sensor frame) */
  float z_max_m;
  bool remove_ground;          /* RANSAC ground plane removal */
  float ground_distance_m;     /* ground inlier distance */
  /* clustering */
  float cluster_tolerance_m;      /* Euclidean clustering in x-y */
  uint32_t min_cluster_points;    /* smaller clusters dropped */
  uint32_t max_cluster_points;    /* larger clusters dropped */
  uint32_t max_clustered_points;  /* clusterer input capacity (after ground removal) */
  uint32_t max_clusters;          /* clusters kept per frame */
  /* camera labels */
  float min_detection_score;   /* detections used when score > this, [0, 1) */
  uint32_t max_detections;     /* detections read per frame */
  uint32_t max_candidates;     /* cluster-detection candidate pairs per frame */
  /* tracking and label transfer */
  uint32_t max_tracks;
  uint32_t max_measurements;   /* clusters the tracker takes per frame */
  float max_frame_gap_s;       /* a longer gap re-anchors the tracker's clock */
  float track_probability_min; /* a track labels its samples once P > this (paper 0.7) */
  uint32_t max_pending_per_track;
  uint32_t max_samples_per_frame;
  int32_t balance;             /* enum otl_balance */
  /* online random forest */
  uint32_t num_trees;
  uint32_t max_depth;
  uint32_t num_random_tests;
  uint32_t counter_threshold;      /* samples a leaf sees before it may split */
  uint64_t memory_budget_bytes;    /* the forest's share of the buffer */
  uint32_t replacement_interval_samples; /* 0 = never replace a tree */
  float replacement_max_oob_error;
  uint64_t seed;                   /* every random choice of the forest */
  /* pipeline */
  int32_t wiring;              /* enum otl_wiring */
  int32_t learn_mode;          /* enum otl_learn_mode */
} otl_config;

/* The paper's parameters (otl::pipeline::PipelineConfig::paper()).  OTL_NULL_POINTER. */
otl_status otl_config_paper(otl_config* cfg);
/* The ECU preset (PipelineConfig::ecu(): the paper's algorithm in <= 16 MiB). */
otl_status otl_config_ecu(otl_config* cfg);
/* OTL_OK, OTL_INVALID_CONFIG (a field out of range or inconsistent), OTL_NULL_POINTER. */
otl_status otl_config_validate(const otl_config* cfg);

/* ---- pipeline -------------------------------------------------------------------- */

typedef struct otl_pipeline otl_pipeline; /* opaque; lives at the start of the caller's buffer */

/* The buffer must start at a multiple of this (e.g. _Alignas(OTL_PIPELINE_ALIGNMENT) in C11,
 * __attribute__((aligned(OTL_PIPELINE_ALIGNMENT))) with GCC/Clang). */
#define OTL_PIPELINE_ALIGNMENT 16

/* Bytes otl_pipeline_init() needs for cfg; 0 when cfg is NULL or invalid. */
size_t otl_pipeline_required_bytes(const otl_config* cfg);

/* Builds a pipeline in buffer[0 .. size) and returns its handle (== buffer) in *out.
 * OTL_NULL_POINTER, OTL_MISALIGNED, OTL_INVALID_CONFIG, OTL_BUFFER_TOO_SMALL.  The buffer
 * belongs to the pipeline until the caller stops using the handle; there is no teardown. */
otl_status otl_pipeline_init(void* buffer, size_t size, const otl_config* cfg, otl_pipeline** out);

/* A point array: count records, stride_bytes apart, each starting with float x, y, z (m,
 * sensor frame: x forward, y left, z up) and float intensity.  data 4-byte aligned, stride a
 * multiple of 4 and >= 16.  Stride 16 is read in place; other strides are copied (up to
 * otl_config.max_strided_points). */
typedef struct otl_points {
  const void* data;
  uint32_t count;
  uint32_t stride_bytes;
} otl_points;

/* One camera detection: pixel box (x1 <= x2, y1 <= y2), class 0..2, score in [0, 1]. */
typedef struct otl_detection {
  float x1_px, y1_px, x2_px, y2_px;
  int32_t class_id;
  float score;
} otl_detection;

/* The camera the detections come from (KITTI conventions). */
typedef struct otl_camera {
  float velo_to_camera_rotation[9];      /* row-major 3x3: LiDAR -> rectified camera (z forward) */
  float velo_to_camera_translation_m[3];
  float projection[12];                  /* row-major 3x4 (KITTI P2); third row (0, 0, s > 0, t) */
  float image_width_px;
  float image_height_px;
} otl_camera;

/* A rigid transform: p' = R p + t. */
typedef struct otl_pose {
  float rotation[9];       /* row-major 3x3, orthonormal */
  float translation_m[3];
} otl_pose;

typedef struct otl_frame {
  otl_points points;
  double timestamp_s;                  /* strictly increasing */
  uint32_t index;                      /* caller's frame number, echoed */
  const otl_pose* sensor_to_world;     /* ego pose; NULL: tracks live in the sensor frame */
  const otl_detection* detections;     /* may be NULL when detection_count == 0 */
  uint32_t detection_count;
  const otl_camera* camera;            /* NULL: no camera this frame (nothing annotated) */
} otl_frame;

/* Condition bits of a step (otl_pipeline_frame_flags), as otl::pipeline::FrameFlag. */
#define OTL_FRAME_REFUSED (1u << 0)            /* NaN time / pose, time not increasing: nothing done */
#define OTL_FRAME_EMPTY (1u << 1)              /* no points (tracks coast) */
#define OTL_FRAME_POINTS_CAPPED (1u << 2)      /* more points than a capacity: the rest ignored */
#define OTL_FRAME_NON_FINITE_POINTS (1u << 3)  /* NaN/Inf points dropped */
#define OTL_FRAME_CLUSTER_CAP (1u << 4)
#define OTL_FRAME_DESCRIPTOR_REJECTED (1u << 5)
#define OTL_FRAME_ANNOTATOR_CAP (1u << 6)
#define OTL_FRAME_BAD_DETECTIONS (1u << 7)     /* malformed detections skipped */
#define OTL_FRAME_BAD_CAMERA (1u << 8)         /* the camera failed validation: nothing annotated */
#define OTL_FRAME_TRACKER_GAP (1u << 9)
#define OTL_FRAME_TRACKER_FAULT (1u << 10)
#define OTL_FRAME_SAMPLE_CAP (1u << 11)
#define OTL_FRAME_UNLEARNED_DROPPED (1u << 12) /* deferred mode: otl_pipeline_learn() was not called */
#define OTL_FRAME_LEARN_REJECTED (1u << 13)

/* Runs one frame.  OTL_OK (also when NaN points or malformed detections were dropped: flags
 * say so), or the most severe condition met (OTL_CAPACITY_EXCEEDED, OTL_INVALID_ARGUMENT for a
 * camera that fails validation, ... with the details in otl_pipeline_frame_flags()); refused frames
 * (OTL_TIME_NOT_INCREASING, OTL_NON_FINITE_INPUT for time / pose) change nothing.  Argument
 * errors (OTL_NULL_POINTER, OTL_MISALIGNED, OTL_INVALID_ARGUMENT: stride, count > 0 with NULL
 * data ...) are returned before anything runs and leave the last results in place. */
otl_status otl_pipeline_step(otl_pipeline* p, const otl_frame* frame);

/* Deferred mode: learns the last step's samples (no-op in OTL_LEARN_IN_STEP mode). */
otl_status otl_pipeline_learn(otl_pipeline* p);

/* Forgets the stream (tracks, clock); keeps what was learned. */
otl_status otl_pipeline_reset(otl_pipeline* p);

/* false: samples are still produced and selected but not learned (e.g. replaying frames after
 * a checkpoint load to rebuild the tracks); true (after init): learning on. */
otl_status otl_pipeline_set_learning(otl_pipeline* p, bool enabled);

/* Condition bits of the last step (OTL_FRAME_*). */
otl_status otl_pipeline_frame_flags(const otl_pipeline* p, uint32_t* flags);

/* One kept cluster of the last step. */
typedef struct otl_cluster {
  float center_m[3];        /* oriented box: centre, length / width / height, heading */
  float size_m[3];
  float yaw_rad;
  float centroid_m[3];
  uint32_t point_count;
  int32_t camera_class;     /* the matched detection's class, OTL_CLASS_UNKNOWN when none */
  uint32_t track_id;        /* the track it fed this frame, 0 none */
  int32_t predicted_class;  /* the learned classifier's, OTL_CLASS_UNKNOWN before any learning */
  float confidence;         /* probability of predicted_class */
  float distribution[OTL_CLASS_COUNT];
} otl_cluster;

/* One output track of the last step (tracking frame: world with a pose, else sensor). */
typedef struct otl_track {
  uint32_t id;
  float position_m[2];
  float speed_mps;
  float yaw_rad;
  int32_t cluster;          /* index into the clusters of its measurement, -1 coasting */
  int32_t accepted_class;   /* the label transfer's class once its probability passed, else unknown */
  float probability;        /* of the leading class */
  int32_t predicted_class;  /* learned classifier, mean over the track's clusters */
  float confidence;
} otl_track;

/* Copies min(count, capacity) clusters / tracks of the last step to out, *count = how many
 * there are.  OTL_BUFFER_TOO_SMALL when capacity < count (the first capacity are written);
 * out may be NULL with capacity 0 to query the count. */
otl_status otl_pipeline_clusters(const otl_pipeline* p, otl_cluster* out, uint32_t capacity, uint32_t* count);
otl_status otl_pipeline_tracks(const otl_pipeline* p, otl_track* out, uint32_t capacity, uint32_t* count);
/* The 61-float descriptor of cluster i (OTL_NOT_FOUND: i out of range or not described). */
otl_status otl_pipeline_cluster_features(const otl_pipeline* p, uint32_t cluster, float* out, uint32_t capacity);

/* Samples learned since init (all classes). */
otl_status otl_pipeline_samples_learned(const otl_pipeline* p, uint64_t* samples);

/* ---- model and checkpoint -------------------------------------------------------- */

/* The compact inference model (what an ECU flashes; docs/model-format.md): size, then save. */
otl_status otl_pipeline_model_bytes(const otl_pipeline* p, size_t* bytes);
otl_status otl_pipeline_save_model(const otl_pipeline* p, void* out, size_t capacity, size_t* written);

/* The forest's whole learning state: size, save, and load into a pipeline of the same
 * forest config (OTL_INVALID_CONFIG otherwise; damaged bytes: OTL_CHECKSUM_MISMATCH ...,
 * and the pipeline keeps what it had). */
otl_status otl_pipeline_checkpoint_bytes(const otl_pipeline* p, size_t* bytes);
otl_status otl_pipeline_save_checkpoint(const otl_pipeline* p, void* out, size_t capacity, size_t* written);
otl_status otl_pipeline_load_checkpoint(otl_pipeline* p, const void* data, size_t size);

/* A compact model opened in place for prediction: the handle lives in caller memory, the
 * model bytes stay the caller's (kept alive and unchanged while the handle is used). */
typedef struct otl_model otl_model;
#define OTL_MODEL_ALIGNMENT 8
size_t otl_model_required_bytes(void);
/* Validates the bytes (OTL_TRUNCATED, OTL_BAD_MAGIC, OTL_UNSUPPORTED_VERSION,
 * OTL_CHECKSUM_MISMATCH, OTL_CORRUPT_DATA) and returns the handle (== buffer) in *out. */
otl_status otl_model_open(void* buffer, size_t size, const void* model, size_t model_bytes, otl_model** out);
/* distribution: capacity >= OTL_CLASS_COUNT floats; *class_id = argmax (ties: lower id). */
otl_status otl_model_predict(const otl_model* m, const float* features, uint32_t feature_count, float* distribution,
                             uint32_t capacity, int32_t* class_id);

/* Which file and which otl release wrote it (docs/model-format.md, "Compatibility"). */
typedef enum otl_file_kind { OTL_FILE_COMPACT_MODEL = 1, OTL_FILE_CHECKPOINT = 2 } otl_file_kind;
typedef struct otl_file_info {
  uint32_t kind;           /* otl_file_kind */
  uint32_t format_version; /* as stored: compact model 1, 2; checkpoint 2, 3, 4 read by this build */
  /* The writer's release from the file's stamp (compact model >= 2, checkpoint >= 4, and every
   * later format); 0.0.0 when the file records none (compact model 1, checkpoint 2 and 3). */
  uint32_t writer_major, writer_minor, writer_patch;
  /* CRC-32 of the learned content (the bytes after the header, before the trailing CRC): the
   * same for every format version and writer release of one forest. */
  uint32_t content_fingerprint;
} otl_file_info;
/* Of model or checkpoint bytes, without validating them (to log who wrote a file, also one
 * a load refuses with OTL_UNSUPPORTED_VERSION): OTL_NULL_POINTER, OTL_TRUNCATED (fewer than
 * 6 bytes), OTL_BAD_MAGIC (no otl model or checkpoint). */
otl_status otl_identify_file(const void* data, size_t size, otl_file_info* out);
/* Of an open (so validated) compact model. */
otl_status otl_model_info(const otl_model* m, otl_file_info* out);

#ifdef __cplusplus
}
#endif

#endif /* OTL_OTL_H */
