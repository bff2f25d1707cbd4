#include "common/datasets/mrclam_dataset.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>
#include <string_view>

namespace swarm::datasets {
namespace {

// One data line of a file: its number (1-based, as an editor shows it) and its fields.
struct Row {
  int line = 0;
  std::vector<std::string_view> fields;
};

// Splits `text` into data rows: line ends LF or CRLF, '#' lines and blank lines skipped,
// fields separated by runs of spaces and tabs.
std::vector<Row> DataRows(std::string_view text) {
  std::vector<Row> rows;
  int line_number = 0;
  size_t begin = 0;
  while (begin < text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    begin = end + 1;
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    Row row{line_number, {}};
    size_t at = 0;
    while (at < line.size()) {
      const size_t start = line.find_first_not_of(" \t", at);
      if (start == std::string_view::npos) break;
      size_t stop = line.find_first_of(" \t", start);
      if (stop == std::string_view::npos) stop = line.size();
      row.fields.push_back(line.substr(start, stop - start));
      at = stop;
    }
    if (row.fields.empty() || row.fields.front().front() == '#') continue;
    rows.push_back(std::move(row));
  }
  return rows;
}

std::string At(const std::string& name, int line) { return name + ":" + std::to_string(line) + ": "; }

// Checks the field count; "" or the error.
std::string ExpectFields(const Row& row, size_t count, const std::string& name,
                         const char* layout) {
  if (row.fields.size() == count) return "";
  return At(name, row.line) + "expected " + std::to_string(count) + " fields (" + layout +
         "), found " + std::to_string(row.fields.size());
}

// Parses field `index` of `row` as a finite double; "" or the error naming `what`.
std::string ReadDouble(const Row& row, size_t index, const std::string& name, const char* what,
                       double* value) {
  const std::string_view field = row.fields[index];
  const char* last = field.data() + field.size();
  const auto [end, status] = std::from_chars(field.data(), last, *value);
  if (status != std::errc() || end != last) {
    return At(name, row.line) + what + " '" + std::string(field) + "' is not a number";
  }
  if (!std::isfinite(*value)) {
    return At(name, row.line) + what + " '" + std::string(field) + "' is not finite";
  }
  return "";
}

std::string ReadInt(const Row& row, size_t index, const std::string& name, const char* what,
                    int* value) {
  const std::string_view field = row.fields[index];
  const char* last = field.data() + field.size();
  const auto [end, status] = std::from_chars(field.data(), last, *value);
  if (status != std::errc() || end != last) {
    return At(name, row.line) + what + " '" + std::string(field) + "' is not an integer";
  }
  return "";
}

// Counts the rows of `samples` (in file order) whose time is before the previous row's, then
// sorts them stably by time.
template <typename Sample>
int SortByTime(std::vector<Sample>* samples) {
  int out_of_order = 0;
  for (size_t i = 1; i < samples->size(); ++i) {
    if ((*samples)[i].t_s < (*samples)[i - 1].t_s) ++out_of_order;
  }
  if (out_of_order > 0) {
    std::stable_sort(samples->begin(), samples->end(),
                     [](const Sample& a, const Sample& b) { return a.t_s < b.t_s; });
  }
  return out_of_order;
}

// Reads the whole file at `path`; false when it cannot be opened or read.
bool ReadFile(const std::filesystem::path& path, std::string* text) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return false;
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return false;
  *text = std::move(buffer).str();
  return true;
}

}  // namespace

int RobotLog::unknown_barcode_count() const {
  int count = 0;
  for (const auto& [barcode, n] : unknown_barcodes) count += n;
  return count;
}

const RobotLog* MrclamDataset::robot(int subject) const {
  for (const RobotLog& log : robots) {
    if (log.subject == subject) return &log;
  }
  return nullptr;
}

const LandmarkSurvey* MrclamDataset::landmark(int subject) const {
  for (const LandmarkSurvey& survey : landmarks) {
    if (survey.subject == subject) return &survey;
  }
  return nullptr;
}

double MrclamDataset::start_time_s() const {
  double start = std::numeric_limits<double>::infinity();
  for (const RobotLog& log : robots) {
    if (!log.odometry.empty()) start = std::min(start, log.odometry.front().t_s);
    if (!log.measurements.empty()) start = std::min(start, log.measurements.front().t_s);
    if (!log.truth.empty()) start = std::min(start, log.truth.front().t_s);
  }
  return start;
}

