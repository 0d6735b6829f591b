// Every file of the fuzzing corpus (fuzz/corpus/<target>/) through its parser, with the
// normal compiler and no libFuzzer: each either parses or throws InputError / ConfigError.
// Files named valid_* must parse; crash_* files are inputs that once broke a parser.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "ekfslam/core/error.hpp"
#include "ekfslam/io/text_fields.hpp"
#include "fuzz/parser_inputs.hpp"

namespace ekfslam::fuzz {

// Test names and messages show a target by its name (found by argument-dependent lookup).
void PrintTo(const ParserTarget& target, std::ostream* os) {
  *os << target.name;
}

namespace {

namespace fs = std::filesystem;

const fs::path kCorpus = EKFSLAM_FUZZ_CORPUS_DIR;

std::vector<fs::path> corpus_files(const std::string& target) {
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kCorpus / target)) {
    if (entry.is_regular_file()) {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

enum class Outcome { parsed, input_error, config_error };

Outcome parse(const ParserTarget& target, const fs::path& file) {
  const std::optional<std::string> bytes = io::read_file_text(file);
  if (!bytes) {
    throw std::runtime_error("cannot read " + file.string());
  }
  try {
    target.parse(*bytes);
  } catch (const InputError&) {
    return Outcome::input_error;
  } catch (const ConfigError&) {
    return Outcome::config_error;
  }
  return Outcome::parsed;  // any other exception fails the test that called this
}

TEST(ParserCorpus, EveryTargetHasACorpusAndEveryCorpusATarget) {
  std::set<std::string> targets;
  for (const ParserTarget& target : parser_targets()) {
    targets.insert(target.name);
    EXPECT_TRUE(fs::is_directory(kCorpus / target.name)) << target.name;
  }
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    EXPECT_TRUE(targets.count(entry.path().filename().string()))
        << entry.path() << " has no parser target in fuzz/parser_inputs.cpp";
  }
  EXPECT_THROW(parser_target("no_such_parser"), std::invalid_argument);
}

class ParserCorpusTarget : public ::testing::TestWithParam<ParserTarget> {};

TEST_P(ParserCorpusTarget, EveryFileParsesOrThrowsAnInputOrConfigError) {
  const ParserTarget& target = GetParam();
  const std::vector<fs::path> files = corpus_files(target.name);
  std::size_t valid = 0, rejected = 0;
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.string());
    Outcome outcome = Outcome::parsed;
    EXPECT_NO_THROW(outcome = parse(target, file));
    if (file.filename().string().starts_with("valid_")) {
      EXPECT_EQ(outcome, Outcome::parsed);
      ++valid;
    }
    rejected += outcome != Outcome::parsed ? 1 : 0;
  }
  // A corpus that exercises both sides of the parser.
  EXPECT_GT(valid, 0u) << target.name;
  EXPECT_GT(rejected, 0u) << target.name;
}

INSTANTIATE_TEST_SUITE_P(AllTargets, ParserCorpusTarget, ::testing::ValuesIn(parser_targets()),
                         [](const ::testing::TestParamInfo<ParserTarget>& info) {
                           return std::string(info.param.name);
                         });

}  // namespace
}  // namespace ekfslam::fuzz
