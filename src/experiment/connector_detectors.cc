#include "experiment/connector_detectors.h"

#include <algorithm>
#include <map>
#include <mutex>
#include <sstream>

#include "core/error.h"

namespace vdock::experiment {
namespace {

struct Registry {
  std::mutex mutex;
  std::map<std::string, ConnectorDetectorFactory> factories;
  Registry() {
    factories["classic"] = [](const ConnectorModel& model) {
      return ConnectorDetectorFn(
          [model](const cv::Mat& bgr) { return detectConnectorClassic(bgr, model); });
    };
  }
};

Registry& registry() {
  static Registry r;
  return r;
}

std::string joinedNames() {
  std::string s;
  for (const auto& n : connectorDetectorNames()) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

void registerConnectorDetector(const std::string& name, ConnectorDetectorFactory factory) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.factories[name] = std::move(factory);
}

std::vector<std::string> connectorDetectorNames() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> names;
  for (const auto& [name, factory] : r.factories) names.push_back(name);
  return names;
}

bool hasConnectorDetector(const std::string& name) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  return r.factories.count(name) > 0;
}

ConnectorDetectorFn makeConnectorDetector(const std::string& name, const ConnectorModel& model,
                                          const std::string& source) {
  ConnectorDetectorFactory factory;
  {
    Registry& r = registry();
    std::lock_guard<std::mutex> lock(r.mutex);
    const auto it = r.factories.find(name);
    if (it != r.factories.end()) factory = it->second;
  }
  if (!factory)
    throw InputError(
        source, "",
        "detector '" + name + "' is not in this build (available: " + joinedNames() + ")");
  return factory(model);
}

std::vector<std::string> parseDetectorList(const std::string& text, const std::string& source) {
  std::vector<std::string> names;
  std::stringstream ss(text);
  std::string name;
  while (std::getline(ss, name, ',')) {
    if (name.empty()) throw InputError(source, "", "empty detector name in '" + text + "'");
    if (std::find(names.begin(), names.end(), name) != names.end())
      throw InputError(source, "", "detector '" + name + "' given twice");
    if (!hasConnectorDetector(name))
      throw InputError(
          source, "",
          "detector '" + name + "' is not in this build (available: " + joinedNames() + ")");
    names.push_back(name);
  }
  if (names.empty() || text.back() == ',')
    throw InputError(source, "",
                     "expected a comma-separated list of detectors, got '" + text + "'");
  return names;
}

}  // namespace vdock::experiment
