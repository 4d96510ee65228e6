// job.dataset: grasps on thousands of objects (`dexwrench dataset PIPELINE.json`).
//
// The pipeline is a synthesis pipeline (every key of job.synthesis; `batch` is the grasps
// per object) plus the dataset's keys. Objects are synthesized `objects_per_batch` at a
// time (one GPU launch on the CUDA backend), each object from its own seed; each finished
// batch is measured, simulated and written by a pool of threads while the next batch
// synthesizes. Every object is committed on its own (OUTPUT/objects/NAME.npz, written
// whole and renamed), so the same command after a kill goes on where it stopped.
// Several processes share the work through MPI or --shard I/N (docs/dataset.md).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/job.h"

namespace dexwrench {

class Registry;
namespace dataset {
class Workers;
}

class DatasetJob final : public Job {
 public:
  static std::vector<ConfigKey> keys();
  DatasetJob(const Registry& registry, const Config& config);
  int run(const JobContext& context) override;

 private:
  int run_with(const JobContext& context, dataset::Workers& workers);
  std::string synthesis_;  // the synthesis pipeline's keys, JSON text
  std::string identity_;   // what makes objects of two runs the same (resume check), JSON text
  std::string name_, title_, method_, output_, paper_;
  std::int64_t per_batch_, threads_;
  int shard_ = 0, shards_ = 1;
  bool resume_;
  std::uint64_t seed_;
};

}  // namespace dexwrench
