/* ecu_scene.h: the built-in drive. */
#include "ecu_scene.h"

#define GROUND_Z (-1.73f)

typedef struct scene_object {
  int32_t class_id;
  float length_m, width_m, height_m;
  float x0_m, y0_m, vx_mps, vy_mps;
  float intensity;
} scene_object;

static const scene_object kObjects[ECU_SCENE_OBJECTS] = {
    {0, 4.2f, 1.8f, 1.5f, 12.0f, 2.5f, 3.0f, 0.0f, 0.6f},    /* car ahead, left lane */
    {2, 1.8f, 0.6f, 1.7f, 9.0f, -3.0f, 2.0f, 0.0f, 0.3f},    /* cyclist ahead, right */
    {1, 0.6f, 0.6f, 1.75f, 8.0f, -7.0f, 0.0f, 1.2f, 0.3f},   /* pedestrian crossing */
};

/* A small deterministic generator (32-bit LCG) for sub-voxel jitter in [0, 0.01) m. */
static float jitter(uint32_t* state) {
  *state = *state * 1664525u + 1013904223u;
  return (float)(*state >> 8) * (0.01f / 16777216.0f);
}

double ecu_scene_time_s(uint32_t frame) { return 0.1 * (double)frame; }

void ecu_scene_camera(otl_camera* c) {
  /* LiDAR x forward, y left, z up -> camera x right, y down, z forward. */
  static const float rotation[9] = {0.0f, -1.0f, 0.0f, 0.0f, 0.0f, -1.0f, 1.0f, 0.0f, 0.0f};
  static const float projection[12] = {720.0f, 0.0f, 621.0f, 0.0f, 0.0f, 720.0f, 187.5f, 0.0f,
                                       0.0f,   0.0f, 1.0f,   0.0f};
  uint32_t i;
  for (i = 0; i < 9; ++i) c->velo_to_camera_rotation[i] = rotation[i];
  for (i = 0; i < 12; ++i) c->projection[i] = projection[i];
  c->velo_to_camera_translation_m[0] = 0.0f;
  c->velo_to_camera_translation_m[1] = -0.08f;
  c->velo_to_camera_translation_m[2] = -0.27f;
  c->image_width_px = 1242.0f;
  c->image_height_px = 375.0f;
}

static void object_box(const scene_object* o, uint32_t frame, float lo[3], float hi[3]) {
  const float t = (float)frame * 0.1f;
  const float cx = o->x0_m + o->vx_mps * t, cy = o->y0_m + o->vy_mps * t;
  lo[0] = cx - 0.5f * o->length_m;
  hi[0] = cx + 0.5f * o->length_m;
  lo[1] = cy - 0.5f * o->width_m;
  hi[1] = cy + 0.5f * o->width_m;
  lo[2] = GROUND_Z;
  hi[2] = GROUND_Z + o->height_m;
}

typedef struct point_writer {
  float* out;
  uint32_t n, capacity;
  uint32_t rng;
} point_writer;

static void add_point(point_writer* w, float x, float y, float z, float intensity) {
  if (w->n >= w->capacity) return;
  w->out[4 * w->n + 0] = x + jitter(&w->rng);
  w->out[4 * w->n + 1] = y + jitter(&w->rng);
  w->out[4 * w->n + 2] = z;
  w->out[4 * w->n + 3] = intensity;
  ++w->n;
}

