// vdock: vision-guided docking. One tool, a subcommand per job; `vdock --help` lists them.

#include <algorithm>
#include <iostream>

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

int main(int argc, char** argv) {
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
