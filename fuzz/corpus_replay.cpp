// A fuzz target's seed corpus (ISPH_FUZZ_CORPUS) through its entry point, one GoogleTest per file: the
// target's crash, leak and hang regressions in an ordinary build, without clang or libFuzzer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);

namespace {

namespace fs = std::filesystem;

std::vector<fs::path> corpus_files() {
  std::vector<fs::path> files;
  std::error_code error;
  for (const fs::directory_entry& entry : fs::directory_iterator(ISPH_FUZZ_CORPUS, error))
    if (entry.is_regular_file()) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

// A test name from a file name: letters, digits and '_' only.
std::string test_name(const testing::TestParamInfo<fs::path>& info) {
  std::string name = info.param.filename().string();
  std::replace_if(
      name.begin(), name.end(), [](unsigned char c) { return std::isalnum(c) == 0; }, '_');
  return name;
}

class SeedCorpus : public testing::TestWithParam<fs::path> {};

TEST_P(SeedCorpus, RunsThroughTheTarget) {
  std::ifstream in(GetParam(), std::ios::binary);
  ASSERT_TRUE(in) << "cannot read " << GetParam();
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  EXPECT_EQ(LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), 0);
}

INSTANTIATE_TEST_SUITE_P(ISPH_FUZZ_TARGET, SeedCorpus, testing::ValuesIn(corpus_files()), test_name);

TEST(ISPH_FUZZ_TARGET, SeedCorpusHoldsAFile) {
  EXPECT_FALSE(corpus_files().empty()) << "no seeds in " ISPH_FUZZ_CORPUS;
}

}  // namespace
