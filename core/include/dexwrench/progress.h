// Progress of long work on stderr: "label  [=====>    ] 42/100  3.1 s  ETA 4.3 s".
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

namespace dexwrench {

class Progress {
 public:
  // Prints nothing when `quiet` or when stderr is not a terminal and CI is set.
  // `done`: steps finished before this process (a resumed job); the ETA counts only the
  // rate of this process's own steps.
  Progress(std::string label, std::int64_t total, bool quiet = false, std::int64_t done = 0);
  ~Progress();
  void advance(std::int64_t steps = 1);
  void finish();

 private:
  void draw(bool final);
  std::string label_;
  std::int64_t total_, done_ = 0, first_ = 0;
  bool enabled_, finished_ = false, tty_;
  std::chrono::steady_clock::time_point start_, last_draw_;
};

}  // namespace dexwrench
