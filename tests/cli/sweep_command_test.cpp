// escape sweep and escape sweep-merge: the grid's points and their outputs, shards (--shard,
// Slurm, mpirun) merged into the one-process output byte for byte, failed points, usage
// errors.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "run_escape.hpp"

namespace escape::cli {
namespace {

using testing::linearize_ball;
using testing::ProcessResult;
using testing::run_escape;

const std::vector<std::string> kBallGrid = {"--grid", "c_d=0,0.5,1", "--grid", "omega=0,1"};
const std::vector<std::string> kBallCommand = {"--", "linearize", "--model", "ball"};

std::vector<std::string> sweep_args(const std::vector<std::string>& grid,
                                    const std::vector<std::string>& extra = {},
                                    const std::vector<std::string>& command = kBallCommand) {
  std::vector<std::string> args = {"sweep"};
  args.insert(args.end(), grid.begin(), grid.end());
  args.insert(args.end(), extra.begin(), extra.end());
  args.insert(args.end(), command.begin(), command.end());
  return args;
}

// A file in the temporary directory, removed at the end of the test.
class TempFile {
 public:
  explicit TempFile(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              ("escape_sweep_test_" + std::to_string(getpid()) + "_" + name)) {}
  TempFile(const TempFile&) = delete;
  TempFile& operator=(const TempFile&) = delete;
  ~TempFile() {
    std::error_code ignored;
    std::filesystem::remove(path_, ignored);
  }
  std::string write(const std::string& text) const {
    std::ofstream(path_) << text;
    return path_.string();
  }
  std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
};

// Sets an environment variable for the scope (the child processes inherit it).
class ScopedEnvironment {
 public:
  ScopedEnvironment(const char* name, const char* value) : name_(name) { setenv(name, value, 1); }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;
  ~ScopedEnvironment() { unsetenv(name_); }

