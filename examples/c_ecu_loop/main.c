/* otl_c_ecu_loop: the ECU integration of otl through its C API (otl.h), in C99.
 *
 * One static buffer holds the whole pipeline (the ECU preset, <= 16 MiB, plus the C API's
 * staging); each frame of the built-in drive (ecu_scene.c, standing in for the LiDAR and
 * camera drivers) is stepped, its clusters read back, and the learned compact model is saved
 * into a static buffer at the end (and written to a file when a path is given: host only).
 *
 *   otl_c_ecu_loop [model.bin]      prints one line per frame and the model's size */
#include <stdint.h>
#include <stdio.h>

#include "ecu_scene.h"
#include "otl/otl.h"

#define FRAMES 40u
#define PIPELINE_BYTES (18u << 20) /* otl_pipeline_required_bytes(ecu) is checked against it */
#define MODEL_BYTES (1u << 20)
#define MAX_CLUSTERS 64u

/* C99 has no alignment specifier: GCC / Clang attribute (C11: _Alignas). */
static unsigned char g_pipeline[PIPELINE_BYTES] __attribute__((aligned(OTL_PIPELINE_ALIGNMENT)));
static unsigned char g_model[MODEL_BYTES];
static float g_points[4u * ECU_SCENE_MAX_POINTS];
static otl_cluster g_clusters[MAX_CLUSTERS];

static const char* class_name(int32_t class_id) {
  static const char* const kNames[OTL_CLASS_COUNT] = {"car", "pedestrian", "cyclist"};
  return class_id >= 0 && class_id < OTL_CLASS_COUNT ? kNames[class_id] : "unknown";
}

static int fail(const char* what, otl_status status) {
  fprintf(stderr, "otl_c_ecu_loop: %s: %s\n", what, otl_status_string((int)status));
  return 1;
}

int main(int argc, char** argv) {
  otl_config cfg;
  otl_camera camera;
  otl_pipeline* pipeline = NULL;
  otl_status s;
  size_t need, model_size = 0;
  uint64_t learned = 0;
  uint32_t frame, i;

  otl_config_ecu(&cfg);
  need = otl_pipeline_required_bytes(&cfg);
  printf("otl %s C API: ECU preset needs %lu bytes (buffer %lu)\n", otl_version(), (unsigned long)need,
         (unsigned long)sizeof g_pipeline);
  s = otl_pipeline_init(g_pipeline, sizeof g_pipeline, &cfg, &pipeline);
  if (s != OTL_OK) return fail("init", s);
  ecu_scene_camera(&camera);

  for (frame = 0; frame < FRAMES; ++frame) {
    otl_detection detections[ECU_SCENE_OBJECTS];
    otl_frame f;
    uint32_t clusters = 0;
    f.points.data = g_points;
    f.points.count = ecu_scene_points(frame, g_points, ECU_SCENE_MAX_POINTS);
    f.points.stride_bytes = 4u * sizeof(float);
    f.timestamp_s = ecu_scene_time_s(frame);
    f.index = frame;
    f.sensor_to_world = NULL; /* a parked ego vehicle: tracks in the sensor frame */
    f.detection_count = ecu_scene_detections(frame, detections, ECU_SCENE_OBJECTS);
    f.detections = detections;
    f.camera = &camera;

    s = otl_pipeline_step(pipeline, &f);
    if (s != OTL_OK) {
      uint32_t flags = 0;
      otl_pipeline_frame_flags(pipeline, &flags);
      fprintf(stderr, "frame %u: %s (flags 0x%x)\n", (unsigned)frame, otl_status_string((int)s), (unsigned)flags);
      if (s != OTL_CAPACITY_EXCEEDED && s != OTL_NON_FINITE_INPUT) return 1;
    }
    s = otl_pipeline_clusters(pipeline, g_clusters, MAX_CLUSTERS, &clusters);
    if (s != OTL_OK) return fail("clusters", s);
    printf("frame %2u: %u clusters:", (unsigned)frame, (unsigned)clusters);
    for (i = 0; i < clusters; ++i) {
      const otl_cluster* c = &g_clusters[i];
      printf(" [%s %.2f track %u at %.1f,%.1f]", class_name(c->predicted_class), (double)c->confidence,
             (unsigned)c->track_id, (double)c->centroid_m[0], (double)c->centroid_m[1]);
    }
    printf("\n");
  }

  otl_pipeline_samples_learned(pipeline, &learned);
  s = otl_pipeline_model_bytes(pipeline, &model_size);
  if (s != OTL_OK) return fail("model size", s);
  if (model_size > sizeof g_model) return fail("model size", OTL_BUFFER_TOO_SMALL);
  s = otl_pipeline_save_model(pipeline, g_model, sizeof g_model, &model_size);
  if (s != OTL_OK) return fail("save model", s);
  printf("learned %lu samples; compact model %lu bytes\n", (unsigned long)learned, (unsigned long)model_size);

  if (argc > 1) { /* host only: an ECU flashes g_model instead */
    FILE* out = fopen(argv[1], "wb");
    if (out == NULL || fwrite(g_model, 1, model_size, out) != model_size || fclose(out) != 0) {
      fprintf(stderr, "%s: cannot write the model\n", argv[1]);
      return 1;
    }
    printf("model written to %s\n", argv[1]);
  }
  return learned > 0 ? 0 : 1;
}
