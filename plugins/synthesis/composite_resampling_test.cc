// CompositeResampling: the energies' random states as one, for both synthesis problems.
#include "composite_resampling.h"

#include <gtest/gtest.h>

#include <string>
#include <utility>
#include <vector>

namespace dexwrench {
namespace {

// Logs its calls into a shared log, tagged with its name.
class LoggingPart final : public Resampling {
 public:
  LoggingPart(std::string name, std::vector<std::string>& log) : name_(std::move(name)), log_(log) {}
  void propose(std::uint64_t seed, std::int64_t batch) override {
    log_.push_back(name_ + " propose " + std::to_string(seed) + " " + std::to_string(batch));
  }
  void settle(const unsigned char* keep, std::int64_t batch) override {
    std::string mask;
    for (std::int64_t b = 0; b < batch; ++b) mask += keep[b] ? '1' : '0';
    log_.push_back(name_ + " settle " + mask);
  }

 private:
  std::string name_;
  std::vector<std::string>& log_;
};

TEST(CompositeResampling, IsNullWithoutPartsAndCallsEveryPartInOrder) {
  CompositeResampling composite;
  composite.add(nullptr);  // an energy without a random state
  EXPECT_EQ(composite.or_null(), nullptr);
  std::vector<std::string> log;
  LoggingPart a("a", log), b("b", log);
  composite.add(&a);
  composite.add(nullptr);
  composite.add(&b);
  ASSERT_EQ(composite.or_null(), &composite);
  composite.or_null()->propose(42, 3);
  const unsigned char keep[3] = {1, 0, 1};
  composite.or_null()->settle(keep, 3);
  EXPECT_EQ(log, (std::vector<std::string>{"a propose 42 3", "b propose 42 3", "a settle 101", "b settle 101"}));
}

}  // namespace
}  // namespace dexwrench
