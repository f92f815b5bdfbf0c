#pragma once
// Sharded experiments: a trial-based experiment is a list of independent trials numbered
// 0..total-1, each seeded by its number alone, so any subset runs in any process and the
// rows merge into what one process writes. Trial t belongs to shard t % N. A shard folder
// holds shard.json (the manifest; "completed" true only when written last),
// rows.jsonl.partial (a line per finished trial, flushed: a killed shard keeps them and a
// re-run does only the rest), rows.jsonl and files/. A folder without a completed manifest
// never counts as done. Failure: InputError naming the file and field of a malformed
// manifest, or the first folder that disagrees at the merge. In full: docs/scale.md.

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace vdock::experiment {

struct ShardSpec {
  int index = 0;  // 0 <= index < count
  int count = 1;  // >= 1
  bool owns(int trial) const { return trial % count == index; }
  std::string str() const { return std::to_string(index) + "/" + std::to_string(count); }
};

// Parses "I/N" (0 <= I < N, N >= 1); throws InputError naming `option` otherwise.
ShardSpec parseShardSpec(const std::string& text, const std::string& option = "--shard");

// "1, 5, 9": trial ids for a message (the first 20, then "... (K more)").
std::string shardTrialList(const std::vector<int>& trials);

// The trials of 0..total-1 that `shard` owns, ascending.
std::vector<int> shardTrials(const ShardSpec& shard, int total);

// The identity of this build: the git commit the build was configured at (informational,
// "unknown" outside a git checkout) and a hash of the running executable (the check).
std::string buildCommit();
std::string buildId();

struct ShardManifest {
  std::string experiment;  // "docking-sweep"
  // The command words before the options: {"experiment", "docking-sweep"}, or
  // {"evaluate-connector"} for a top-level command (empty, or absent from older
  // manifests: the former).
  std::vector<std::string> command;
  nlohmann::json options;         // canonical: {"--runs": ["4"], ...}, only the options given
  std::vector<std::string> args;  // the same as a command line (after `vdock experiment X`)
  nlohmann::json seed;            // the experiment's --seed when it has one, else null
  std::string commit, build;      // buildCommit(), buildId()
  ShardSpec shard;
  int total_trials = 0;
  std::vector<int> trials;  // the trials written (in the completed manifest)
  bool completed = false;
};

nlohmann::json shardManifestJson(const ShardManifest& m);
// Reads DIR/shard.json; throws InputError naming the file and field.
ShardManifest readShardManifest(const std::filesystem::path& dir);

// The command that runs shard `shard` of the manifest's experiment into `dir`:
// "vdock COMMAND... ARGS... --shard I/N --out DIR" (arguments shell-quoted as needed).
std::string shardCommand(const ShardManifest& m, const ShardSpec& shard,
                         const std::filesystem::path& dir);
// A shell word: as is when it is safe, else in single quotes.
std::string shellQuote(const std::string& word);

// Writes one shard's rows into `dir`. The constructor writes the incomplete manifest; when
// the folder holds an earlier run of the same shard (same experiment, options, build and
// shard), its finished rows are kept and done() names them; otherwise the folder's rows
// are discarded. Throws InputError naming the folder when it cannot be written.
class ShardWriter {
 public:
  ShardWriter(std::filesystem::path dir, ShardManifest manifest);
  const std::set<int>& done() const { return done_; }
  void add(int trial, const nlohmann::json& row);  // appends and flushes one line
  void finish();  // renames the rows, writes the completed manifest last
  std::filesystem::path filesDir() const { return dir_ / "files"; }

 private:
  std::filesystem::path dir_;
  ShardManifest manifest_;
  std::set<int> done_;
};

// The trials of `shard` (of `total`) that `dir` holds no finished row of, ascending (all
// of them when the folder holds none); reads the rows files as a resumed shard would.
std::vector<int> unfinishedShardTrials(const std::filesystem::path& dir, const ShardSpec& shard,
                                       int total);

// Completed shards read back, rows in trial order (rows[t] is trial t's).
struct MergedShards {
  ShardManifest manifest;  // the first folder's (trials and shard index aside)
  std::vector<nlohmann::json> rows;
  std::vector<std::filesystem::path> dirs;
};

// Reads the shard folders and checks that they belong together: the same experiment,
// options, seed, build, shard count and trial count (an InputError names the first folder
// that differs, the field and both values); no trial twice (names the trial and both
// folders); no trial missing (names the missing trials, the shards they belong to, and
// the command that re-runs each such shard). A folder whose manifest is not completed
// counts as holding none of its trials.
MergedShards readShards(const std::vector<std::filesystem::path>& dirs);

// Row numbers that survive JSON exactly: a finite double as a number (printed to
// round-trip), NaN and the infinities as "nan", "inf", "-inf"; and back.
nlohmann::json rowNumber(double v);
double rowDouble(const nlohmann::json& j);

// Copies each shard's files/ into `out` (the merged output), keeping relative paths.
void copyShardFiles(const MergedShards& merged, const std::filesystem::path& out);

}  // namespace vdock::experiment
