#include "common/datasets/mrclam_dataset.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace swarm::datasets {
namespace {

constexpr const char* kHeader =
    "# UTIAS Multi-Robot Cooperative Localization and Mapping Dataset\r\n"
    "# produced by someone\r\n"
    "# Data Format:\r\n"
    "# Time [s]    a    b\r\n";

TEST(MrclamParse, SkipsTheFourCommentLinesAndReadsCrlfTabsAndSpaces) {
  const std::string text = std::string(kHeader) +
                           "1248444187.156 \t  0.086 \t -0.398 \r\n"
                           "1248444187.186\t0.100\t0.000\r\n";
  std::vector<OdometrySample> samples;
  int out_of_order = -1;
  ASSERT_EQ(ParseOdometry(text, "Robot1_Odometry.dat", &samples, &out_of_order), "");
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[0].t_s, 1248444187.156);
  EXPECT_DOUBLE_EQ(samples[0].v_mps, 0.086);
  EXPECT_DOUBLE_EQ(samples[0].w_radps, -0.398);
  EXPECT_DOUBLE_EQ(samples[1].v_mps, 0.1);
  EXPECT_EQ(out_of_order, 0);
}

TEST(MrclamParse, ReadsLfOnlyFilesAndToleratesAMissingLastNewline) {
  const std::string text =
      "# a\n# b\n# c\n# d\n"
      "10.0 1.0 2.0 0.5\n"
      "10.5 1.5 2.5 -0.5";
  std::vector<TruthSample> samples;
  int out_of_order = -1;
  ASSERT_EQ(ParseTruth(text, "Robot1_Groundtruth.dat", &samples, &out_of_order), "");
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[1].t_s, 10.5);
  EXPECT_DOUBLE_EQ(samples[1].x_m, 1.5);
  EXPECT_DOUBLE_EQ(samples[1].y_m, 2.5);
  EXPECT_DOUBLE_EQ(samples[1].theta_rad, -0.5);
}

TEST(MrclamParse, BlankLinesAreSkippedButKeepTheLineCount) {
  const std::string text = std::string(kHeader) + "\r\n  \t \r\n1.0 0.1\r\n";
  std::vector<OdometrySample> samples;
  int out_of_order = 0;
  // The bad row is line 7 of the file: 4 comments, 2 blank lines.
  EXPECT_EQ(ParseOdometry(text, "R.dat", &samples, &out_of_order),
            "R.dat:7: expected 3 fields (time, forward velocity, angular velocity), found 2");
}

TEST(MrclamParse, MalformedNumberNamesFileLineAndField) {
  const std::string text = std::string(kHeader) + "1.0 0.1 0.2\r\n2.0 0.1x 0.2\r\n";
  std::vector<OdometrySample> samples;
  int out_of_order = 0;
  EXPECT_EQ(ParseOdometry(text, "Robot3_Odometry.dat", &samples, &out_of_order),
            "Robot3_Odometry.dat:6: forward velocity '0.1x' is not a number");
}

TEST(MrclamParse, NonFiniteValuesAreErrors) {
  const std::string text = std::string(kHeader) + "1.0 nan 0.2 0.0\r\n";
  std::vector<TruthSample> samples;
  int out_of_order = 0;
  EXPECT_EQ(ParseTruth(text, "T.dat", &samples, &out_of_order), "T.dat:5: x 'nan' is not finite");
}

TEST(MrclamParse, TooManyFieldsIsAnError) {
  const std::string text = std::string(kHeader) + "1.0 5 2.0 0.1 7\r\n";
  std::vector<MeasurementSample> samples;
  std::map<int, int> unknown;
  int out_of_order = 0;
  EXPECT_EQ(ParseMeasurements(text, "M.dat", {{5, 1}}, &samples, &unknown, &out_of_order),
            "M.dat:5: expected 4 fields (time, barcode, range, bearing), found 5");
}

