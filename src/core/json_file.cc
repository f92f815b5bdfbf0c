#include "core/json_file.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"

namespace vdock {

nlohmann::json readJsonFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "", "cannot open file");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(path.string(), "", std::string("not valid JSON: ") + e.what());
  }
}

void writeTextFile(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string(), "", "cannot write file");
    out << text;
    out.flush();
    if (!out) throw InputError(path.string(), "", "write failed");
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError(path.string(), "", "cannot rename temporary file: " + ec.message());
}

void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& value, int indent) {
  writeTextFile(path, value.dump(indent) + "\n");
}

double requireNumber(const nlohmann::json& object, const std::string& field,
                     const std::string& source) {
  if (!object.is_object() || !object.contains(field))
    throw InputError(source, field, "missing (expected a number)");
  const auto& v = object.at(field);
  if (!v.is_number()) throw InputError(source, field, "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) throw InputError(source, field, "expected a finite number");
  return d;
}

Eigen::Vector3d requireVector3(const nlohmann::json& object, const std::string& field,
                               const std::string& source) {
  if (!object.is_object() || !object.contains(field))
    throw InputError(source, field, "missing (expected [x, y, z])");
  const auto& v = object.at(field);
  if (!v.is_array() || v.size() != 3) throw InputError(source, field, "expected [x, y, z]");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) throw InputError(source, field, "expected three numbers");
    out[i] = v[i].get<double>();
    if (!std::isfinite(out[i])) throw InputError(source, field, "expected finite numbers");
  }
  return out;
}

std::string requireString(const nlohmann::json& object, const std::string& field,
                          const std::string& source) {
  if (!object.is_object() || !object.contains(field))
    throw InputError(source, field, "missing (expected a string)");
  const auto& v = object.at(field);
  if (!v.is_string()) throw InputError(source, field, "expected a string");
  return v.get<std::string>();
}

double lengthUnitsToMm(const nlohmann::json& object, const std::string& source) {
  if (!object.contains("units")) return 1.0;
  const std::string units = requireString(object, "units", source);
  if (units == "m") return 1000.0;
  if (units != "mm") throw InputError(source, "units", "expected \"mm\" or \"m\"");
  return 1.0;
}

}  // namespace vdock
