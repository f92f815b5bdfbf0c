#pragma once
// Typed errors raised at vdock's boundaries (files, command line, devices).
//
// Every message names the source (a file path or an option) and the field, and
// says what was expected, so that the command-line tool can print it as one line.

#include <stdexcept>
#include <string>

namespace vdock {

// Bad input from outside: a file that cannot be read, a field that is missing or
// out of range, an option that makes no sense.
class InputError : public std::runtime_error {
 public:
  InputError(const std::string& source, const std::string& field, const std::string& what)
      : std::runtime_error(source + (field.empty() ? "" : ": field '" + field + "'") + ": " + what),
        source_(source),
        field_(field) {}

  const std::string& source() const { return source_; }
  const std::string& field() const { return field_; }

 private:
  std::string source_;
  std::string field_;
};

// Throws InputError(source, prefix + field, what) for an options struct's validate()
// message "field: what"; does nothing when the message is empty (the options are valid).
inline void throwIfInvalid(const std::string& validate_message, const std::string& source,
                           const std::string& field_prefix = "") {
  if (validate_message.empty()) return;
  const size_t colon = validate_message.find(':');
  throw InputError(
      source, field_prefix + validate_message.substr(0, colon),
      colon == std::string::npos ? validate_message : validate_message.substr(colon + 2));
}

// A device or stream that failed while running (camera unplugged, video ended badly).
class DeviceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vdock
