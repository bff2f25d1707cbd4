#include "monitor/recorder.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <limits>
#include <set>

#include "common/mcap/mcap_writer.h"
#include "foxglove/Grid.pb.h"
#include "foxglove/LaserScan.pb.h"
#include "foxglove/SceneUpdate.pb.h"
#include "pose_error.pb.h"

namespace swarm::monitor {
namespace {

namespace pb = google::protobuf;

constexpr double kEllipseScale = 2.4477;  // sqrt(chi2_2(0.95)): the 95 % ellipse's semi-axes
constexpr double kRobotRadius_m = 0.12;   // drawn disc only
constexpr size_t kRecentTruthSteps = 64;  // truths kept to place a late scan or detection
// Detections of one step come from every agent at its own pace; a step is drawn once a
// detection this many steps newer arrived (lockstep keeps agents within a step or two).
constexpr int64_t kDetectionSettleSteps = 8;
// A drawing of the detections stays up a little longer than the 10 Hz sampling period, so a
// sampled step without detections clears the previous lines.
constexpr int32_t kDetectionLifetimeNs = 150000000;

uint64_t StampNs(double sim_s) {
  return kRecordingEpochNs + static_cast<uint64_t>(std::llround(std::max(0.0, sim_s) * 1e9));
}

void SetTime(pb::Timestamp* timestamp, uint64_t ns) {
  timestamp->set_seconds(static_cast<int64_t>(ns / 1000000000ull));
  timestamp->set_nanos(static_cast<int32_t>(ns % 1000000000ull));
}

void SetPose(foxglove::Pose* pose, double x, double y, double yaw) {
  pose->mutable_position()->set_x(x);
  pose->mutable_position()->set_y(y);
  pose->mutable_position()->set_z(0.0);
  pose->mutable_orientation()->set_x(0.0);
  pose->mutable_orientation()->set_y(0.0);
  pose->mutable_orientation()->set_z(std::sin(yaw / 2.0));
  pose->mutable_orientation()->set_w(std::cos(yaw / 2.0));
}

void SetColor(foxglove::Color* color, double r, double g, double b, double a) {
  color->set_r(r);
  color->set_g(g);
  color->set_b(b);
  color->set_a(a);
}

// The schema data MCAP wants for protobuf: a FileDescriptorSet of the message's file and
// every file it imports, dependencies first.
std::string FileDescriptorSetOf(const pb::Descriptor* descriptor) {
  pb::FileDescriptorSet set;
  std::set<std::string> added;
  const auto add = [&](const auto& self, const pb::FileDescriptor* file) -> void {
    if (!added.insert(file->name()).second) return;
    for (int i = 0; i < file->dependency_count(); ++i) self(self, file->dependency(i));
    file->CopyTo(set.add_file());
  };
  add(add, descriptor->file());
  return set.SerializeAsString();
}

struct Truth {
  double x, y, theta;
};

}  // namespace

class Recorder::Impl {
 public:
  Impl(const RecorderOptions& options, const ErrorTracker* tracker)
      : options_(options), tracker_(tracker) {}

  std::string Open() {
    mcap::WriterOptions writer_options;
    writer_options.library = "greedy-swarm monitor";
    if (std::string error = writer_.Open(options_.path, writer_options); !error.empty()) {
      return error;
    }
    scene_schema_ = Schema<foxglove::SceneUpdate>();
    grid_schema_ = Schema<foxglove::Grid>();
    scan_schema_ = Schema<foxglove::LaserScan>();
    error_schema_ = Schema<swarm::record::PoseError>();
    writer_.AddMetadata("run", {{"scenario", options_.scenario},
                                {"mode", options_.mode},
                                {"seed", std::to_string(options_.seed)},
                                {"epoch", "sim time 0 = 2026-01-01T00:00:00Z"},
                                {"frame", "world: x right, y up, metres, arena centre"}});
    WriteWalls();
    return {};
  }

