// The only file of the dataset job that talks to the registry.
#include <memory>

#include "dataset_job.h"
#include "dexwrench/registry.h"

namespace dexwrench::plugins {

void register_dataset(Registry& registry) {
  registry.add<Job>({"job.dataset",
                     "grasps on thousands of objects: batched synthesis, simulation overlapped with it, one "
                     "file per object committed atomically (resumes after any kill), MPI ranks or shards",
                     DatasetJob::keys(),
                     [&registry](const Config& config) { return std::make_unique<DatasetJob>(registry, config); }});
}

}  // namespace dexwrench::plugins
