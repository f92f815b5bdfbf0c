#pragma once
// Subcommands of the vdock tool register themselves: each cmd_*.cc defines a static
// CommandRegistration whose setup function adds a CLI11 subcommand and sets its
// callback. main.cc never needs editing to add a job.

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace vdock::app {

using CommandSetup = std::function<void(CLI::App& root)>;

struct CommandRegistration {
  CommandRegistration(std::string name, CommandSetup setup);
};

struct RegisteredCommand {
  std::string name;
  CommandSetup setup;
};

std::vector<RegisteredCommand>& commandRegistry();

// `vdock experiment <name>`: several files can each add a sub-subcommand under the one
// `experiment` command (cmd_experiment.cc creates it). In cmd_experiment_<name>.cc:
//   const ExperimentRegistration kMine("mine", [](CLI::App& experiment) {
//     auto* cmd = experiment.add_subcommand("mine", "...");
//     cmd->callback([] { ... });
//   });
// The setup receives the `experiment` CLI::App, not the root.
struct ExperimentRegistration {
  ExperimentRegistration(std::string name, CommandSetup setup);
};

std::vector<RegisteredCommand>& experimentRegistry();

// A CSV field: as is, or quoted with inner quotes doubled when it holds a comma, a
// quote or a newline (RFC 4180).
inline std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace vdock::app