  void OnTruth(const TruthSample& t) {
    std::map<int64_t, Truth>& recent = recent_truth_[t.robot_id];
    recent[t.step] = {t.pose[kX], t.pose[kY], t.pose[kTheta]};
    while (recent.size() > kRecentTruthSteps) recent.erase(recent.begin());
    if (t.robot_id == options_.scan_robot_id) FlushScans();
    if (!tracker_->IsSampled(t.step)) return;
    foxglove::SceneUpdate update;
    foxglove::SceneEntity* entity = Entity(&update, t.robot_id, "truth", StampNs(t.stamp_s));
    auto* body = entity->add_cylinders();
    SetPose(body->mutable_pose(), t.pose[kX], t.pose[kY], t.pose[kTheta]);
    body->mutable_size()->set_x(2 * kRobotRadius_m);
    body->mutable_size()->set_y(2 * kRobotRadius_m);
    body->mutable_size()->set_z(0.05);
    body->set_bottom_scale(1.0);
    body->set_top_scale(1.0);
    SetColor(body->mutable_color(), 0.2, 0.7, 0.3, 0.8);
    AddArrow(entity, t.pose[kX], t.pose[kY], t.pose[kTheta], 0.1, 0.8, 0.2);
    Put(RobotChannel(t.robot_id, "truth", scene_schema_), StampNs(t.stamp_s), update);
  }

  void OnEstimate(const EstimateSample& e) {
    if (!tracker_->IsSampled(e.step)) return;
    foxglove::SceneUpdate update;
    foxglove::SceneEntity* entity = Entity(&update, e.robot_id, "estimate", StampNs(e.stamp_s));
    AddArrow(entity, e.pose[kX], e.pose[kY], e.pose[kTheta], 0.2, 0.4, 1.0);
    // Covariance ellipse of (x, y): semi-axes along the eigenvectors, sqrt(eigenvalue) * k.
    const Eigen::Matrix2d position_covariance = e.covariance.topLeftCorner<2, 2>();
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(position_covariance);
    if (solver.info() == Eigen::Success && position_covariance.allFinite()) {
      const Eigen::Vector2d values = solver.eigenvalues().cwiseMax(0.0);  // ascending
      const Eigen::Vector2d major = solver.eigenvectors().col(1);
      auto* ellipse = entity->add_cylinders();
      SetPose(ellipse->mutable_pose(), e.pose[kX], e.pose[kY], std::atan2(major.y(), major.x()));
      ellipse->mutable_size()->set_x(std::max(2e-3, 2 * kEllipseScale * std::sqrt(values(1))));
      ellipse->mutable_size()->set_y(std::max(2e-3, 2 * kEllipseScale * std::sqrt(values(0))));
      ellipse->mutable_size()->set_z(0.01);
      ellipse->set_bottom_scale(1.0);
      ellipse->set_top_scale(1.0);
      SetColor(ellipse->mutable_color(), 0.2, 0.4, 1.0, 0.35);
    }
    Put(RobotChannel(e.robot_id, "estimate", scene_schema_), StampNs(e.stamp_s), update);
  }

  void OnMap(const MapSample& m) {
    const size_t cells = static_cast<size_t>(m.width_cells) * static_cast<size_t>(m.height_cells);
    if (m.width_cells <= 0 || m.height_cells <= 0 || m.confidence.size() != cells) return;
    const uint64_t stamp = StampNs(static_cast<double>(m.step) * options_.step_s);
    foxglove::Grid grid;
    SetTime(grid.mutable_timestamp(), stamp);
    grid.set_frame_id("world");
    SetPose(grid.mutable_pose(), m.origin_m.x(), m.origin_m.y(), 0.0);
    grid.set_column_count(static_cast<uint32_t>(m.width_cells));
    grid.mutable_cell_size()->set_x(m.resolution_m);
    grid.mutable_cell_size()->set_y(m.resolution_m);
    grid.set_row_stride(static_cast<uint32_t>(m.width_cells));
    grid.set_cell_stride(1);
    auto* field = grid.add_fields();
    field->set_name("confidence");
    field->set_offset(0);
    field->set_type(foxglove::PackedElementField::UINT8);
    grid.set_data(m.confidence.data(), cells);  // row 0 = lowest y, as Grid expects
    const double map_s = static_cast<double>(m.step) * options_.step_s;
    const auto last = last_map_s_.find(m.robot_id);
    if (last == last_map_s_.end() || map_s - last->second >= options_.map_period_s) {
      last_map_s_[m.robot_id] = map_s;
      Put(RobotChannel(m.robot_id, "map", grid_schema_), stamp, grid);
      unrecorded_maps_.erase(m.robot_id);
    } else {
      unrecorded_maps_[m.robot_id] = {stamp, std::move(grid)};  // the final map, if no other
    }
  }