 private:
  const char* name_;
};

TEST(cliSweep, OneResultPerGridPointEqualToTheDirectRun) {
  const ProcessResult result = run_escape(sweep_args(kBallGrid));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_EQ(result.err, "");
  const Json j = Json::parse(result.out);
  const Json& sweep = j["sweep"];
  EXPECT_EQ(sweep["command"], "linearize");
  EXPECT_EQ(sweep["arguments"], Json::array({"--model", "ball"}));
  EXPECT_EQ(sweep["grid"]["names"], Json::array({"c_d", "omega"}));
  EXPECT_EQ(sweep["grid"]["values"], Json::parse("[[0, 0.5, 1], [0, 1]]"));
  EXPECT_EQ(sweep["points"], 6);
  EXPECT_EQ(sweep["shard"], Json::parse(R"({"index": 0, "count": 1})"));
  const std::vector<std::pair<std::string, std::string>> points = {
      {"0", "0"}, {"0", "1"}, {"0.5", "0"}, {"0.5", "1"}, {"1", "0"}, {"1", "1"}};
  ASSERT_EQ(j["results"].size(), points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    const Json& r = j["results"][k];
    const auto& [c_d, omega] = points[k];
    EXPECT_EQ(r["index"], k);
    EXPECT_EQ(r["point"]["c_d"], std::stod(c_d)) << k;
    EXPECT_EQ(r["point"]["omega"], std::stod(omega)) << k;
    EXPECT_EQ(r["exit_code"], 0);
    EXPECT_TRUE(r["error"].is_null());
    EXPECT_EQ(r["output"], linearize_ball({"c_d=" + c_d, "omega=" + omega})) << k;
  }
}

// Models of 3 degrees of freedom, from the catalogue and from a plugin: every point's output
// is the direct run's, and the swept parameter moves the answer.
TEST(cliSweep, ThreeDofModelsAndPluginsGiveTheDirectRuns) {
  struct Case {
    std::vector<std::string> prefix;  // global options before `sweep`
    std::string name;
    std::vector<std::string> values;
    std::vector<std::string> command;
  };
  const std::vector<Case> cases = {
      {{}, "mu", {"0.001", "0.01"}, {"linearize", "--model", "cr3bp", "--equilibrium", "L1"}},
      {{},
       "h",
       {"0.01", "0.02"},
       {"transition", "--model", "rotating_saddle", "--set", "c=0.1", "--section", "dx=-0.2"}},
      {{"--plugin", ESCAPE_TILTED_SADDLE_3D_PLUGIN},
       "c",
       {"0.05", "0.1"},
       {"transition", "--model", "tilted_saddle_3d", "--energy", "0.05", "--section", "dx=-0.2"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = c.prefix;
    args.insert(args.end(), {"sweep", "--quiet", "--grid",
                             c.name + "=" + c.values[0] + "," + c.values[1], "--"});
    args.insert(args.end(), c.command.begin(), c.command.end());
    const Json j = testing::run_json(args);
    ASSERT_EQ(j["results"].size(), 2u) << c.name;
    for (std::size_t k = 0; k < 2; ++k) {
      std::vector<std::string> direct = c.prefix;
      direct.insert(direct.end(), c.command.begin(), c.command.end());
      const std::vector<std::string> setting =
          c.name == "h" ? std::vector<std::string>{"--energy", c.values[k]}
                        : std::vector<std::string>{"--set", c.name + "=" + c.values[k]};
      direct.insert(direct.end(), setting.begin(), setting.end());
      EXPECT_EQ(j["results"][k]["exit_code"], 0) << c.name << " " << k;
      EXPECT_EQ(j["results"][k]["output"], testing::run_json(direct)) << c.name << " " << k;
    }
    EXPECT_NE(j["results"][0]["output"], j["results"][1]["output"]) << c.name;
  }
}

TEST(cliSweep, RangesAreLinearOrLogarithmicWithExactEnds) {
  const ProcessResult result =
      run_escape(sweep_args({"--grid", "c_d=0:1:5", "--grid", "omega=log:0.01:1:3"}));
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const Json j = Json::parse(result.out);
  EXPECT_EQ(j["sweep"]["grid"]["values"][0], Json::parse("[0, 0.25, 0.5, 0.75, 1]"));
  const Json& omega = j["sweep"]["grid"]["values"][1];
  ASSERT_EQ(omega.size(), 3u);
  EXPECT_EQ(omega[0], 0.01);
  EXPECT_NEAR(omega[1].get<double>(), 0.1, 1e-16);
  EXPECT_EQ(omega[2], 1.0);
  EXPECT_EQ(j["results"].size(), 15u);
  // The parameter each point ran with is the grid's value.
  EXPECT_EQ(j["results"][5]["output"]["parameters"]["c_d"], 0.25);
  EXPECT_EQ(j["results"][5]["output"]["parameters"]["omega"], omega[2]);
}

TEST(cliSweep, EnergySetsTheEnergyOptionAndTextCommandsGetJson) {
  const Json transition = testing::run_json(sweep_args(
      {"--grid", "h=0.01,0.02"}, {},
      {"--", "transition", "--model", "ball", "--set", "omega=1", "--section", "dx=-0.02"}));
  ASSERT_EQ(transition["results"].size(), 2u);
  EXPECT_EQ(transition["results"][0]["output"]["energy"], 0.01);
  EXPECT_EQ(transition["results"][1]["output"]["energy"], 0.02);
  // `escape continue` prints CSV unless --json: the sweep adds it.
  const Json branches = testing::run_json(
      sweep_args({"--grid", "omega=1,1.5"}, {},
                 {"--", "continue", "--model", "ball", "--param", "c_d", "--to", "0.2"}));
  ASSERT_EQ(branches["results"].size(), 2u);
  for (const Json& r : branches["results"]) {
    ASSERT_TRUE(r["output"].is_object()) << r;
    EXPECT_EQ(r["output"]["parameters"]["omega"], r["point"]["omega"]);
    EXPECT_TRUE(r["output"].contains("points"));
  }
}

TEST(cliSweep, ShardsMergeToTheOneProcessOutputByteForByte) {
  const ProcessResult whole = run_escape(sweep_args(kBallGrid));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  const ProcessResult shard0 = run_escape(sweep_args(kBallGrid, {"--shard", "0/2"}));
  const ProcessResult shard1 = run_escape(sweep_args(kBallGrid, {"--shard", "1/2"}));
  ASSERT_EQ(shard0.exit_code, 0) << shard0.err;
  ASSERT_EQ(shard1.exit_code, 0) << shard1.err;
  const Json j1 = Json::parse(shard1.out);
  EXPECT_EQ(j1["sweep"]["shard"], Json::parse(R"({"index": 1, "count": 2})"));
  ASSERT_EQ(j1["results"].size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(j1["results"][i]["index"], 2 * i + 1);

  const TempFile file0("merge0.json");
  const TempFile file1("merge1.json");
  const ProcessResult merged =
      run_escape({"sweep-merge", file1.write(shard1.out), file0.write(shard0.out)});
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  EXPECT_EQ(merged.err, "");
  EXPECT_EQ(merged.out, whole.out);
  EXPECT_NE(merged.out, shard0.out);
}

TEST(cliSweep, SlurmArrayTaskSelectsTheShard) {
  const ScopedEnvironment id("SLURM_ARRAY_TASK_ID", "5");
  const ScopedEnvironment min("SLURM_ARRAY_TASK_MIN", "4");
  const ScopedEnvironment count("SLURM_ARRAY_TASK_COUNT", "3");
  const Json j = testing::run_json(sweep_args(kBallGrid));
  EXPECT_EQ(j["sweep"]["shard"], Json::parse(R"({"index": 1, "count": 3})"));
  ASSERT_EQ(j["results"].size(), 2u);
  EXPECT_EQ(j["results"][0]["index"], 1);
  EXPECT_EQ(j["results"][1]["index"], 4);
  // --shard wins over the environment.
  const Json explicit_shard = testing::run_json(sweep_args(kBallGrid, {"--shard", "2/3"}));
  EXPECT_EQ(explicit_shard["sweep"]["shard"]["index"], 2);
}

TEST(cliSweep, SlurmTaskIdWithoutCountIsAUsageError) {
  const ScopedEnvironment id("SLURM_ARRAY_TASK_ID", "1");
  const ProcessResult result = run_escape(sweep_args(kBallGrid));
  EXPECT_EQ(result.exit_code, 2);
  EXPECT_NE(result.err.find("SLURM_ARRAY_TASK_COUNT"), std::string::npos) << result.err;
}

TEST(cliSweep, AFailingPointIsRecordedAndTheExitCodeIsOne) {
  const ProcessResult result = run_escape(sweep_args({"--grid", "c_d=0,-1,0.5"}));
  EXPECT_EQ(result.exit_code, 1);
  const Json j = Json::parse(result.out);
  ASSERT_EQ(j["results"].size(), 3u);
  const Json& bad = j["results"][1];
  EXPECT_EQ(bad["exit_code"], 1);
  EXPECT_TRUE(bad["output"].is_null());
  ASSERT_TRUE(bad["error"].is_string());
  EXPECT_NE(bad["error"].get<std::string>().find("c_d"), std::string::npos) << bad["error"];
  EXPECT_NE(bad["error"].get<std::string>().find("-1"), std::string::npos) << bad["error"];
  for (const std::size_t k : {0u, 2u}) {
    EXPECT_EQ(j["results"][k]["exit_code"], 0);
    EXPECT_TRUE(j["results"][k]["output"].is_object());
  }
  EXPECT_NE(result.err.find("point 1 (c_d=-1)"), std::string::npos) << result.err;
}

TEST(cliSweep, BadGridsAndShardsAreUsageErrorsNamingTheValue) {
  for (const std::string grid : {"c_d=0,,1", "c_d", "=1", "c_d=", "c_d=1:2", "c_d=0:1:1",
                                 "c_d=0:x:3", "c_d=log:0:1:3", "c_d=0:1:2.5"}) {
    const ProcessResult result = run_escape(sweep_args({"--grid", grid}));
    EXPECT_EQ(result.exit_code, 2) << grid;
    EXPECT_NE(result.err.find("'" + grid + "'"), std::string::npos) << result.err;
    EXPECT_EQ(result.out, "") << grid;
  }
  for (const std::string shard : {"2/2", "-1/2", "1/0", "a/b", "1"}) {
    const ProcessResult result = run_escape(sweep_args(kBallGrid, {"--shard", shard}));
    EXPECT_EQ(result.exit_code, 2) << shard;
    EXPECT_NE(result.err.find("'" + shard + "'"), std::string::npos) << result.err;
  }
  // A count beyond the axis's maximum is refused before its values are made.
  const ProcessResult huge = run_escape(sweep_args({"--grid", "c_d=0:1:2000000000"}));
  EXPECT_EQ(huge.exit_code, 2);
  EXPECT_NE(huge.err.find("the count 2000000000 is above the maximum 1000000 values"),
            std::string::npos)
      << huge.err;
  const ProcessResult repeated = run_escape(sweep_args({"--grid", "c_d=0", "--grid", "c_d=1"}));
  EXPECT_EQ(repeated.exit_code, 2);
  const ProcessResult no_energy = run_escape(sweep_args({"--grid", "energy=0.1"}));
  EXPECT_EQ(no_energy.exit_code, 2);
  EXPECT_NE(no_energy.err.find("--energy"), std::string::npos) << no_energy.err;
  const ProcessResult no_command = run_escape({"sweep", "--grid", "c_d=0"});
  EXPECT_EQ(no_command.exit_code, 2);
  const ProcessResult csv = run_escape(
      sweep_args({"--grid", "h=0.01"}, {},
                 {"--", "transition", "--model", "ball", "--section", "dx=-0.02", "--csv"}));
  EXPECT_EQ(csv.exit_code, 2);
  EXPECT_NE(csv.err.find("--csv"), std::string::npos) << csv.err;
}

TEST(cliSweepMerge, NamesMissingAndDuplicatedShards) {
  const ProcessResult shard0 = run_escape(sweep_args(kBallGrid, {"--shard", "0/3"}));
  const ProcessResult shard1 = run_escape(sweep_args(kBallGrid, {"--shard", "1/3"}));
  const TempFile file0("names0.json");
  const TempFile file1("names1.json");
  const TempFile copy0("names0_copy.json");
  const std::string path0 = file0.write(shard0.out);
  const std::string path1 = file1.write(shard1.out);

  const ProcessResult missing = run_escape({"sweep-merge", path0, path1});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.out, "");
  EXPECT_NE(missing.err.find("points 2, 5 of shard 2/3"), std::string::npos) << missing.err;

  const ProcessResult twice = run_escape({"sweep-merge", path0, path1, copy0.write(shard0.out)});
  EXPECT_EQ(twice.exit_code, 1);
  EXPECT_NE(twice.err.find("shard 0/3 is given twice"), std::string::npos) << twice.err;
  EXPECT_NE(twice.err.find(copy0.path()), std::string::npos) << twice.err;

  const ProcessResult other =
      run_escape(sweep_args({"--grid", "c_d=0,0.5,1", "--grid", "omega=0,2"}, {"--shard", "2/3"}));
  const TempFile other_file("names_other.json");
  const ProcessResult mixed =
      run_escape({"sweep-merge", path0, path1, other_file.write(other.out)});
  EXPECT_EQ(mixed.exit_code, 1);
  EXPECT_NE(mixed.err.find("different sweeps (their grid differ)"), std::string::npos) << mixed.err;

  const ProcessResult absent = run_escape({"sweep-merge", path0 + ".absent"});
  EXPECT_EQ(absent.exit_code, 1);
  EXPECT_NE(absent.err.find(".absent"), std::string::npos) << absent.err;
  EXPECT_EQ(run_escape({"sweep-merge"}).exit_code, 2);
}

TEST(cliSweepMerge, NamesTheShardFileOfAFailedPoint) {
  const std::vector<std::string> grid = {"--grid", "c_d=0,-1,0.5"};
  const ProcessResult whole = run_escape(sweep_args(grid));
  const ProcessResult shard0 = run_escape(sweep_args(grid, {"--shard", "0/2"}));
  const ProcessResult shard1 = run_escape(sweep_args(grid, {"--shard", "1/2"}));
  EXPECT_EQ(shard0.exit_code, 0);
  EXPECT_EQ(shard1.exit_code, 1);
  const TempFile file0("failed0.json");
  const TempFile file1("failed1.json");
  const ProcessResult merged =
      run_escape({"sweep-merge", file0.write(shard0.out), file1.write(shard1.out)});
  EXPECT_EQ(merged.exit_code, 1);
  EXPECT_EQ(merged.out, whole.out);
  EXPECT_NE(merged.err.find("point 1 (c_d=-1)"), std::string::npos) << merged.err;
  EXPECT_NE(merged.err.find(file1.path()), std::string::npos) << merged.err;
  EXPECT_NE(merged.err.find("--shard 1/2"), std::string::npos) << merged.err;
}

#ifdef ESCAPE_SWEEP_MPIEXEC
TEST(cliSweepMpi, MpirunRanksGatherTheOneProcessOutput) {
  const ProcessResult whole = run_escape(sweep_args(kBallGrid));
  ASSERT_EQ(whole.exit_code, 0) << whole.err;
  std::vector<std::string> argv = {
      ESCAPE_SWEEP_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", "2", ESCAPE_EXE};
  const std::vector<std::string> args = sweep_args(kBallGrid);
  argv.insert(argv.end(), args.begin(), args.end());
  const ProcessResult mpi = testing::run_program(argv);
  ASSERT_EQ(mpi.exit_code, 0) << mpi.err;
  EXPECT_EQ(mpi.out, whole.out);
}
#endif

}  // namespace
}  // namespace escape::cli
