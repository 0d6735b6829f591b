#include "ekfslam/io/pose_covariance_file.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "ekfslam/core/error.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

Mat6 sample_covariance(int i) {
  Mat6 A;
  for (Eigen::Index r = 0; r < 6; ++r) {
    for (Eigen::Index c = 0; c < 6; ++c) {
      A(r, c) = std::sin(1.0 + i + 7.0 * static_cast<double>(r) + static_cast<double>(c)) / 3.0;
    }
  }
  return A * A.transpose();
}

TEST(PoseCovarianceFile, WriteThenReadIsLossless) {
  test::ScratchDir dir("pose_covariance");
  PoseCovariances written;
  for (int i = 0; i < 3; ++i) {
    written.push_back({1305031102.175304 + i / 30.0, sample_covariance(i)});
  }
  write_pose_covariances(dir.path() / "cov.txt", written);
  const PoseCovariances read = read_pose_covariances(dir.path() / "cov.txt");
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    EXPECT_EQ(read[i].timestamp, written[i].timestamp);
    EXPECT_EQ(read[i].covariance, written[i].covariance);
  }
}

TEST(PoseCovarianceFile, ALineIsTheUpperTriangleRowByRow) {
  std::ostringstream line;
  line << "# comment\n2.5";
  for (int k = 1; k <= 21; ++k) {
    line << ' ' << k;
  }
  std::istringstream in(line.str() + "\n");
  const PoseCovariances read = parse_pose_covariances(in, "mem");
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].timestamp, 2.5);
  const Mat6& C = read[0].covariance;
  EXPECT_EQ(C(0, 0), 1.0);
  EXPECT_EQ(C(0, 5), 6.0);
  EXPECT_EQ(C(1, 1), 7.0);  // row 1 starts at the diagonal
  EXPECT_EQ(C(5, 5), 21.0);
  EXPECT_EQ(C(3, 1), C(1, 3));
}

void expect_parse_error(const std::string& text, const std::string& location,
                        const std::string& word) {
  std::istringstream in(text);
  try {
    parse_pose_covariances(in, "cov.txt");
    FAIL() << "no InputError for: " << text;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(location), std::string::npos) << message;
    EXPECT_NE(message.find(word), std::string::npos) << message;
  }
}

TEST(PoseCovarianceFile, MalformedLinesNameFileAndLine) {
  const std::string ones = " 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1";
  expect_parse_error("0" + ones + "\n1 2 3\n", "cov.txt:2", "22 fields");
  expect_parse_error("\n0" + ones + " 5\n", "cov.txt:2", "22 fields");
  expect_parse_error("0 x 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n", "cov.txt:1", "'x'");
  expect_parse_error("0 1 0 0 0 0 0 1 0 0 0 0 1 0 0 0 1 0 0 1 0 inf\n", "cov.txt:1", "finite");
  expect_parse_error("0 1 0 0 0 0 0 -1 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n", "cov.txt:1", "negative");
}

TEST(PoseCovarianceFile, MissingFileNamesIt) {
  try {
    read_pose_covariances("/nonexistent/ekfslam/cov.txt");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/ekfslam/cov.txt"), std::string::npos);
  }
  EXPECT_THROW(write_pose_covariances("/nonexistent/ekfslam/out.txt", {}), InputError);
}

}  // namespace
}  // namespace ekfslam::io
