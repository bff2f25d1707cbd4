#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarm::datasets {

// The UTIAS Multi-Robot Cooperative Localization and Mapping dataset (MR.CLAM, datasets 1-9,
// one format): a folder of whitespace-separated text files, each with '#' comment lines at the
// top, CRLF or LF line ends, fields separated by tabs and spaces. Subjects are numbered: the
// robots are the subjects of Barcodes.dat that are not in Landmark_Groundtruth.dat (1-5 in the
// published sets), the landmarks the others. Cameras read barcodes, not subjects.
//
// Times are the dataset's own Unix seconds (the robots' clocks; the files are not re-stamped).
// World frame: the Vicon frame, x, y [m], heading CCW from +x [rad].

// RobotN_Odometry.dat: the commanded (not measured) velocities, about 67 Hz.
struct OdometrySample {
  double t_s = 0;
  double v_mps = 0;    // forward velocity
  double w_radps = 0;  // angular velocity, CCW positive
};

// RobotN_Measurement.dat: one barcode read by the robot's camera.
struct MeasurementSample {
  double t_s = 0;
  int barcode = 0;
  int subject = 0;  // from Barcodes.dat; the parser keeps only measurements of known barcodes
  double range_m = 0;      // > 0
  double bearing_rad = 0;  // in the robot's frame, CCW from its heading
};

// RobotN_Groundtruth.dat: Vicon pose, about 100 Hz.
struct TruthSample {
  double t_s = 0;
  double x_m = 0;
  double y_m = 0;
  double theta_rad = 0;
};

// Landmark_Groundtruth.dat: a surveyed landmark and the survey's standard deviations.
struct LandmarkSurvey {
  int subject = 0;
  double x_m = 0;
  double y_m = 0;
  double sigma_x_m = 0;  // >= 0
  double sigma_y_m = 0;  // >= 0
};

struct RobotLog {
  int subject = 0;
  std::vector<OdometrySample> odometry;
  std::vector<MeasurementSample> measurements;
  std::vector<TruthSample> truth;
  // Measurements whose barcode is in no Barcodes.dat row (misreads): counted per barcode and
  // left out of `measurements`.
  std::map<int, int> unknown_barcodes;
  // Rows of the three files whose time was earlier than the row before; the vectors are
  // stably sorted by time, so these rows moved.
  int out_of_order_rows = 0;

  int unknown_barcode_count() const;
};

struct MrclamDataset {
  std::string folder;
  std::vector<RobotLog> robots;  // ascending subject
  std::vector<LandmarkSurvey> landmarks;  // ascending subject
  std::map<int, int> subject_by_barcode;
  std::map<int, int> barcode_by_subject;

  // nullptr when `subject` is not a robot / not a landmark.
  const RobotLog* robot(int subject) const;
  const LandmarkSurvey* landmark(int subject) const;
  // Earliest time stamp in any robot file (odometry, measurement or truth).
  double start_time_s() const;
};

struct MrclamLoadResult {
  std::optional<MrclamDataset> dataset;
  // One line, "<file>:<line>: <what is wrong>" (or "<file>: ..." for a file-level problem),
  // when `dataset` is empty.
  std::string error;
};

// Reads the dataset in folder `path` (the unpacked MRCLAM_DatasetN folder). Strict: a line
// with the wrong number of fields, a field that is not a number, a non-finite value, a
// non-positive range, a negative survey sigma, a duplicate subject or barcode, or a missing file
// is an error naming file and line. Unknown barcodes and out-of-order rows are counted.
MrclamLoadResult LoadMrclamDataset(const std::string& path);

// The parsers of single files, `name` naming the file in errors. Each fills `out` and returns ""
// or the error line.
std::string ParseOdometry(const std::string& text, const std::string& name,
                          std::vector<OdometrySample>* out, int* out_of_order);
std::string ParseTruth(const std::string& text, const std::string& name,
                       std::vector<TruthSample>* out, int* out_of_order);
// `subject_by_barcode` resolves barcodes; unknown ones go to `unknown_barcodes`.
std::string ParseMeasurements(const std::string& text, const std::string& name,
                              const std::map<int, int>& subject_by_barcode,
                              std::vector<MeasurementSample>* out,
                              std::map<int, int>* unknown_barcodes, int* out_of_order);
std::string ParseLandmarks(const std::string& text, const std::string& name,
                           std::vector<LandmarkSurvey>* out);
std::string ParseBarcodes(const std::string& text, const std::string& name,
                          std::map<int, int>* subject_by_barcode,
                          std::map<int, int>* barcode_by_subject);

}  // namespace swarm::datasets
