#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "support/run_cli.hpp"
#include "support/test_paths.hpp"

extern char** environ;

using mathchan::test::run_cli;

namespace {

namespace fs = std::filesystem;

constexpr int kRows = 200'000;

// A script whose JSON report is several megabytes, so that writing it takes a while.
std::string big_report_script() {
  return "local rows = {}\n"
         "for i = 1, " +
         std::to_string(kRows) +
         " do rows[i] = {i, i * 0.5, 'row ' .. i} end\n"
         "mathchan.table{title = 'big', columns = {'i', 'half', 'label'}, rows = rows}\n";
}

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::string> entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// Starts mathchan with `args` (output discarded) and kills it with SIGKILL after `delay`.
// Returns true when the kill stopped it (false when it had already finished).
bool kill_after(const std::vector<std::string>& args, std::chrono::milliseconds delay) {
  std::vector<std::string> all{mathchan::test::cli_path()};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  EXPECT_EQ(rc, 0);
  std::this_thread::sleep_for(delay);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFSIGNALED(status);
}

class OutputSafety : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = mathchan::test::make_temp_dir();
    script_ = dir_ + "/big.lua";
    std::ofstream(script_) << big_report_script();
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string dir_;
  std::string script_;
};

}  // namespace

TEST_F(OutputSafety, KillDuringAWriteLeavesTheOldFileOrTheWholeNewOne) {
  const std::string target = dir_ + "/report.json";
  const auto full = run_cli({"-q", "run", script_, "--json", target});
  ASSERT_EQ(full.exit_code, 0) << full.err;
  const std::string complete = read(target);
  ASSERT_EQ(nlohmann::json::parse(complete)["tables"][0]["rows"].size(),
            static_cast<std::size_t>(kRows));
  const auto started = std::chrono::steady_clock::now();
  (void)run_cli({"-q", "run", script_, "--json", dir_ + "/timing.json"});
  const auto run_time = std::chrono::duration_cast<std::chrono::milliseconds>(
      std::chrono::steady_clock::now() - started);
  fs::remove(dir_ + "/timing.json");

  int killed = 0;
  constexpr int kKills = 24;
  // Runs get faster or slower with the machine's load: a run that ended before its kill
  // shortens the later delays, so the kills stay spread over runs that are still going.
  int scale_percent = 100;
  for (int k = 0; k < kKills; ++k) {
    std::ofstream(target, std::ios::binary | std::ios::trunc) << "old contents\n";
    // Spread the kills over the whole run, the last ones near its end where the write is.
    const auto delay = run_time * scale_percent / 100 * (k + 1) / (kKills + 2);
    if (kill_after({"-q", "run", script_, "--json", target}, delay)) {
      ++killed;
    } else {
      scale_percent = scale_percent * 4 / 5;
    }
    const std::string now = read(target);
    EXPECT_TRUE(now == "old contents\n" || now == complete)
        << "kill " << k << " after " << delay.count() << " ms left " << now.size() << " bytes";
    EXPECT_EQ(entries(dir_), (std::vector<std::string>{"big.lua", "report.json"})) << "kill " << k;
  }
  EXPECT_GT(killed, kKills / 2);
}

TEST_F(OutputSafety, DevFullIsAClearErrorAndStaysADevice) {
  const auto r = run_cli({"-q", "run", script_, "--json", "/dev/full"});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_EQ(r.err,
            "mathchan: error: cannot write '/dev/full': No space left on device; nothing "
            "was written\n");
  struct stat st {};
  ASSERT_EQ(::stat("/dev/full", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST_F(OutputSafety, DevNullCanBeTheOutput) {
  const auto r = run_cli({"-q", "run", script_, "--json", "/dev/null"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  struct stat st {};
  ASSERT_EQ(::stat("/dev/null", &st), 0);
  EXPECT_TRUE(S_ISCHR(st.st_mode));
}

TEST_F(OutputSafety, FolderThatCannotBeWrittenIsAClearError) {
  // /proc/self takes no new files, whoever runs the test (root ignores permission bits).
  const auto r = run_cli({"-q", "run", script_, "--json", "/proc/self/report.json"});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_EQ(r.err,
            "mathchan: error: cannot write '/proc/self/report.json': No such file or "
            "directory; nothing was written\n");
}

TEST_F(OutputSafety, MissingFolderIsAClearErrorAndCreatesNothing) {
  const auto r = run_cli({"-q", "run", script_, "--json", dir_ + "/no/report.json"});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_EQ(r.err, "mathchan: error: cannot write '" + dir_ +
                       "/no/report.json': No such file or directory; nothing was written\n");
  EXPECT_EQ(entries(dir_), (std::vector<std::string>{"big.lua"}));
}

TEST_F(OutputSafety, OutputOverTheScriptIsRefusedAndTheScriptKept) {
  const std::string before = read(script_);
  const auto r = run_cli({"-q", "run", script_, "--json", dir_ + "/./big.lua"});
  EXPECT_EQ(r.exit_code, 9);
  EXPECT_EQ(r.err, "mathchan: error: refusing to write '" + dir_ +
                       "/./big.lua': it is one of the inputs; choose another output path\n");
  EXPECT_EQ(read(script_), before);
}
