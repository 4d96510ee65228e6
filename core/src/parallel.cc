#include "dexwrench/parallel.h"

#include <exception>

namespace dexwrench {

void parallel_for(std::int64_t n, const std::function<void(std::int64_t)>& body, bool parallel) {
  std::exception_ptr failure;
#pragma omp parallel for schedule(dynamic) if (parallel && n > 1)
  for (std::int64_t i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
#pragma omp critical(dexwrench_parallel_for)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace dexwrench
