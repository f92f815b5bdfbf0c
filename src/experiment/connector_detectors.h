#pragma once
// The connector detectors an experiment can run, by name. A detector is a function of
// one 8-bit BGR (or grey) image; a factory makes one for a connector model.
//
// "classic" (vision/connector_detector.h) is always there. Other detectors join by
// registering a factory, e.g. the learned detector of src/learn, from any layer that
// links vdock_experiment or from the vdock app:
//
//   static const vdock::experiment::ConnectorDetectorRegistration kLearned(
//       "learned", [](const vdock::ConnectorModel& model) {
//         return vdock::experiment::ConnectorDetectorFn(
//             [detector = LearnedConnectorDetector(weights, model)](const cv::Mat& bgr) {
//               return detector.detect(bgr);
//             });
//       });
//
// (A static registration object in a static library is linked only when something in
// its translation unit is used: put it in the vdock app, e.g. apps/vdock/cmd_*.cc, or
// call registerConnectorDetector from code that runs.)

#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "target/connector_model.h"
#include "vision/connector_detector.h"

namespace vdock::experiment {

using ConnectorDetectorFn = std::function<ConnectorDetection(const cv::Mat& bgr)>;
using ConnectorDetectorFactory = std::function<ConnectorDetectorFn(const ConnectorModel& model)>;

// Adds (or replaces) the detector `name`.
void registerConnectorDetector(const std::string& name, ConnectorDetectorFactory factory);

struct ConnectorDetectorRegistration {
  ConnectorDetectorRegistration(const std::string& name, ConnectorDetectorFactory factory) {
    registerConnectorDetector(name, std::move(factory));
  }
};

// The registered names, sorted ("classic" always among them).
std::vector<std::string> connectorDetectorNames();

bool hasConnectorDetector(const std::string& name);

// The detector `name` for `model`. Throws InputError(source, "", ...) naming the
// detector and the ones available when there is no such detector, e.g.
// "--detectors: detector 'learned' is not in this build (available: classic)".
ConnectorDetectorFn makeConnectorDetector(const std::string& name, const ConnectorModel& model,
                                          const std::string& source = "--detectors");

// A comma-separated list ("classic,learned") checked against the registry; throws
// InputError for an empty list, an empty or repeated name, or an unknown detector.
std::vector<std::string> parseDetectorList(const std::string& text,
                                           const std::string& source = "--detectors");

}  // namespace vdock::experiment
