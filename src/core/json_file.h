#pragma once
// Reading and writing JSON files with errors that name the file and the field.

#include <filesystem>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace vdock {

// Parses a JSON file; throws InputError naming the file on a missing file or a syntax error.
nlohmann::json readJsonFile(const std::filesystem::path& path);

// Writes `value` to `path` atomically (a temporary file renamed over the target), so
// that a crash never leaves a half-written result.
void writeJsonFile(const std::filesystem::path& path, const nlohmann::json& value, int indent = 2);

// Writes any text atomically, as writeJsonFile does.
void writeTextFile(const std::filesystem::path& path, const std::string& text);

// Field accessors for an object read from `source`. Each throws InputError naming
// source and field when the field is missing or of the wrong type or not finite.
double requireNumber(const nlohmann::json& object, const std::string& field,
                     const std::string& source);
Eigen::Vector3d requireVector3(const nlohmann::json& object, const std::string& field,
                               const std::string& source);
std::string requireString(const nlohmann::json& object, const std::string& field,
                          const std::string& source);

// The millimetres-per-unit of an optional "units" field: 1 for "mm" (or absent), 1000
// for "m"; anything else is an InputError naming the field.
double lengthUnitsToMm(const nlohmann::json& object, const std::string& source);

}  // namespace vdock
