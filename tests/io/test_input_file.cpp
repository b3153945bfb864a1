// Bounded input reads (input_file.hpp): a file whole; a directory, a missing file and a file or
// device beyond the limit refused with the parameter named. The witness for the limit is
// /dev/zero, which never ends: the read must stop at the limit, not at the end.
#include "biped7/io/input_file.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "biped7/core/error.hpp"

namespace biped7 {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::string error_of(const std::string& path, std::size_t limit = max_input_bytes) {
  try {
    read_input_file(path, "--config", limit);
  } catch (const Error& e) {
    EXPECT_EQ(e.parameter(), "--config");
    return e.what();
  }
  ADD_FAILURE() << path << " was read";
  return "";
}

TEST(InputFile, ReadsTheWholeFileUpToItsLimit) {
  const fs::path path = fs::temp_directory_path() / "biped7_test_input_file.yaml";
  const std::string text(70000, 'x');  // more than one read buffer
  { std::ofstream(path) << text; }
  EXPECT_EQ(read_input_file(path.string(), "--config"), text);
  EXPECT_EQ(read_input_file(path.string(), "--config", text.size()), text);  // exactly the limit
  EXPECT_THAT(error_of(path.string(), text.size() - 1), HasSubstr("is larger than an input may be"));
  fs::remove(path);
}

TEST(InputFile, ADirectoryAMissingFileAndAnEndlessDeviceAreRefused) {
  EXPECT_THAT(error_of(fs::temp_directory_path().string()), HasSubstr("is a directory, must name a file"));
  EXPECT_THAT(error_of("/nonexistent/gait.yaml"),
              HasSubstr("--config = /nonexistent/gait.yaml: cannot open the file for reading: No such file"));
  EXPECT_EQ(error_of("/dev/zero", std::size_t(1) << 20), "--config = /dev/zero is larger than an input may be (1 MiB)");
}

}  // namespace
}  // namespace biped7
