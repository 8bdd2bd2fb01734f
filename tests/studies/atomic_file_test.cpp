// AtomicFile and the study outputs built on it: a file is complete or absent, never
// truncated, when the writer finishes, throws, or the process is interrupted (SIGINT).

#include "escape/core/atomic_file.hpp"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <stdexcept>
#include <string>

#include "study_output.hpp"

namespace escape::studies {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("escape_atomic_" + std::to_string(getpid()));
  fs::create_directories(dir);
  fs::remove_all(dir / name);
  return dir / name;
}

std::string read(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The files in dir other than `names` (a temporary file left behind would be one).
int others(const fs::path& dir, std::initializer_list<const char*> names) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    bool listed = false;
    for (const char* name : names) listed = listed || entry.path().filename() == name;
    count += listed ? 0 : 1;
  }
  return count;
}

TEST(AtomicFile, AppearsCompleteOnlyWhenCommitted) {
  const fs::path path = scratch("a.txt");
  {
    AtomicFile file(path);
    file.stream() << "first\n";
    EXPECT_FALSE(fs::exists(path));  // nothing visible while writing
    EXPECT_TRUE(fs::exists(file.partial_path()));
    file.stream() << "second\n";
  }
  EXPECT_EQ(read(path), "first\nsecond\n");
  EXPECT_EQ(others(path.parent_path(), {"a.txt"}), 0);
}

TEST(AtomicFile, TwoWritersOfOnePathNeverShareATemporaryFile) {
  const fs::path path = scratch("shared.txt");
  AtomicFile first(path);
  AtomicFile second(path);
  EXPECT_NE(first.partial_path(), second.partial_path());
  EXPECT_EQ(first.partial_path().parent_path(), path.parent_path());
  first.stream() << "first\n";
  second.stream() << "second\n";
  first.commit();
  EXPECT_EQ(read(path), "first\n");
  second.commit();
  EXPECT_EQ(read(path), "second\n");  // each commit is whole; the last one wins
}

TEST(AtomicFile, ADeviceIsWrittenInPlace) {
  AtomicFile null("/dev/null");
  EXPECT_TRUE(null.in_place());
  EXPECT_EQ(null.partial_path(), fs::path("/dev/null"));
  null.stream() << "gone\n";
  null.commit();
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  AtomicFile full("/dev/full");
  full.stream() << "no room\n";
  try {
    full.commit();
    ADD_FAILURE() << "a write to /dev/full must fail";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("No space left on device"), std::string::npos) << e.what();
  }
}

TEST(AtomicFile, AnExceptionLeavesThePreviousFileAndNoPartialOne) {
  const fs::path path = scratch("b.csv");
  { AtomicFile(path).stream() << "complete\n"; }
  try {
    AtomicFile file(path);
    file.stream() << "half";
    throw std::runtime_error("the driver failed");
  } catch (const std::runtime_error&) {
  }
  EXPECT_EQ(read(path), "complete\n");
  EXPECT_FALSE(fs::exists(fs::path(path.string() + ".partial")));
}

TEST(AtomicFile, CsvWriterAndMetaAreAtomic) {
  const fs::path dir = scratch("study");
  {
    StudyOutput out("atomic", dir);
    auto csv = out.csv("t.csv", {"x", "y"});
    csv.row({1.0, 2.0});
    EXPECT_FALSE(fs::exists(dir / "t.csv"));
    csv.close();
    EXPECT_EQ(read(dir / "t.csv"), "x,y\n1,2\n");
    out.write_meta();
  }
  EXPECT_TRUE(fs::exists(dir / "meta.json"));
  EXPECT_FALSE(fs::exists(dir / "meta.json.partial"));
  // A row of the wrong size throws: the file being written does not appear.
  try {
    StudyOutput out("atomic", dir);
    auto csv = out.csv("u.csv", {"x", "y"});
    csv.row({1.0});
  } catch (const std::invalid_argument&) {
  }
  EXPECT_FALSE(fs::exists(dir / "u.csv"));
  EXPECT_FALSE(fs::exists(dir / "u.csv.partial"));
}

TEST(AtomicFile, CtrlCRemovesTheFilesBeingWrittenAndKeepsTheCompleteOnes) {
  const fs::path dir = scratch("interrupted");
  fs::create_directories(dir);
  const pid_t child = fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    {
      AtomicFile done(dir / "done.csv");
      done.stream() << "x\n1\n";
    }
    AtomicFile open(dir / "open.csv");
    open.stream() << "x\n1\n2";
    open.stream().flush();
    raise(SIGINT);
    _exit(0);  // not reached: SIGINT ends the process
  }
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGINT);  // ended as the signal would end it
  EXPECT_EQ(read(dir / "done.csv"), "x\n1\n");
  EXPECT_FALSE(fs::exists(dir / "open.csv"));
  EXPECT_EQ(others(dir, {"done.csv"}), 0);  // no temporary file left
}

}  // namespace
}  // namespace escape::studies
