// The n-th iterate of a deterministic map, stopping early where that changes nothing.
#pragma once

#include <Eigen/Core>

namespace dexwrench {

// x after `iterations` steps x <- step(x), bit for bit, but stopping early: once an iterate
// repeats the one before (a fixed point) or the one two before (a cycle of two, as projected
// gradients meet in their last bits), every later iterate is known. The squeeze's solves
// (squeeze.cc) reach one after about half their 500 steps.
template <class Step>
Eigen::VectorXd iterate_exactly(Eigen::VectorXd x, int iterations, Step step) {
  Eigen::VectorXd previous = x, before;
  for (int it = 0; it < iterations; ++it) {
    before.swap(previous);
    previous = x;
    x = step(x);
    if (x == previous) return x;
    // x = iterate it + 1 = iterate it - 1: the two alternate to the end.
    if (it >= 1 && x == before) return (iterations - it - 1) % 2 == 0 ? x : previous;
  }
  return x;
}

}  // namespace dexwrench
