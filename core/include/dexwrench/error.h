// dexwrench errors.
//
// Two tiers, as in Drake: user input (files, JSON, numbers) is checked always and
// reported with an `Error` whose message names where the bad value came from
// (`pipeline.json: contact.delta_deg: expected a number in [0, 45], got 60`);
// internal invariants are plain asserts.
#pragma once

#include <stdexcept>
#include <string>

namespace dexwrench {

// An error caused by the user's input. The CLI prints `what()` and exits non-zero.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Prefixes `context` (a file name or a JSON path) to an error's message. An Error stays
// an Error (the user's input: exit 1); any other exception stays internal (a defect:
// exit 3) and std::bad_alloc passes unchanged.
[[noreturn]] void rethrow_with_context(const std::string& context);

// Throws Error(message) unless `condition` holds.
inline void require(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}

}  // namespace dexwrench
