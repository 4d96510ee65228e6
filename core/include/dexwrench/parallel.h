// body(i) for i in [0, n) on the OpenMP threads (dynamic schedule), for coarse work items
// (an object, a pose's metrics). The first exception a body throws is rethrown here after
// the loop (an exception may not leave an OpenMP region); the other items still run.
// With `parallel` false, or inside another parallel region, the loop runs on this thread.
#pragma once

#include <cstdint>
#include <functional>

namespace dexwrench {

void parallel_for(std::int64_t n, const std::function<void(std::int64_t)>& body, bool parallel = true);

}  // namespace dexwrench