  void OnSensorFrame(const SensorSample& f) {
    if (f.robot_id != options_.scan_robot_id) return;
    if (f.peer_fix) {
      pending_fixes_.push_back(PendingFix{f.step, f.stamp_s, f.peer_fix->position_m.x(),
                                          f.peer_fix->position_m.y(), f.peer_fix->sigma_m});
    }
    if (tracker_->IsSampled(f.step)) {
      foxglove::LaserScan scan;
      SetTime(scan.mutable_timestamp(), StampNs(f.stamp_s));
      scan.set_frame_id("world");
      const double count = static_cast<double>(f.lidar_ranges_m.size());
      scan.set_start_angle(f.lidar_angle_min_rad);
      scan.set_end_angle(f.lidar_angle_min_rad +
                         f.lidar_angle_increment_rad * std::max(0.0, count - 1.0));
      for (const float range : f.lidar_ranges_m) scan.add_ranges(range);
      pending_scans_[f.step] = {f.stamp_s, std::move(scan)};
    }
    FlushScans();
  }

  void OnPeerDetection(const DetectionSample& d) {
    if (!tracker_->IsSampled(d.step) || !std::isfinite(d.range_m) || !std::isfinite(d.bearing_rad)) {
      return;
    }
    pending_detections_[d.step].push_back(
        PendingDetection{d.detector_id, d.target_id, d.stamp_s, d.range_m, d.bearing_rad});
    FlushDetections(d.step);
  }

  void OnErrorRows(const std::vector<ErrorRow>& rows) {
    for (; rows_recorded_ < rows.size(); ++rows_recorded_) {
      const ErrorRow& row = rows[rows_recorded_];
      swarm::record::PoseError message;
      const uint64_t stamp = StampNs(row.time_s);
      SetTime(message.mutable_timestamp(), stamp);
      message.set_robot_id(row.robot_id);
      message.set_sim_time_s(row.time_s);
      message.set_position_error_m(row.position_error_m);
      message.set_heading_error_rad(row.heading_error_rad);
      message.set_covariance_trace(row.covariance_trace);
      message.set_nees(row.nees);
      Put(RobotChannel(row.robot_id, "error", error_schema_), stamp, message);
    }
  }

  std::string Close() {
    FlushScans(/*all=*/true);
    FlushDetections(std::numeric_limits<int64_t>::max());
    for (const auto& [robot_id, map] : unrecorded_maps_) {
      Put(RobotChannel(robot_id, "map", grid_schema_), map.first, map.second);
    }
    return writer_.Close();
  }

  const mcap::Writer& writer() const { return writer_; }

 private:
  struct PendingScan {
    double stamp_s;
    foxglove::LaserScan scan;
  };
  struct PendingFix {
    int64_t step;
    double stamp_s, x, y, sigma;
  };
  struct PendingDetection {
    int detector_id, target_id;
    double stamp_s, range_m, bearing_rad;
  };

  template <typename Message>
  uint16_t Schema() {
    const pb::Descriptor* descriptor = Message::descriptor();
    return writer_.AddSchema(descriptor->full_name(), "protobuf", FileDescriptorSetOf(descriptor));
  }

  uint16_t Channel(const std::string& topic, uint16_t schema) {
    auto [it, inserted] = channels_.try_emplace(topic, 0);
    if (inserted) it->second = writer_.AddChannel(schema, topic, "protobuf");
    return it->second;
  }
  uint16_t RobotChannel(int robot_id, const std::string& name, uint16_t schema) {
    return Channel("/robot_" + std::to_string(robot_id) + "/" + name, schema);
  }

  template <typename Message>
  void Put(uint16_t channel, uint64_t stamp_ns, const Message& message) {
    message.SerializeToString(&buffer_);
    writer_.Write(channel, stamp_ns, buffer_);
  }

  foxglove::SceneEntity* Entity(foxglove::SceneUpdate* update, int robot_id,
                                const std::string& what, uint64_t stamp_ns) {
    foxglove::SceneEntity* entity = update->add_entities();
    SetTime(entity->mutable_timestamp(), stamp_ns);
    entity->set_frame_id("world");
    entity->set_id("robot_" + std::to_string(robot_id) + "/" + what);
    return entity;  // lifetime 0: shown until replaced by the next update of this id
  }

