#pragma once
// Compile-time capacities of the tracker.  Each can be changed with -D at build time; the
// runtime TrackerConfig may ask for less, never for more (validate() rejects it).

#include <cstddef>

#ifndef OTL_TRACK_MAX_TRACKS
/// Upper bound of TrackerConfig::max_tracks.
#define OTL_TRACK_MAX_TRACKS 1024
#endif
#ifndef OTL_TRACK_MAX_MEASUREMENTS
/// Upper bound of TrackerConfig::max_measurements (measurements per frame).
#define OTL_TRACK_MAX_MEASUREMENTS 4096
#endif
#ifndef OTL_TRACK_MAX_GATED
/// Upper bound of TrackerConfig::max_gated_per_track (inline scratch per track update).
#define OTL_TRACK_MAX_GATED 32
#endif
#ifndef OTL_TRACK_MAX_HISTORY
/// Upper bound of TrackerConfig::history_length (inline ring per track).
#define OTL_TRACK_MAX_HISTORY 16
#endif
#ifndef OTL_TRACK_MAX_SPEED_HISTORY
/// Upper bound of TrackerConfig::static_speed_history (inline ring per track).
#define OTL_TRACK_MAX_SPEED_HISTORY 8
#endif

namespace otl::track {

constexpr std::size_t kMaxTracks = OTL_TRACK_MAX_TRACKS;
constexpr std::size_t kMaxMeasurements = OTL_TRACK_MAX_MEASUREMENTS;
constexpr std::size_t kMaxGated = OTL_TRACK_MAX_GATED;
constexpr std::size_t kMaxHistory = OTL_TRACK_MAX_HISTORY;
constexpr std::size_t kMaxSpeedHistory = OTL_TRACK_MAX_SPEED_HISTORY;
/// Annotator classes with a detection score threshold (0 car, 1 pedestrian, 2 cyclist).
constexpr std::size_t kScoredClassCount = 3;

static_assert(kMaxTracks > 0 && kMaxTracks < (std::size_t{1} << 31), "OTL_TRACK_MAX_TRACKS out of range");
static_assert(kMaxMeasurements > 0 && kMaxMeasurements < (std::size_t{1} << 31),
              "OTL_TRACK_MAX_MEASUREMENTS out of range");
static_assert(kMaxGated > 0, "OTL_TRACK_MAX_GATED must be positive");
static_assert(kMaxHistory > 0, "OTL_TRACK_MAX_HISTORY must be positive");
static_assert(kMaxSpeedHistory > 0, "OTL_TRACK_MAX_SPEED_HISTORY must be positive");

}  // namespace otl::track