TEST(MrclamParse, NonIntegerBarcodeAndNonPositiveRangeAreErrors) {
  std::vector<MeasurementSample> samples;
  std::map<int, int> unknown;
  int out_of_order = 0;
  EXPECT_EQ(ParseMeasurements(std::string(kHeader) + "1.0 5.5 2.0 0.1\r\n", "M.dat", {{5, 1}},
                              &samples, &unknown, &out_of_order),
            "M.dat:5: barcode '5.5' is not an integer");
  EXPECT_EQ(ParseMeasurements(std::string(kHeader) + "1.0 5 -2.0 0.1\r\n", "M.dat", {{5, 1}},
                              &samples, &unknown, &out_of_order),
            "M.dat:5: range -2.0 is not positive");
}

TEST(MrclamParse, UnknownBarcodesAreCountedAndLeftOut) {
  const std::string text = std::string(kHeader) +
                           "1.0  14  2.0  0.1\r\n"
                           "1.5  34  3.0  0.2\r\n"
                           "2.0  34  3.1  0.2\r\n"
                           "2.5  50  1.0  0.0\r\n"
                           "3.0  61  4.0 -0.3\r\n";
  std::vector<MeasurementSample> samples;
  std::map<int, int> unknown;
  int out_of_order = 0;
  ASSERT_EQ(ParseMeasurements(text, "M.dat", {{14, 2}, {61, 9}}, &samples, &unknown, &out_of_order),
            "");
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_EQ(samples[0].barcode, 14);
  EXPECT_EQ(samples[0].subject, 2);
  EXPECT_EQ(samples[1].subject, 9);
  EXPECT_DOUBLE_EQ(samples[1].bearing_rad, -0.3);
  EXPECT_EQ(unknown, (std::map<int, int>{{34, 2}, {50, 1}}));
}

TEST(MrclamParse, OutOfOrderRowsAreCountedAndSortedStably) {
  const std::string text = std::string(kHeader) + "2.0 0.1 0\r\n1.0 0.2 0\r\n1.0 0.3 0\r\n3.0 0.4 0\r\n";
  std::vector<OdometrySample> samples;
  int out_of_order = 0;
  ASSERT_EQ(ParseOdometry(text, "O.dat", &samples, &out_of_order), "");
  EXPECT_EQ(out_of_order, 1);
  ASSERT_EQ(samples.size(), 4u);
  EXPECT_DOUBLE_EQ(samples[0].v_mps, 0.2);
  EXPECT_DOUBLE_EQ(samples[1].v_mps, 0.3);
  EXPECT_DOUBLE_EQ(samples[2].v_mps, 0.1);
}

TEST(MrclamParse, BarcodesMapBothWaysAndRefuseDuplicates) {
  std::map<int, int> by_barcode;
  std::map<int, int> by_subject;
  ASSERT_EQ(ParseBarcodes(std::string(kHeader) + "  1 \t   5 \r\n  2 \t  14 \r\n", "B.dat",
                          &by_barcode, &by_subject),
            "");
  EXPECT_EQ(by_barcode.at(14), 2);
  EXPECT_EQ(by_subject.at(1), 5);
  EXPECT_EQ(ParseBarcodes(std::string(kHeader) + "1 5\r\n2 5\r\n", "B.dat", &by_barcode,
                          &by_subject),
            "B.dat:6: barcode 5 listed twice");
  EXPECT_EQ(ParseBarcodes(kHeader, "B.dat", &by_barcode, &by_subject), "B.dat: no barcode rows");
}

TEST(MrclamParse, LandmarksReadSigmasAndRefuseNegativeOnes) {
  std::vector<LandmarkSurvey> landmarks;
  ASSERT_EQ(ParseLandmarks(std::string(kHeader) + "  7 \t 0.68 \t -4.44 \t 0.00005 \t 0.00026 \r\n"
                                                  "  6 \t 0.58 \t -4.28 \t 0.00004 \t 0.00027 \r\n",
                           "L.dat", &landmarks),
            "");
  ASSERT_EQ(landmarks.size(), 2u);
  EXPECT_EQ(landmarks[0].subject, 6);  // sorted by subject
  EXPECT_DOUBLE_EQ(landmarks[1].y_m, -4.44);
  EXPECT_DOUBLE_EQ(landmarks[1].sigma_y_m, 0.00026);
  EXPECT_EQ(ParseLandmarks(std::string(kHeader) + "6 0.5 0.5 -0.1 0.1\r\n", "L.dat", &landmarks),
            "L.dat:5: a std-dev is negative");
}

