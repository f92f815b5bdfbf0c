// Sharded experiments end to end (apps/vdock/sharded_run.h): the shards of a run, merged,
// give the files of the unsharded run, byte for byte apart from the fields that measure the
// machine (wall and CPU time, per-frame costs), which the comparison strips; a missing
// shard is named with the command that re-runs it; the same through a real one-host Slurm
// cluster (scripts/slurm-local.sh).

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/testing.h"
#include "support/cli_run.h"

namespace {

using vdock::testing::CliRun;
using vdock::testing::expectOneLineError;
using vdock::testing::slurp;
namespace fs = std::filesystem;

// The columns and summary fields that measure the machine, not the experiment.
const std::set<std::string> kMachineColumns = {
    "wall_s",  "realtime_ratio", "cpu_s", "render_ms_per_frame", "estimate_ms_per_frame",
    "time_ms", "cpu_ms"};
const std::set<std::string> kMachineFields = {"wall_s",  "realtime_ratio", "realtime_ratio_cpu",
                                              "time_ms", "cpu_ms",         "detect_time_ms"};

// RFC 4180 fields of one line (quoted fields may hold commas).
std::vector<std::string> csvFields(const std::string& line) {
  std::vector<std::string> f(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (c == '"' && quoted && i + 1 < line.size() && line[i + 1] == '"') {
      f.back() += "\"\"";
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
      f.back() += c;
    } else if (c == ',' && !quoted) {
      f.emplace_back();
    } else {
      f.back() += c;
    }
  }
  return f;
}

// The CSV without the machine columns.
std::string withoutMachineColumns(const std::string& csv) {
  std::istringstream in(csv);
  std::string line, out;
  std::vector<bool> keep;
  while (std::getline(in, line)) {
    const auto f = csvFields(line);
    if (keep.empty())
      for (const auto& name : f) keep.push_back(!kMachineColumns.count(name));
    EXPECT_EQ(f.size(), keep.size()) << line;
    for (size_t i = 0; i < f.size() && i < keep.size(); ++i)
      if (keep[i]) out += f[i] + ",";
    out += "\n";
  }
  return out;
}

nlohmann::json withoutMachineFields(nlohmann::json j) {
  if (j.is_object()) {
    for (const auto& k : kMachineFields) j.erase(k);
    for (auto& [k, v] : j.items()) v = withoutMachineFields(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = withoutMachineFields(v);
  }
  return j;
}

// Every file of `a` is in `b` with the same bytes (CSV and JSON: apart from the machine's
// fields), shard folders aside.
void expectSameResults(const fs::path& a, const fs::path& b, int min_files = 3) {
  int compared = 0;
  for (const auto& e : fs::recursive_directory_iterator(a)) {
    const fs::path rel = fs::relative(e.path(), a);
    if (!e.is_regular_file() || *rel.begin() == "shards") continue;
    ASSERT_TRUE(fs::exists(b / rel)) << rel;
    const std::string x = slurp(e.path()), y = slurp(b / rel);
    if (rel.extension() == ".csv")
      EXPECT_EQ(withoutMachineColumns(x), withoutMachineColumns(y)) << rel;
    else if (rel.extension() == ".json")
      EXPECT_EQ(withoutMachineFields(nlohmann::json::parse(x)).dump(1),
                withoutMachineFields(nlohmann::json::parse(y)).dump(1))
          << rel;
    else
      EXPECT_TRUE(x == y) << rel << " differs";
    ++compared;
  }
  EXPECT_GE(compared, min_files);
}

class CliShard : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = vdock::testing::scratchDir(); }
  // Runs vdock from the source folder (the experiments' default data paths are relative),
  // after `env` (e.g. "env SLURM_CONF=... ").
  CliRun run(const std::string& args, const std::string& env = "") {
    const std::string cmd = "cd " VDOCK_SOURCE_DIR " && " + env + VDOCK_BINARY " " + args + " > " +
                            (dir_ / "out.txt").string() + " 2> " + (dir_ / "err.txt").string();
    const int status = std::system(cmd.c_str());
    return {WEXITSTATUS(status), slurp(dir_ / "out.txt"), slurp(dir_ / "err.txt")};
  }
  fs::path dir_;
};

