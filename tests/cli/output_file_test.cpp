// Where the tool's output goes: `--output FILE` never destroys what is at FILE (a device, a
// FIFO, a symbolic link, a read-only file), concurrent writers never share a temporary file,
// and a result that cannot be written (a full disk, standard output included) or computed
// for want of memory is a failure that says so.

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>
#include <string>
#include <thread>

#include "escape/cli/cli.hpp"
#include "run_escape.hpp"

namespace escape::cli {
namespace {

namespace fs = std::filesystem;
using testing::ProcessResult;
using testing::run_escape;
using testing::run_program;

fs::path scratch_dir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("escape_output_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string read_file(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void write_file(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
}

// Everything in dir but the names given: no temporary file may be left behind.
int other_entries(const fs::path& dir, const std::vector<std::string>& expected) {
  int count = 0;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (std::find(expected.begin(), expected.end(), entry.path().filename().string()) ==
        expected.end()) {
      ++count;
    }
  }
  return count;
}

// 'text', for a shell command line (built by appending: GCC 12 warns falsely on "'" + s).
std::string quoted(const std::string& text) {
  std::string out;
  out += '\'';
  out += text;
  out += '\'';
  return out;
}

const std::string& ball_output() {
  static const std::string out = run_escape({"linearize", "--model", "ball"}).out;
  return out;
}

TEST(cliOutputFile, ADeviceIsWrittenInPlaceAndAFullDiskIsAFailure) {
  const ProcessResult result =
      run_escape({"--output", "/dev/full", "linearize", "--model", "ball"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("cannot write /dev/full: No space left on device"), std::string::npos)
      << result.err;
  struct stat status {};
  ASSERT_EQ(::stat("/dev/full", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode)) << "the device node was replaced";
  // /dev/null takes the output in place and stays a device.
  EXPECT_EQ(run_escape({"--output", "/dev/null", "linearize", "--model", "ball"}).exit_code, 0);
  ASSERT_EQ(::stat("/dev/null", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode));
}

TEST(cliOutputFile, AFifoStaysAFifoAndItsReaderGetsTheOutput) {
  const fs::path dir = scratch_dir("fifo");
  const fs::path fifo = dir / "pipe";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::string received;
  std::thread reader([&] { received = read_file(fifo); });
  const ProcessResult result =
      run_escape({"--output", fifo.string(), "linearize", "--model", "ball"});
  reader.join();
  EXPECT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(received, ball_output());
  EXPECT_TRUE(fs::is_fifo(fs::symlink_status(fifo)));
  EXPECT_EQ(other_entries(dir, {"pipe"}), 0);
  fs::remove_all(dir);
}

TEST(cliOutputFile, ASymbolicLinkIsKeptAndItsTargetWritten) {
  const fs::path dir = scratch_dir("link");
  write_file(dir / "target.json", "old\n");
  fs::create_symlink("target.json", dir / "link.json");
  ASSERT_EQ(run_escape({"--output", (dir / "link.json").string(), "linearize", "--model", "ball"})
                .exit_code,
            0);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "link.json")));
  EXPECT_EQ(read_file(dir / "target.json"), ball_output());
  // A dangling link: the file it names is created, the link stays.
  fs::create_symlink("new.json", dir / "dangling.json");
  ASSERT_EQ(
      run_escape({"--output", (dir / "dangling.json").string(), "linearize", "--model", "ball"})
          .exit_code,
      0);
  EXPECT_TRUE(fs::is_symlink(fs::symlink_status(dir / "dangling.json")));
  EXPECT_EQ(read_file(dir / "new.json"), ball_output());
  EXPECT_EQ(other_entries(dir, {"target.json", "link.json", "dangling.json", "new.json"}), 0);
  fs::remove_all(dir);
}

TEST(cliOutputFile, AReadOnlyFileIsRefusedAndAReplacedFileKeepsItsMode) {
  const fs::path dir = scratch_dir("mode");
  const fs::path read_only = dir / "read_only.json";
  write_file(read_only, "keep\n");
  fs::permissions(read_only, fs::perms::owner_read | fs::perms::group_read);
  const ProcessResult refused =
      run_escape({"--output", read_only.string(), "linearize", "--model", "ball"});
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("it is read-only (mode 0440)"), std::string::npos) << refused.err;
  EXPECT_EQ(read_file(read_only), "keep\n");
  EXPECT_EQ(fs::status(read_only).permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::group_read);

  const fs::path shared = dir / "shared.json";
  write_file(shared, "old\n");
  const auto mode = fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                    fs::perms::group_write;
  fs::permissions(shared, mode);
  ASSERT_EQ(run_escape({"--output", shared.string(), "linearize", "--model", "ball"}).exit_code, 0);
  EXPECT_EQ(read_file(shared), ball_output());
  EXPECT_EQ(fs::status(shared).permissions() & fs::perms::all, mode);
  EXPECT_EQ(other_entries(dir, {"read_only.json", "shared.json"}), 0);
  fs::remove_all(dir);
}

