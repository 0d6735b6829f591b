#include <gtest/gtest.h>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/dataset.hpp"
#include "io_fixtures.hpp"
#include "support/test_data.hpp"

namespace ekfslam::io {
namespace {

namespace fs = std::filesystem;

std::string open_error(const fs::path& path, const DatasetOptions& options = {}) {
  try {
    open_dataset(path, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

void expect_lists_formats(const std::string& message) {
  for (const std::string& name : dataset_format_names()) {
    EXPECT_NE(message.find(name), std::string::npos) << message;
  }
}

TEST(DatasetFormat, NamesRoundTrip) {
  ASSERT_EQ(dataset_format_names().size(), 3u);
  for (const std::string& name : dataset_format_names()) {
    const auto format = parse_dataset_format(name);
    ASSERT_TRUE(format) << name;
    EXPECT_EQ(to_string(*format), name);
  }
  EXPECT_EQ(parse_dataset_format("tof-folder"), DatasetFormat::tof_folder);
  EXPECT_FALSE(parse_dataset_format("kitti"));
}

TEST(OpenDataset, NonexistentPath) {
  const std::string message = open_error("/nonexistent/ekfslam/dataset");
  EXPECT_NE(message.find("/nonexistent/ekfslam/dataset"), std::string::npos) << message;
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
  expect_lists_formats(message);
}

TEST(OpenDataset, FileInsteadOfFolder) {
  test::ScratchDir dir("open_file");
  test::write_text(dir.path() / "rgb.txt", "0 a.png\n");
  const std::string message = open_error(dir.path() / "rgb.txt");
  EXPECT_NE(message.find("is a file, not a folder"), std::string::npos) << message;
}

TEST(OpenDataset, UnknownFolderListsKnownFormats) {
  test::ScratchDir dir("open_unknown");
  test::write_text(dir.path() / "notes.txt", "hello\n");
  const std::string message = open_error(dir.path());
  EXPECT_NE(message.find(dir.path().string()), std::string::npos) << message;
  EXPECT_NE(message.find("no dataset of a known format"), std::string::npos) << message;
  expect_lists_formats(message);
}

TEST(OpenDataset, ForcedFormatOverridesDetection) {
  test::ScratchDir dir("open_forced");
  test::write_tum_fixture(dir.path(), 1, 8, 6);
  DatasetOptions options;
  options.format = DatasetFormat::sr4000;
  EXPECT_NE(open_error(dir.path(), options).find(".dat"), std::string::npos);
  options.format = DatasetFormat::tof_folder;
  EXPECT_NE(open_error(dir.path(), options).find("frames.txt"), std::string::npos);
  options.format = DatasetFormat::tum;
  EXPECT_EQ(open_dataset(dir.path(), options)->format(), DatasetFormat::tum);
}

}  // namespace
}  // namespace ekfslam::io
