#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "monitor/core/error_tracker.h"
#include "monitor/core/samples.h"

namespace swarm::monitor {

// Writes a mode's trial into `recording.mcap` as protobuf messages of Foxglove's well-known
// schemas, for Foxglove's 3D, Plot and Raw Messages panels. Topics (N = robot id):
//   /arena/walls        foxglove.SceneUpdate   the walls as one line list (once, at t = 0)
//   /robot_N/truth      foxglove.SceneUpdate   true pose: disc + heading arrow
//   /robot_N/estimate   foxglove.SceneUpdate   estimated pose: arrow + 95 % covariance ellipse
//   /robot_N/error      swarm.record.PoseError the errors.csv row, one field per figure
//   /robot_N/map        foxglove.Grid          the agent's occupancy map, every map_period_s and
//                                              the final one
//   /robot_K/scan       foxglove.LaserScan     LiDAR of the chosen robot K, at its true pose
//   /robot_K/peer_fix   foxglove.SceneUpdate   K's peer fixes: lines to the peers, fix point
//   /peer_detections    foxglove.SceneUpdate   every robot's range-bearing detections of its
//                                              peers: one line per detection, from the
//                                              detector's true position along the measured
//                                              bearing for the measured range (so it ends at
//                                              the target, give or take the sensor's noise)
// Every message is in frame "world" (x right, y up, metres, origin at the arena centre), so no
// transforms are needed. Times: sim time mapped onto a fixed epoch, kRecordingEpochNs + t.
// Poses, scans and errors are recorded at the monitor's sampling steps (ErrorTracker::IsSampled).
struct RecorderOptions {
  std::string path;                                   // the .mcap file to write
  std::string scenario, mode;                         // written as metadata "run"
  uint64_t seed = 0;
  int scan_robot_id = 1;                              // whose LiDAR and peer fixes are recorded
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> walls;  // world frame segments
  double step_s = 0.032;                              // > 0; for map timestamps
  double map_period_s = 60.0;                         // >= 0; a 750x750 map is 0.56 MB
};

// 2026-01-01T00:00:00Z in ns since the Unix epoch: sim time 0 of every recording.
inline constexpr uint64_t kRecordingEpochNs = 1767225600ull * 1000000000ull;

class Recorder {
 public:
  // Opens options.path and writes the schemas, channels and walls. On failure returns null
  // and sets `*error` to one line.
  static std::unique_ptr<Recorder> Open(const RecorderOptions& options, const ErrorTracker* tracker,
                                        std::string* error);
  ~Recorder();

  void OnTruth(const TruthSample& truth);
  void OnEstimate(const EstimateSample& estimate);
  // A map whose cell count is not width x height is not recorded.
  void OnMap(const MapSample& map);
  // Frames of robots other than scan_robot_id are ignored.
  void OnSensorFrame(const SensorSample& frame);
  // Detections with a range or bearing that is not finite are not drawn.
  void OnPeerDetection(const DetectionSample& detection);
  // Records the rows of `rows` (the tracker's growing log) not recorded yet.
  void OnErrorRows(const std::vector<ErrorRow>& rows);
  // Writes the summary and closes the file. Returns "" or an error line.
  std::string Close();

  uint64_t message_count() const;
  uint64_t bytes_written() const;

  class Impl;

 private:
  explicit Recorder(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace swarm::monitor
