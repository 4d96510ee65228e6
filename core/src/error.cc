#include "dexwrench/error.h"

#include <exception>
#include <new>

namespace dexwrench {

void rethrow_with_context(const std::string& context) {
  try {
    throw;
  } catch (const Error& e) {
    throw Error(context + ": " + e.what());
  } catch (const std::bad_alloc&) {
    throw;  // the CLI reports running out of memory as such
  } catch (const std::exception& e) {
    // Not the user's input but a defect: it stays internal (exit 3), with the context.
    throw std::runtime_error(context + ": " + e.what());
  }
}

}  // namespace dexwrench
