/**
 * @file Status.h
 * @brief Errors reported as values: success, or a message naming the problem.
 */
#ifndef strainmorph_Status_h
#define strainmorph_Status_h

#include <sstream>
#include <string>
#include <utility>

namespace strainmorph
{
/// Success, or a failure with a message for the user.
struct Status
{
  bool ok = true;
  std::string message;

  static Status success() { return {}; }
  static Status failure(std::string message) { return { false, std::move(message) }; }
};

/// A failure whose message is parts streamed one after the other.
template <typename... Parts>
Status failureOf(const Parts&... parts)
{
  std::ostringstream message;
  (message << ... << parts);
  return Status::failure(message.str());
}
} // namespace strainmorph

#endif
