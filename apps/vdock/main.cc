// vdock: vision-guided docking. One tool, a subcommand per job; `vdock --help` lists them.
//
// Built as two binaries when the learn layer exists (apps/vdock/CMakeLists.txt): vdock
// without the commands of the learned detector, which would load libtorch at every start
// (~1 s), and vdock-learn with all commands. vdock runs what it has and hands any other
// command line (including --help and mistakes, so that they list every command) to
// vdock-learn in its own folder, unchanged.

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>

#include <opencv2/core.hpp>

#include "apps/vdock/command.h"
#include "core/error.h"

namespace vdock::app {

std::vector<RegisteredCommand>& commandRegistry() {
  static std::vector<RegisteredCommand> registry;
  return registry;
}

CommandRegistration::CommandRegistration(std::string name, CommandSetup setup) {
  commandRegistry().push_back({std::move(name), std::move(setup)});
}

}  // namespace vdock::app

namespace {

#ifdef VDOCK_FORWARD_BINARY
bool registered(const std::vector<vdock::app::RegisteredCommand>& registry, const char* name) {
  return std::any_of(registry.begin(), registry.end(),
                     [&](const auto& c) { return c.name == name; });
}

// True when this binary has the command argv names (`experiment` needs a named
// experiment of its own: `vdock experiment --help` lists every experiment).
bool servedHere(int argc, char** argv) {
  if (argc < 2 || !registered(vdock::app::commandRegistry(), argv[1])) return false;
  if (std::strcmp(argv[1], "experiment") != 0) return true;
  return argc >= 3 && registered(vdock::app::experimentRegistry(), argv[2]);
}

// Replaces this process by the full binary beside this one; returns only if that fails.
void forwardToFullBinary(char** argv) {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return;
  const std::string full = (self.parent_path() / VDOCK_FORWARD_BINARY).string();
  if (access(full.c_str(), X_OK) != 0) return;
  execv(full.c_str(), argv);
  std::cerr << "vdock: cannot run " << full << ": " << std::strerror(errno) << "\n";
}
#endif

}  // namespace

int main(int argc, char** argv) {
#ifdef VDOCK_FORWARD_BINARY
  if (!servedHere(argc, argv)) forwardToFullBinary(argv);
#endif
  CLI::App app{"vdock: vision-guided docking (stereo marker pose, ROV docking, RGB-D arm docking)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "vdock 0.1.0");
  auto& registry = vdock::app::commandRegistry();
  std::sort(registry.begin(), registry.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  for (auto& cmd : registry) cmd.setup(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const vdock::InputError& e) {
    std::cerr << "vdock: " << e.what() << "\n";
    return 2;
  } catch (const vdock::DeviceError& e) {
    std::cerr << "vdock: device error: " << e.what() << "\n";
    return 3;
  } catch (const cv::Exception& e) {
    std::cerr << "vdock: OpenCV error: " << e.err << " (" << e.func << ")\n";
    return 4;
  } catch (const std::exception& e) {
    std::cerr << "vdock: error: " << e.what() << "\n";
    return 5;
  }
  return 0;
}