std::string ParseOdometry(const std::string& text, const std::string& name,
                          std::vector<OdometrySample>* out, int* out_of_order) {
  out->clear();
  for (const Row& row : DataRows(text)) {
    OdometrySample s;
    std::string error = ExpectFields(row, 3, name, "time, forward velocity, angular velocity");
    if (error.empty()) error = ReadDouble(row, 0, name, "time", &s.t_s);
    if (error.empty()) error = ReadDouble(row, 1, name, "forward velocity", &s.v_mps);
    if (error.empty()) error = ReadDouble(row, 2, name, "angular velocity", &s.w_radps);
    if (!error.empty()) return error;
    out->push_back(s);
  }
  *out_of_order = SortByTime(out);
  return "";
}

std::string ParseTruth(const std::string& text, const std::string& name,
                       std::vector<TruthSample>* out, int* out_of_order) {
  out->clear();
  for (const Row& row : DataRows(text)) {
    TruthSample s;
    std::string error = ExpectFields(row, 4, name, "time, x, y, orientation");
    if (error.empty()) error = ReadDouble(row, 0, name, "time", &s.t_s);
    if (error.empty()) error = ReadDouble(row, 1, name, "x", &s.x_m);
    if (error.empty()) error = ReadDouble(row, 2, name, "y", &s.y_m);
    if (error.empty()) error = ReadDouble(row, 3, name, "orientation", &s.theta_rad);
    if (!error.empty()) return error;
    out->push_back(s);
  }
  *out_of_order = SortByTime(out);
  return "";
}

std::string ParseMeasurements(const std::string& text, const std::string& name,
                              const std::map<int, int>& subject_by_barcode,
                              std::vector<MeasurementSample>* out,
                              std::map<int, int>* unknown_barcodes, int* out_of_order) {
  out->clear();
  unknown_barcodes->clear();
  for (const Row& row : DataRows(text)) {
    MeasurementSample s;
    std::string error = ExpectFields(row, 4, name, "time, barcode, range, bearing");
    if (error.empty()) error = ReadDouble(row, 0, name, "time", &s.t_s);
    if (error.empty()) error = ReadInt(row, 1, name, "barcode", &s.barcode);
    if (error.empty()) error = ReadDouble(row, 2, name, "range", &s.range_m);
    if (error.empty()) error = ReadDouble(row, 3, name, "bearing", &s.bearing_rad);
    if (error.empty() && s.range_m <= 0.0) {
      error = At(name, row.line) + "range " + std::string(row.fields[2]) + " is not positive";
    }
    if (!error.empty()) return error;
    const auto found = subject_by_barcode.find(s.barcode);
    if (found == subject_by_barcode.end()) {
      ++(*unknown_barcodes)[s.barcode];
      continue;
    }
    s.subject = found->second;
    out->push_back(s);
  }
  *out_of_order = SortByTime(out);
  return "";
}

std::string ParseLandmarks(const std::string& text, const std::string& name,
                           std::vector<LandmarkSurvey>* out) {
  out->clear();
  std::set<int> seen;
  for (const Row& row : DataRows(text)) {
    LandmarkSurvey s;
    std::string error = ExpectFields(row, 5, name, "subject, x, y, x std-dev, y std-dev");
    if (error.empty()) error = ReadInt(row, 0, name, "subject", &s.subject);
    if (error.empty()) error = ReadDouble(row, 1, name, "x", &s.x_m);
    if (error.empty()) error = ReadDouble(row, 2, name, "y", &s.y_m);
    if (error.empty()) error = ReadDouble(row, 3, name, "x std-dev", &s.sigma_x_m);
    if (error.empty()) error = ReadDouble(row, 4, name, "y std-dev", &s.sigma_y_m);
    if (error.empty() && (s.sigma_x_m < 0.0 || s.sigma_y_m < 0.0)) {
      error = At(name, row.line) + "a std-dev is negative";
    }
    if (error.empty() && !seen.insert(s.subject).second) {
      error = At(name, row.line) + "subject " + std::to_string(s.subject) + " listed twice";
    }
    if (!error.empty()) return error;
    out->push_back(s);
  }
  if (out->empty()) return name + ": no landmark rows";
  std::sort(out->begin(), out->end(),
            [](const LandmarkSurvey& a, const LandmarkSurvey& b) { return a.subject < b.subject; });
  return "";
}

