// `vdock experiment`: the parent of the experiment sub-subcommands, each registered
// by its own cmd_experiment_<name>.cc through ExperimentRegistration (command.h).

#include <algorithm>

#include "apps/vdock/command.h"

namespace vdock::app {

std::vector<RegisteredCommand>& experimentRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

ExperimentRegistration::ExperimentRegistration(std::string name, CommandSetup setup) {
  experimentRegistry().push_back({std::move(name), std::move(setup)});
}

namespace {
const CommandRegistration kExperiment("experiment", [](CLI::App& root) {
  auto* cmd = root.add_subcommand("experiment", "Run an experiment (sweeps scored against truth)");
  cmd->require_subcommand(1);
  auto& registry = experimentRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& e : registry) e.setup(*cmd);
});
}  // namespace

}  // namespace vdock::app