const std::string kSweep = "experiment docking-sweep --runs 3 --timeout 3 --seed 5";

TEST_F(CliShard, DockingSweepOnTwoLocalJobsMergesToTheUnshardedResult) {
  const CliRun one = run(kSweep + " --out " + (dir_ / "one").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CliRun jobs = run(kSweep + " --jobs 2 --out " + (dir_ / "jobs").string());
  ASSERT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_NE(jobs.out.find("[3/3 trials] 2 of 2 shards done"), std::string::npos) << jobs.out;
  expectSameResults(dir_ / "one", dir_ / "jobs");
  expectSameResults(dir_ / "jobs", dir_ / "one");
  const auto m = nlohmann::json::parse(slurp(dir_ / "jobs" / "shards" / "1" / "shard.json"));
  EXPECT_EQ(m["experiment"], "docking-sweep");
  EXPECT_EQ(m["trials"], nlohmann::json::array({1}));
  EXPECT_EQ(m["seed"], "5");
  EXPECT_TRUE(m["completed"].get<bool>());

  // The same shards merged by hand; then one lost: merge names it and how to re-run it.
  const std::string shards =
      (dir_ / "jobs/shards/0").string() + " " + (dir_ / "jobs/shards/1").string();
  const CliRun merged = run("experiment merge " + (dir_ / "merged").string() + " " + shards);
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  expectSameResults(dir_ / "one", dir_ / "merged");
  fs::remove(dir_ / "jobs/shards/1/shard.json");
  fs::remove(dir_ / "jobs/shards/1/rows.jsonl");
  const CliRun lost = run("experiment merge " + (dir_ / "lost").string() + " " + shards);
  expectOneLineError(lost, "1 of 3 trials missing: shard 1/2 (trials 1; never started in " +
                               (dir_ / "jobs/shards/1").string());
  const std::string cmd =
      "vdock experiment docking-sweep --runs 3 --seed 5 --timeout 3 "
      "--shard 1/2 --out " +
      (dir_ / "jobs/shards/1").string();
  ASSERT_NE(lost.err.find(cmd), std::string::npos) << lost.err;
  EXPECT_FALSE(fs::exists(dir_ / "lost" / "summary.json"));
  // The printed command re-runs that shard alone; then the merge is whole again.
  const CliRun rerun = run(cmd.substr(std::string("vdock ").size()));
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  const CliRun again = run("experiment merge " + (dir_ / "again").string() + " " + shards);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  expectSameResults(dir_ / "one", dir_ / "again");
}

TEST_F(CliShard, MergeRefusesShardsOfAnotherSweep) {
  ASSERT_EQ(run(kSweep + " --shard 0/2 --out " + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(run("experiment docking-sweep --runs 3 --timeout 3 --seed 6 --shard 1/2 --out " +
                (dir_ / "b").string())
                .exit_code,
            0);
  const CliRun r = run("experiment merge " + (dir_ / "m").string() + " " + (dir_ / "a").string() +
                       " " + (dir_ / "b").string());
  expectOneLineError(r, "field 'options': does not belong with");
}

TEST_F(CliShard, BadShardOptionsAreNamed) {
  expectOneLineError(run(kSweep + " --shard 2/2 --out " + (dir_ / "x").string()), "--shard");
  expectOneLineError(run(kSweep + " --shard 0/2 --jobs 2 --out " + (dir_ / "x").string()),
                     "exclude each other");
  expectOneLineError(run(kSweep + " --slurm --out " + (dir_ / "x").string()), "--shards N");
}

TEST_F(CliShard, AccuracySweepAndImageSetShardsMergeToTheUnshardedResult) {
  const std::string sweep = "experiment accuracy --poses 1 --ftu 0 40";
  ASSERT_EQ(run(sweep + " --out " + (dir_ / "one").string()).exit_code, 0);
  ASSERT_EQ(run(sweep + " --jobs 2 --shards 3 --out " + (dir_ / "jobs").string()).exit_code, 0);
  expectSameResults(dir_ / "one", dir_ / "jobs");
  expectSameResults(dir_ / "jobs", dir_ / "one");

  const std::string images =
      "experiment accuracy --images data/validation/cycles_stereo/a --generations 20 --methods "
      "rmga blobs";
  ASSERT_EQ(run(images + " --out " + (dir_ / "img").string()).exit_code, 0);
  for (const char* s : {"0/2", "1/2"})
    ASSERT_EQ(
        run(images + " --shard " + s + " --out " + (dir_ / "img_shards" / s).string()).exit_code,
        0);
  const CliRun m =
      run("experiment merge " + (dir_ / "img_merged").string() + " " +
          (dir_ / "img_shards/0/2").string() + " " + (dir_ / "img_shards/1/2").string());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  expectSameResults(dir_ / "img", dir_ / "img_merged");
}

TEST_F(CliShard, LedCurrentShardsMergeToTheUnshardedResult) {
  const std::string led = "experiment led-current --quick --seed 3";
  const CliRun one = run(led + " --out " + (dir_ / "one").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CliRun jobs = run(led + " --jobs 2 --shards 3 --out " + (dir_ / "jobs").string());
  ASSERT_EQ(jobs.exit_code, 0) << jobs.err;
  EXPECT_NE(jobs.out.find("[24/24 trials] 3 of 3 shards done"), std::string::npos) << jobs.out;
  expectSameResults(dir_ / "one", dir_ / "jobs");
  expectSameResults(dir_ / "jobs", dir_ / "one");
  // Table III's nine fitness maps are among the files compared.
  for (char c = 'A'; c <= 'I'; ++c)
    EXPECT_TRUE(fs::exists(dir_ / "jobs" / (std::string("fig13_") + c + "_map.csv"))) << c;
  const auto m = nlohmann::json::parse(slurp(dir_ / "jobs/shards/2/shard.json"));
  EXPECT_EQ(m["experiment"], "led-current");
  EXPECT_EQ(m["total_trials"], 24);
  EXPECT_EQ(m["trials"], nlohmann::json::array({2, 5, 8, 11, 14, 17, 20, 23}));
}

// A subset of the Cycles RGB-D connector set (its first `views` views) in `dir`.
void writeConnectorSubset(const fs::path& dir, int views) {
  const fs::path set = VDOCK_SOURCE_DIR "/data/validation/cycles_rgbd_connector";
  fs::create_directories(dir);
  for (const char* f : {"camera.yaml", "connector.json"}) fs::copy_file(set / f, dir / f);
  const auto truth = nlohmann::json::parse(slurp(set / "truth.json"));
  nlohmann::json subset = nlohmann::json::object();
  for (const auto& [id, view] : truth.items()) {
    if (static_cast<int>(subset.size()) == views) break;
    subset[id] = view;
    for (const char* f : {"color", "depth"})
      fs::copy_file(set / view[f].get<std::string>(), dir / view[f].get<std::string>());
  }
  std::ofstream(dir / "truth.json") << subset.dump(1);
}

TEST_F(CliShard, EvaluateConnectorShardsMergeToTheUnshardedResult) {
  // Rendered frames: 3 shards on 2 processes.
  const std::string rendered = "evaluate-connector --trials 5 --seed 3 --detector classic";
  const CliRun one = run(rendered + " --out " + (dir_ / "one").string());
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const CliRun jobs = run(rendered + " --jobs 2 --shards 3 --out " + (dir_ / "jobs").string());
  ASSERT_EQ(jobs.exit_code, 0) << jobs.err;
  expectSameResults(dir_ / "one", dir_ / "jobs", 2);  // results.csv, summary.json
  expectSameResults(dir_ / "jobs", dir_ / "one", 2);
  const auto m = nlohmann::json::parse(slurp(dir_ / "jobs/shards/0/shard.json"));
  EXPECT_EQ(m["command"], nlohmann::json::array({"evaluate-connector"}));
  EXPECT_EQ(m["trials"], nlohmann::json::array({0, 3}));

  // An image set (the Cycles views): two shards by hand, the merge by `vdock experiment
  // merge`.
  writeConnectorSubset(dir_ / "set", 5);
  const std::string images =
      "evaluate-connector --images " + (dir_ / "set").string() + " --detectors classic";
  const CliRun img = run(images + " --out " + (dir_ / "img").string());
  ASSERT_EQ(img.exit_code, 0) << img.err;
  for (const char* s : {"0", "1"}) {
    const CliRun r =
        run(images + " --shard " + s + "/2 --out " + (dir_ / "img_shards" / s).string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const CliRun merged =
      run("experiment merge " + (dir_ / "img_merged").string() + " " +
          (dir_ / "img_shards/0").string() + " " + (dir_ / "img_shards/1").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.err;
  expectSameResults(dir_ / "img", dir_ / "img_merged", 2);
  expectSameResults(dir_ / "img_merged", dir_ / "img", 2);
  // Without --out a sharded evaluate-connector has nowhere to write.
  expectOneLineError(run(rendered + " --shard 0/2"), "--out");
}

TEST_F(CliShard, ShardsAgreeOnOptionsAsParsedValues) {
  // `--trials=4`, a leading zero, an explicit default and `5.0` for 5 agree with
  // `--trials 4 --seed 3`: the manifests compare parsed values, defaults included.
  const std::string a = "evaluate-connector --trials 4 --seed 3 --detector classic";
  const std::string b =
      "evaluate-connector --trials=4 --seed 03 --detector=classic --width 640 --standoff 400.0";
  ASSERT_EQ(run(a + " --shard 0/2 --out " + (dir_ / "a").string()).exit_code, 0);
  ASSERT_EQ(run(b + " --shard 1/2 --out " + (dir_ / "b").string()).exit_code, 0);
  const CliRun m = run("experiment merge " + (dir_ / "m").string() + " " + (dir_ / "a").string() +
                       " " + (dir_ / "b").string());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  ASSERT_EQ(run(a + " --out " + (dir_ / "one").string()).exit_code, 0);
  expectSameResults(dir_ / "one", dir_ / "m", 2);
  // A value that differs is still refused.
  ASSERT_EQ(run("evaluate-connector --trials 4 --seed 4 --detector classic --shard 1/2 --out " +
                (dir_ / "c").string())
                .exit_code,
            0);
  expectOneLineError(run("experiment merge " + (dir_ / "m2").string() + " " +
                         (dir_ / "a").string() + " " + (dir_ / "c").string()),
                     "field 'options': does not belong with");
}

TEST_F(CliShard, AShardPastTheTimeoutIsKilledAndNamedWithItsRerunCommand) {
  // Shard 0 already done by hand (so its process only re-reads its rows); shard 1's one
  // docking run takes far longer than the 3 s limit.
  const std::string sweep = "experiment docking-sweep --runs 2 --timeout 20 --seed 5";
  const fs::path out = dir_ / "t";
  ASSERT_EQ(run(sweep + " --shard 0/2 --out " + (out / "shards/0").string()).exit_code, 0);
  const std::string rows0 = slurp(out / "shards/0/rows.jsonl");
  const auto t0 = std::chrono::steady_clock::now();
  const CliRun r = run(sweep + " --jobs 2 --shard-timeout-s 3 --out " + out.string());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_NE(r.exit_code, 0);
  EXPECT_LT(s, 15.0) << "the killed shard held the run";
  const std::string rerun =
      "vdock experiment docking-sweep --runs 2 --seed 5 --timeout 20 --shard 1/2 --out " +
      (out / "shards/1").string();
  EXPECT_NE(r.err.find("shard 1/2 did not finish within --shard-timeout-s 3 and was killed; "
                       "trials not finished: 1 (1 of 1); log " +
                       (out / "shards/1/log.txt").string() + "; re-run: " + rerun),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("shard 0/2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1 of 2 shards did not finish"), std::string::npos) << r.err;
  // Nothing merged, nothing lost: shard 0's rows as they were, shard 1 not completed.
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_EQ(slurp(out / "shards/0/rows.jsonl"), rows0);
  EXPECT_FALSE(nlohmann::json::parse(slurp(out / "shards/1/shard.json"))["completed"].get<bool>());
  // The printed command finishes the shard; then the merge is whole.
  const CliRun again = run(rerun.substr(std::string("vdock ").size()));
  ASSERT_EQ(again.exit_code, 0) << again.err;
  const CliRun m = run("experiment merge " + out.string() + " " + (out / "shards/0").string() +
                       " " + (out / "shards/1").string());
  ASSERT_EQ(m.exit_code, 0) << m.err;
  EXPECT_TRUE(fs::exists(out / "summary.json"));
  expectOneLineError(run(sweep + " --shard-timeout-s 3 --out " + (dir_ / "x").string()),
                     "--shard-timeout-s: needs --jobs");
}

// Runs a 4-shard docking sweep through a real one-host Slurm cluster (sbatch array + merge
// job), compared with the unsharded run. Needs root and Debian's slurm-wlm and munge
// (scripts/setup.sh installs them); skipped only when their binaries are absent.
TEST_F(CliShard, DockingSweepThroughSlurmEqualsTheUnshardedRun) {
  if (std::system("command -v slurmctld >/dev/null && command -v sbatch >/dev/null && command "
                  "-v munged >/dev/null") != 0)
    GTEST_SKIP() << "slurm-wlm / munge not installed (scripts/setup.sh installs them)";
  // The cluster's folder is short: munged's socket path must stay under 108 bytes, which
  // the scratch folder's long name would exceed.
  std::string cluster_template = (fs::temp_directory_path() / "vdslurm.XXXXXX").string();
  ASSERT_NE(::mkdtemp(cluster_template.data()), nullptr);
  const fs::path cluster = cluster_template;
  const std::string env = "VDOCK_SLURM_DIR=" + cluster.string() +
                          " VDOCK_SLURM_PORT=" + std::to_string(7817 + ::getpid() % 500 * 2);
  const std::string script = VDOCK_SOURCE_DIR "/scripts/slurm-local.sh";
  ASSERT_EQ(
      std::system(
          (env + " bash " + script + " start >" + (dir_ / "start.txt").string() + " 2>&1").c_str()),
      0)
      << slurp(dir_ / "start.txt");
  struct Stop {
    std::string cmd;
    fs::path cluster;
    ~Stop() {
      (void)std::system(cmd.c_str());
      std::error_code ec;
      fs::remove_all(cluster, ec);
    }
  } stop{env + " bash " + script + " stop", cluster};
  const std::string slurm_env = "SLURM_CONF=" + (cluster / "slurm.conf").string();
  const std::string sweep = "experiment docking-sweep --runs 4 --timeout 3 --seed 7";
  const CliRun sub = run(sweep + " --shards 4 --slurm --submit --time 00:05:00 --mem 500M --out " +
                             (dir_ / "slurm").string(),
                         "env " + slurm_env + " ");
  ASSERT_EQ(sub.exit_code, 0) << sub.err;
  EXPECT_NE(sub.out.find("submitted array job"), std::string::npos) << sub.out;
  const std::string array = slurp(dir_ / "slurm/slurm/array.sbatch");
  EXPECT_NE(array.find("#SBATCH --array=0-3"), std::string::npos) << array;
  EXPECT_NE(array.find("--shard \"$SLURM_ARRAY_TASK_ID/4\""), std::string::npos) << array;
  // Meanwhile, the unsharded run.
  ASSERT_EQ(run(sweep + " --out " + (dir_ / "one").string()).exit_code, 0);
  const auto t0 = std::chrono::steady_clock::now();
  while (!fs::exists(dir_ / "slurm/summary.json") &&
         std::chrono::steady_clock::now() - t0 < std::chrono::seconds(90))
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
  ASSERT_TRUE(fs::exists(dir_ / "slurm/summary.json"))
      << "no merged result after 90 s; merge log: " << slurp(dir_ / "slurm/slurm/merge.log")
      << "; shard 0 log: " << slurp(dir_ / "slurm/slurm/shard_0.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the merge's last files
  for (int i = 0; i < 4; ++i)
    EXPECT_TRUE(fs::exists(dir_ / "slurm/shards" / std::to_string(i) / "rows.jsonl")) << i;
  fs::remove_all(dir_ / "slurm/slurm");  // the scripts and logs, not results
  expectSameResults(dir_ / "one", dir_ / "slurm");
  expectSameResults(dir_ / "slurm", dir_ / "one");
}

}  // namespace
