vdock_add_library(vdock_core SOURCES json_file.cc pose_json.cc DEPS Eigen3::Eigen nlohmann_json::nlohmann_json)