  static void AddArrow(foxglove::SceneEntity* entity, double x, double y, double yaw, double r,
                       double g, double b) {
    auto* arrow = entity->add_arrows();
    SetPose(arrow->mutable_pose(), x, y, yaw);
    arrow->set_shaft_length(0.2);
    arrow->set_shaft_diameter(0.03);
    arrow->set_head_length(0.08);
    arrow->set_head_diameter(0.07);
    SetColor(arrow->mutable_color(), r, g, b, 1.0);
  }

  void WriteWalls() {
    foxglove::SceneUpdate update;
    foxglove::SceneEntity* entity = update.add_entities();
    SetTime(entity->mutable_timestamp(), kRecordingEpochNs);
    entity->set_frame_id("world");
    entity->set_id("arena/walls");
    auto* lines = entity->add_lines();
    lines->set_type(foxglove::LinePrimitive::LINE_LIST);
    SetPose(lines->mutable_pose(), 0.0, 0.0, 0.0);
    lines->set_thickness(0.03);
    SetColor(lines->mutable_color(), 0.15, 0.15, 0.15, 1.0);
    for (const auto& [a, b] : options_.walls) {
      for (const Eigen::Vector2d& point : {a, b}) {
        auto* p = lines->add_points();
        p->set_x(point.x());
        p->set_y(point.y());
        p->set_z(0.0);
      }
    }
    Put(Channel("/arena/walls", scene_schema_), kRecordingEpochNs, update);
  }

  // Scans and peer fixes are placed at the robot's true pose of their step, which may arrive
  // after the frame; they wait for it (or, at the end, take the latest truth known).
  void FlushScans(bool all = false) {
    const auto& recent = recent_truth_[options_.scan_robot_id];
    const auto truth_at = [&](int64_t step) -> const Truth* {
      const auto it = recent.find(step);
      if (it != recent.end()) return &it->second;
      return all && !recent.empty() ? &recent.rbegin()->second : nullptr;
    };
    for (auto it = pending_scans_.begin(); it != pending_scans_.end();) {
      const Truth* truth = truth_at(it->first);
      if (truth == nullptr) {
        if (!recent.empty() && it->first < recent.begin()->first) {
          it = pending_scans_.erase(it);  // its truth is long gone: never placed
          continue;
        }
        ++it;
        continue;
      }
      SetPose(it->second.scan.mutable_pose(), truth->x, truth->y, truth->theta);
      Put(RobotChannel(options_.scan_robot_id, "scan", scan_schema_), StampNs(it->second.stamp_s),
          it->second.scan);
      it = pending_scans_.erase(it);
    }
    for (auto it = pending_fixes_.begin(); it != pending_fixes_.end();) {
      const Truth* truth = truth_at(it->step);
      if (truth == nullptr) {
        ++it;
        continue;
      }
      WritePeerFix(*it, *truth);
      it = pending_fixes_.erase(it);
    }
  }

  // Draws every settled step: older than `newest_step` by kDetectionSettleSteps. A detection
  // whose detector's truth of that step is not known (long gone) is not drawn.
  void FlushDetections(int64_t newest_step) {
    while (!pending_detections_.empty() &&
           (newest_step == std::numeric_limits<int64_t>::max() ||
            pending_detections_.begin()->first + kDetectionSettleSteps <= newest_step)) {
      const auto& [step, detections] = *pending_detections_.begin();
      WriteDetections(step, detections);
      pending_detections_.erase(pending_detections_.begin());
    }
  }

  void WriteDetections(int64_t step, const std::vector<PendingDetection>& detections) {
    const uint64_t stamp = StampNs(detections.front().stamp_s);
    foxglove::SceneUpdate update;
    foxglove::SceneEntity* entity = update.add_entities();
    SetTime(entity->mutable_timestamp(), stamp);
    entity->set_frame_id("world");
    entity->set_id("peer_detections");
    entity->mutable_lifetime()->set_nanos(kDetectionLifetimeNs);
    auto* lines = entity->add_lines();
    lines->set_type(foxglove::LinePrimitive::LINE_LIST);
    SetPose(lines->mutable_pose(), 0.0, 0.0, 0.0);
    lines->set_thickness(0.015);
    SetColor(lines->mutable_color(), 0.9, 0.2, 0.7, 0.8);
    for (const PendingDetection& d : detections) {
      const auto robot = recent_truth_.find(d.detector_id);
      if (robot == recent_truth_.end()) continue;
      const auto truth = robot->second.find(step);
      if (truth == robot->second.end()) continue;
      const Truth& from = truth->second;
      const double heading = from.theta + d.bearing_rad;
      for (const auto& [x, y] :
           {std::pair{from.x, from.y}, std::pair{from.x + d.range_m * std::cos(heading),
                                                 from.y + d.range_m * std::sin(heading)}}) {
        auto* p = lines->add_points();
        p->set_x(x);
        p->set_y(y);
        p->set_z(0.04);
      }
    }
    if (lines->points_size() == 0) return;
    Put(Channel("/peer_detections", scene_schema_), stamp, update);
  }