std::string ParseBarcodes(const std::string& text, const std::string& name,
                          std::map<int, int>* subject_by_barcode,
                          std::map<int, int>* barcode_by_subject) {
  subject_by_barcode->clear();
  barcode_by_subject->clear();
  for (const Row& row : DataRows(text)) {
    int subject = 0;
    int barcode = 0;
    std::string error = ExpectFields(row, 2, name, "subject, barcode");
    if (error.empty()) error = ReadInt(row, 0, name, "subject", &subject);
    if (error.empty()) error = ReadInt(row, 1, name, "barcode", &barcode);
    if (error.empty() && !barcode_by_subject->emplace(subject, barcode).second) {
      error = At(name, row.line) + "subject " + std::to_string(subject) + " listed twice";
    }
    if (error.empty() && !subject_by_barcode->emplace(barcode, subject).second) {
      error = At(name, row.line) + "barcode " + std::to_string(barcode) + " listed twice";
    }
    if (!error.empty()) return error;
  }
  if (subject_by_barcode->empty()) return name + ": no barcode rows";
  return "";
}

MrclamLoadResult LoadMrclamDataset(const std::string& path) {
  namespace fs = std::filesystem;
  MrclamLoadResult result;
  std::error_code ec;
  if (!fs::is_directory(path, ec)) {
    result.error = path + ": not a folder (expected an unpacked MRCLAM_DatasetN folder)";
    return result;
  }
  const fs::path folder(path);
  std::string text;
  // Reads `file` of the folder into `text`; false (with the error set) when it cannot.
  auto read = [&](const std::string& file) {
    if (ReadFile(folder / file, &text)) return true;
    result.error = (folder / file).string() + ": cannot read (is this an MR.CLAM dataset folder?)";
    return false;
  };

  MrclamDataset dataset;
  dataset.folder = path;
  if (!read("Barcodes.dat")) return result;
  result.error = ParseBarcodes(text, (folder / "Barcodes.dat").string(),
                               &dataset.subject_by_barcode, &dataset.barcode_by_subject);
  if (!result.error.empty()) return result;
  if (!read("Landmark_Groundtruth.dat")) return result;
  const std::string landmarks_name = (folder / "Landmark_Groundtruth.dat").string();
  result.error = ParseLandmarks(text, landmarks_name, &dataset.landmarks);
  if (!result.error.empty()) return result;
  for (const LandmarkSurvey& survey : dataset.landmarks) {
    if (!dataset.barcode_by_subject.contains(survey.subject)) {
      result.error = landmarks_name + ": landmark subject " + std::to_string(survey.subject) +
                     " has no row in Barcodes.dat";
      return result;
    }
  }

  for (const auto& [subject, barcode] : dataset.barcode_by_subject) {
    if (dataset.landmark(subject) != nullptr) continue;
    RobotLog log;
    log.subject = subject;
    const std::string robot = "Robot" + std::to_string(subject);
    int out_of_order = 0;
    if (!read(robot + "_Odometry.dat")) return result;
    result.error = ParseOdometry(text, (folder / (robot + "_Odometry.dat")).string(),
                                 &log.odometry, &out_of_order);
    if (!result.error.empty()) return result;
    log.out_of_order_rows += out_of_order;
    if (!read(robot + "_Measurement.dat")) return result;
    result.error = ParseMeasurements(text, (folder / (robot + "_Measurement.dat")).string(),
                                     dataset.subject_by_barcode, &log.measurements,
                                     &log.unknown_barcodes, &out_of_order);
    if (!result.error.empty()) return result;
    log.out_of_order_rows += out_of_order;
    if (!read(robot + "_Groundtruth.dat")) return result;
    result.error = ParseTruth(text, (folder / (robot + "_Groundtruth.dat")).string(), &log.truth,
                              &out_of_order);
    if (!result.error.empty()) return result;
    log.out_of_order_rows += out_of_order;
    dataset.robots.push_back(std::move(log));
  }
  if (dataset.robots.empty()) {
    result.error = (folder / "Barcodes.dat").string() +
                   ": every subject is a landmark, no robot (Landmark_Groundtruth.dat lists them all)";
    return result;
  }
  result.dataset = std::move(dataset);
  return result;
}

}  // namespace swarm::datasets