TEST(cliOutputFile, ADirectoryOrAMissingFolderIsRefusedWithTheReason) {
  const fs::path dir = scratch_dir("dir");
  const ProcessResult directory =
      run_escape({"--output", dir.string(), "linearize", "--model", "ball"});
  EXPECT_EQ(directory.exit_code, 1);
  EXPECT_NE(directory.err.find("cannot write " + dir.string() + ": it is a directory"),
            std::string::npos)
      << directory.err;
  const ProcessResult missing =
      run_escape({"--output", (dir / "no" / "such.json").string(), "linearize", "--model", "ball"});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.err.find("No such file or directory"), std::string::npos) << missing.err;
  EXPECT_EQ(missing.err.find("Success"), std::string::npos) << missing.err;
  fs::remove_all(dir);
}

TEST(cliOutputFile, OutputGivenTwiceIsAUsageError) {
  const ProcessResult result =
      run_escape({"--output", "a.json", "--output", "b.json", "linearize", "--model", "ball"});
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("--output given twice"), std::string::npos) << result.err;
  EXPECT_FALSE(fs::exists("a.json"));
  EXPECT_FALSE(fs::exists("b.json"));
}

TEST(cliOutputFile, ConcurrentWritersEachCommitACompleteFile) {
  const fs::path dir = scratch_dir("race");
  const fs::path file = dir / "out.json";
  const std::string pcr3bp = run_escape({"linearize", "--model", "pcr3bp"}).out;
  for (int round = 0; round < 6; ++round) {
    const std::string exe = quoted(ESCAPE_EXE);
    const std::string output = " --output " + quoted(file.string());
    const std::string command = exe + output + " linearize --model ball & a=$!; " + exe + output +
                                " linearize --model pcr3bp & b=$!; wait $a; x=$?; " +
                                "wait $b; exit $((x + $?))";
    const ProcessResult both = run_program({"bash", "-c", command});
    EXPECT_EQ(both.exit_code, 0) << both.err;
    EXPECT_EQ(both.err, "");
    const std::string text = read_file(file);
    EXPECT_TRUE(text == ball_output() || text == pcr3bp) << "round " << round;
    EXPECT_EQ(other_entries(dir, {"out.json"}), 0);
  }
  fs::remove_all(dir);
}

TEST(cliStandardOutput, AFullDiskIsAFailureForJsonAndCsv) {
  for (const std::string& command :
       {std::string("linearize --model ball"),
        std::string("transition --model ball --set omega=1 --set c_d=0.5 --energy 0.01 "
                    "--section dx=-0.02 --csv")}) {
    const ProcessResult result =
        run_program({"bash", "-c", quoted(ESCAPE_EXE) + " " + command + " > /dev/full"});
    EXPECT_EQ(result.exit_code, 1) << command;
    EXPECT_NE(result.err.find("cannot write standard output: No space left on device"),
              std::string::npos)
        << result.err;
  }
}

TEST(cliOutOfMemory, IsReportedByNameNotAsABareBadAlloc) {
  // Under a 200 MB address-space limit, a million points of a trace (with their JSON) do not
  // fit: std::bad_alloc reaches the dispatcher, which names it and what to lower.
  const ProcessResult result = run_program(
      {"bash", "-c",
       "ulimit -v 200000; " + quoted(ESCAPE_EXE) +
           " boundary --method linear --model ball --energy 0.01 --section dx=-0.02 --rays "
           "1000000"});
  EXPECT_EQ(result.exit_code, 1);
  EXPECT_NE(result.err.find("escape: error: out of memory: escape boundary needed more memory"),
            std::string::npos)
      << result.err;
  EXPECT_NE(result.err.find("lower the counts"), std::string::npos) << result.err;
}

// A stream buffer that refuses every character.
class FailingBuffer : public std::streambuf {
 protected:
  int_type overflow(int_type) override { return traits_type::eof(); }
};

TEST(cliStandardOutput, AnOutputStreamThatFailsInProcessIsAFailure) {
  FailingBuffer buffer;
  std::ostream out(&buffer);
  std::ostringstream err;
  EXPECT_EQ(run({"linearize", "--model", "ball"}, out, err), kExitFailure);
  EXPECT_NE(err.str().find("cannot write standard output"), std::string::npos) << err.str();
}

}  // namespace
}  // namespace escape::cli