  void WritePeerFix(const PendingFix& fix, const Truth& me) {
    const uint64_t stamp = StampNs(fix.stamp_s);
    foxglove::SceneUpdate update;
    foxglove::SceneEntity* entity = Entity(&update, options_.scan_robot_id, "peer_fix", stamp);
    entity->mutable_lifetime()->set_seconds(2);
    auto* lines = entity->add_lines();
    lines->set_type(foxglove::LinePrimitive::LINE_LIST);
    SetPose(lines->mutable_pose(), 0.0, 0.0, 0.0);
    lines->set_thickness(0.02);
    SetColor(lines->mutable_color(), 1.0, 0.5, 0.0, 0.9);
    for (const auto& [robot_id, recent] : recent_truth_) {
      if (robot_id == options_.scan_robot_id || recent.empty()) continue;
      const Truth& peer = recent.rbegin()->second;
      for (const auto& [x, y] : {std::pair{me.x, me.y}, std::pair{peer.x, peer.y}}) {
        auto* p = lines->add_points();
        p->set_x(x);
        p->set_y(y);
        p->set_z(0.05);
      }
    }
    auto* point = entity->add_spheres();
    SetPose(point->mutable_pose(), fix.x, fix.y, 0.0);
    const double diameter = std::max(0.05, 4.0 * fix.sigma);
    point->mutable_size()->set_x(diameter);
    point->mutable_size()->set_y(diameter);
    point->mutable_size()->set_z(diameter);
    SetColor(point->mutable_color(), 1.0, 0.5, 0.0, 0.9);
    Put(RobotChannel(options_.scan_robot_id, "peer_fix", scene_schema_), stamp, update);
  }

  RecorderOptions options_;
  const ErrorTracker* tracker_;
  mcap::Writer writer_;
  uint16_t scene_schema_ = 0, grid_schema_ = 0, scan_schema_ = 0, error_schema_ = 0;
  std::map<std::string, uint16_t> channels_;
  std::map<int, std::map<int64_t, Truth>> recent_truth_;
  std::map<int64_t, PendingScan> pending_scans_;
  std::vector<PendingFix> pending_fixes_;
  std::map<int64_t, std::vector<PendingDetection>> pending_detections_;  // by step
  std::map<int, double> last_map_s_;                                   // sim s, per robot
  std::map<int, std::pair<uint64_t, foxglove::Grid>> unrecorded_maps_;  // latest, per robot
  size_t rows_recorded_ = 0;
  std::string buffer_;
};

std::unique_ptr<Recorder> Recorder::Open(const RecorderOptions& options,
                                         const ErrorTracker* tracker, std::string* error) {
  auto impl = std::make_unique<Impl>(options, tracker);
  if (std::string failure = impl->Open(); !failure.empty()) {
    *error = failure;
    return nullptr;
  }
  return std::unique_ptr<Recorder>(new Recorder(std::move(impl)));
}

Recorder::Recorder(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Recorder::~Recorder() = default;
void Recorder::OnTruth(const TruthSample& truth) { impl_->OnTruth(truth); }
void Recorder::OnEstimate(const EstimateSample& estimate) { impl_->OnEstimate(estimate); }
void Recorder::OnMap(const MapSample& map) { impl_->OnMap(map); }
void Recorder::OnSensorFrame(const SensorSample& frame) { impl_->OnSensorFrame(frame); }
void Recorder::OnPeerDetection(const DetectionSample& detection) {
  impl_->OnPeerDetection(detection);
}
void Recorder::OnErrorRows(const std::vector<ErrorRow>& rows) { impl_->OnErrorRows(rows); }
std::string Recorder::Close() { return impl_->Close(); }
uint64_t Recorder::message_count() const { return impl_->writer().statistics().message_count; }
uint64_t Recorder::bytes_written() const { return impl_->writer().bytes_written(); }

}  // namespace swarm::monitor
