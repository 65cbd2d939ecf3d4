/* ecu_scene: built-in synthetic LiDAR + camera frames for the C example and the C API tests,
 * standing in for an ECU's sensor drivers.  Flat ground, a car and a cyclist driving ahead,
 * a pedestrian crossing; a KITTI-like forward camera and a perfect 2D detector.  Every value
 * comes from integer arithmetic and a seeded generator: the same frames on every target. */
#ifndef OTL_ECU_SCENE_H
#define OTL_ECU_SCENE_H

#include <stdint.h>

#include "otl/otl.h"

#ifdef __cplusplus
extern "C" {
#endif

#define ECU_SCENE_MAX_POINTS 6144u  /* points of any frame (each has 5 435) */
#define ECU_SCENE_OBJECTS 3u

/* Timestamp of frame i (10 Hz). */
double ecu_scene_time_s(uint32_t frame);
/* The camera the detections are made with. */
void ecu_scene_camera(otl_camera* camera);
/* Writes frame i's points as packed float x, y, z, intensity records (16 bytes); returns
 * how many (at most capacity). */
uint32_t ecu_scene_points(uint32_t frame, float* xyzi, uint32_t capacity);
/* Writes the detections of frame i (objects whose box is in front of the camera and inside
 * the image); returns how many (at most capacity). */
uint32_t ecu_scene_detections(uint32_t frame, otl_detection* out, uint32_t capacity);

#ifdef __cplusplus
}
#endif

#endif /* OTL_ECU_SCENE_H */
