#pragma once

#include <dds/dds.h>

#include <stdexcept>
#include <string>
#include <string_view>

namespace swarm::dds {

// A failed Cyclone DDS call, with the operation that failed and Cyclone's own reason.
class DdsError : public std::runtime_error {
 public:
  DdsError(const std::string& operation, dds_return_t code)
      : std::runtime_error(operation + ": " + dds_strretcode(code)), code_(code) {}
  dds_return_t code() const { return code_; }

 private:
  dds_return_t code_;
};

// Throws the DdsError for a failed call: "`operation` `subject`: Cyclone's reason". Out of the
// callers' line so that they build no string unless something failed.
[[noreturn, gnu::cold, gnu::noinline]] inline void ThrowDdsError(dds_return_t code,
                                                                 std::string_view operation,
                                                                 std::string_view subject) {
  std::string what(operation);
  if (!subject.empty()) what.append(" ").append(subject);
  throw DdsError(what, code);
}

// Returns `result` when it is a valid entity or a non-negative count; throws DdsError naming
// `operation` and `subject` (a topic name, say) otherwise. Every C call's result goes through
// this, hot paths included: nothing is allocated on success.
inline dds_return_t Check(dds_return_t result, std::string_view operation,
                          std::string_view subject = {}) {
  if (result < 0) [[unlikely]] ThrowDdsError(result, operation, subject);
  return result;
}

}  // namespace swarm::dds
