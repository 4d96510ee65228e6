// The processes that build one dataset together: MPI ranks (`mpirun -np N dexwrench dataset
// ...`, when this build has MPI) or this process alone. Batches of objects are dealt out
// dynamically through a shared counter, so a slow rank takes fewer.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dexwrench::dataset {

class Workers {
 public:
  virtual ~Workers() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  // Processes of this job on this host (for sharing its cores).
  virtual int local_size() const = 0;
  // The next unit of work in [0, units), each dealt once over all processes; -1 when none is left.
  virtual std::int64_t next(std::int64_t units) = 0;
  virtual void barrier() = 0;
  // Every process's `text`, on rank 0 (elsewhere empty).
  virtual std::vector<std::string> gather(const std::string& text) = 0;
  virtual std::string description() const = 0;
  // Ends every process after an error on one (others would wait for it forever).
  virtual void abort_all() {}
};

// MPI when launched by mpirun (OMPI_COMM_WORLD_SIZE or PMI_SIZE > 1) and built with it;
// throws Error (prefixed by `where`) when launched by mpirun without MPI support built in.
std::unique_ptr<Workers> start_workers(const std::string& where);

// True when this build has MPI support.
bool mpi_built();

}  // namespace dexwrench::dataset