uint32_t ecu_scene_points(uint32_t frame, float* xyzi, uint32_t capacity) {
  point_writer w;
  int i, j, ix, iy, iz;
  uint32_t k;
  w.out = xyzi;
  w.n = 0;
  w.capacity = capacity;
  w.rng = 2021u + frame;
  /* Ground: a 0.7 m lattice between 3 and 15 m. */
  for (i = -21; i <= 21; ++i) {
    for (j = -21; j <= 21; ++j) {
      const float x = 0.7f * (float)i, y = 0.7f * (float)j, r2 = x * x + y * y;
      if (r2 < 9.0f || r2 > 225.0f) continue;
      add_point(&w, x, y, GROUND_Z + 2.0f * jitter(&w.rng), 0.2f);
    }
  }
  /* Objects: side faces and top on a 0.1 m pitch. */
  for (k = 0; k < ECU_SCENE_OBJECTS; ++k) {
    const scene_object* o = &kObjects[k];
    float lo[3], hi[3];
    int nx, ny, nz;
    object_box(o, frame, lo, hi);
    nx = (int)(o->length_m * 10.0f + 0.5f);
    ny = (int)(o->width_m * 10.0f + 0.5f);
    nz = (int)(o->height_m * 10.0f + 0.5f);
    for (iz = 0; iz < nz; ++iz) {
      const float z = lo[2] + 0.05f + 0.1f * (float)iz;
      for (ix = 0; ix <= nx; ++ix) {
        add_point(&w, lo[0] + 0.1f * (float)ix, lo[1], z, o->intensity);
        add_point(&w, lo[0] + 0.1f * (float)ix, hi[1], z, o->intensity);
      }
      for (iy = 1; iy < ny; ++iy) {
        add_point(&w, lo[0], lo[1] + 0.1f * (float)iy, z, o->intensity);
        add_point(&w, hi[0], lo[1] + 0.1f * (float)iy, z, o->intensity);
      }
    }
    for (ix = 0; ix <= nx; ++ix) {
      for (iy = 0; iy <= ny; ++iy) add_point(&w, lo[0] + 0.1f * (float)ix, lo[1] + 0.1f * (float)iy, hi[2], o->intensity);
    }
  }
  return w.n;
}

/* The bounding rectangle of the box's 8 projected corners; 0 when a corner is behind the
 * camera or the rectangle misses the image. */
static int project_box(const otl_camera* c, const float lo[3], const float hi[3], otl_detection* d) {
  float x1 = 1e30f, y1 = 1e30f, x2 = -1e30f, y2 = -1e30f;
  uint32_t corner, r;
  for (corner = 0; corner < 8; ++corner) {
    const float p[3] = {(corner & 1u) ? hi[0] : lo[0], (corner & 2u) ? hi[1] : lo[1], (corner & 4u) ? hi[2] : lo[2]};
    float q[4], u[3];
    for (r = 0; r < 3; ++r) {
      q[r] = c->velo_to_camera_rotation[3 * r] * p[0] + c->velo_to_camera_rotation[3 * r + 1] * p[1] +
             c->velo_to_camera_rotation[3 * r + 2] * p[2] + c->velo_to_camera_translation_m[r];
    }
    q[3] = 1.0f;
    if (q[2] < 0.1f) return 0;
    for (r = 0; r < 3; ++r) {
      u[r] = c->projection[4 * r] * q[0] + c->projection[4 * r + 1] * q[1] + c->projection[4 * r + 2] * q[2] +
             c->projection[4 * r + 3] * q[3];
    }
    u[0] /= u[2];
    u[1] /= u[2];
    if (u[0] < x1) x1 = u[0];
    if (u[0] > x2) x2 = u[0];
    if (u[1] < y1) y1 = u[1];
    if (u[1] > y2) y2 = u[1];
  }
  if (x1 < 0.0f) x1 = 0.0f;
  if (y1 < 0.0f) y1 = 0.0f;
  if (x2 > c->image_width_px) x2 = c->image_width_px;
  if (y2 > c->image_height_px) y2 = c->image_height_px;
  if (x2 <= x1 || y2 <= y1) return 0;
  d->x1_px = x1;
  d->y1_px = y1;
  d->x2_px = x2;
  d->y2_px = y2;
  return 1;
}

uint32_t ecu_scene_detections(uint32_t frame, otl_detection* out, uint32_t capacity) {
  otl_camera camera;
  uint32_t k, n = 0;
  ecu_scene_camera(&camera);
  for (k = 0; k < ECU_SCENE_OBJECTS && n < capacity; ++k) {
    float lo[3], hi[3];
    object_box(&kObjects[k], frame, lo, hi);
    if (!project_box(&camera, lo, hi, &out[n])) continue;
    out[n].class_id = kObjects[k].class_id;
    out[n].score = 0.9f;
    ++n;
  }
  return n;
}