// A folder with one robot (subject 1) and one landmark (subject 2), in a fresh temp folder.
class MrclamFolder : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = std::filesystem::temp_directory_path() /
              ("mrclam_test_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(folder_);
    Write("Barcodes.dat", std::string(kHeader) + "  1 \t   5 \r\n  2 \t  14 \r\n");
    Write("Landmark_Groundtruth.dat", std::string(kHeader) + "  2 \t 1.0 \t 2.0 \t 0.001 \t 0.002 \r\n");
    Write("Robot1_Odometry.dat", std::string(kHeader) + "10.0 \t 0.1 \t 0.0 \r\n");
    Write("Robot1_Measurement.dat", std::string(kHeader) + "11.0 \t 14 \t 2.0 \t 0.1 \r\n"
                                                           "11.0 \t 43 \t 2.0 \t 0.1 \r\n");
    Write("Robot1_Groundtruth.dat", std::string(kHeader) + "9.5 \t 0.0 \t 0.0 \t 0.0 \r\n");
  }
  void TearDown() override { std::filesystem::remove_all(folder_); }
  void Write(const std::string& file, const std::string& text) {
    std::ofstream(folder_ / file, std::ios::binary) << text;
  }
  std::filesystem::path folder_;
};

TEST_F(MrclamFolder, LoadsRobotsLandmarksAndBarcodes) {
  const MrclamLoadResult result = LoadMrclamDataset(folder_.string());
  ASSERT_TRUE(result.dataset.has_value()) << result.error;
  const MrclamDataset& dataset = *result.dataset;
  ASSERT_EQ(dataset.robots.size(), 1u);
  EXPECT_EQ(dataset.robots[0].subject, 1);
  EXPECT_EQ(dataset.robots[0].odometry.size(), 1u);
  ASSERT_EQ(dataset.robots[0].measurements.size(), 1u);
  EXPECT_EQ(dataset.robots[0].measurements[0].subject, 2);
  EXPECT_EQ(dataset.robots[0].unknown_barcode_count(), 1);
  ASSERT_NE(dataset.landmark(2), nullptr);
  EXPECT_DOUBLE_EQ(dataset.landmark(2)->sigma_y_m, 0.002);
  EXPECT_EQ(dataset.landmark(1), nullptr);
  EXPECT_NE(dataset.robot(1), nullptr);
  EXPECT_DOUBLE_EQ(dataset.start_time_s(), 9.5);
}

TEST_F(MrclamFolder, MissingRobotFileNamesIt) {
  std::filesystem::remove(folder_ / "Robot1_Groundtruth.dat");
  const MrclamLoadResult result = LoadMrclamDataset(folder_.string());
  EXPECT_FALSE(result.dataset.has_value());
  EXPECT_EQ(result.error, (folder_ / "Robot1_Groundtruth.dat").string() +
                              ": cannot read (is this an MR.CLAM dataset folder?)");
}

TEST_F(MrclamFolder, MalformedLineInAFolderNamesItsPathAndLine) {
  Write("Robot1_Odometry.dat", std::string(kHeader) + "10.0 \t 0.1 \t 0.0 \r\n10.1 \t 0.1\r\n");
  const MrclamLoadResult result = LoadMrclamDataset(folder_.string());
  EXPECT_FALSE(result.dataset.has_value());
  EXPECT_EQ(result.error.rfind((folder_ / "Robot1_Odometry.dat").string() + ":6: expected 3", 0),
            0u)
      << result.error;
}

TEST(MrclamLoad, NotAFolderIsOneLineError) {
  const MrclamLoadResult result = LoadMrclamDataset("/nonexistent/MRCLAM_Dataset6");
  EXPECT_FALSE(result.dataset.has_value());
  EXPECT_EQ(result.error,
            "/nonexistent/MRCLAM_Dataset6: not a folder (expected an unpacked MRCLAM_DatasetN folder)");
}

}  // namespace
}  // namespace swarm::datasets
