#include "workers.h"

#include <cstdlib>
#include <string>

#include "dexwrench/error.h"

#ifdef DEXWRENCH_WITH_MPI
#include <mpi.h>
#endif

namespace dexwrench::dataset {
namespace {

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::atoi(v) : fallback;
}

// Launched by an MPI starter with several processes?
int launched_size() {
  const int size = env_int("OMPI_COMM_WORLD_SIZE", env_int("PMI_SIZE", env_int("PMIX_SIZE", 1)));
  return size > 1 ? size : 1;
}

class Alone final : public Workers {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  int local_size() const override { return 1; }
  std::int64_t next(std::int64_t units) override { return next_ < units ? next_++ : -1; }
  void barrier() override {}
  std::vector<std::string> gather(const std::string& text) override { return {text}; }
  std::string description() const override { return "one process"; }

 private:
  std::int64_t next_ = 0;
};

#ifdef DEXWRENCH_WITH_MPI
void check(int code, const char* what) {
  if (code != MPI_SUCCESS) throw Error(std::string("MPI: ") + what + " failed (code " + std::to_string(code) + ")");
}

// A counter in rank 0's memory, advanced by one-sided fetch-and-add: no rank has to stop
// and deal (rank 0 works like the others).
class Mpi final : public Workers {
 public:
  Mpi() {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    MPI_Comm local;
    MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &local);
    MPI_Comm_size(local, &local_size_);
    MPI_Comm_free(&local);
    check(MPI_Win_allocate(rank_ == 0 ? sizeof(std::int64_t) : 0, sizeof(std::int64_t), MPI_INFO_NULL,
                           MPI_COMM_WORLD, &counter_memory_, &window_),
          "MPI_Win_allocate");
    if (rank_ == 0) {
      MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window_);
      *static_cast<std::int64_t*>(counter_memory_) = 0;
      MPI_Win_unlock(0, window_);
    }
    MPI_Barrier(MPI_COMM_WORLD);
  }
  ~Mpi() override {
    MPI_Win_free(&window_);
    MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int local_size() const override { return local_size_; }
  std::int64_t next(std::int64_t units) override {
    const std::int64_t one = 1;
    std::int64_t got = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window_);
    MPI_Fetch_and_op(&one, &got, MPI_INT64_T, 0, 0, MPI_SUM, window_);
    MPI_Win_unlock(0, window_);
    return got < units ? got : -1;
  }
  void barrier() override { MPI_Barrier(MPI_COMM_WORLD); }
  std::vector<std::string> gather(const std::string& text) override {
    int length = static_cast<int>(text.size());
    std::vector<int> lengths(size_), offsets(size_);
    MPI_Gather(&length, 1, MPI_INT, lengths.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    std::string all;
    if (rank_ == 0) {
      int total = 0;
      for (int r = 0; r < size_; ++r) offsets[r] = total, total += lengths[r];
      all.resize(total);
    }
    MPI_Gatherv(text.data(), length, MPI_CHAR, all.data(), lengths.data(), offsets.data(), MPI_CHAR, 0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    if (rank_ == 0)
      for (int r = 0; r < size_; ++r) out.push_back(all.substr(offsets[r], lengths[r]));
    return out;
  }
  void abort_all() override { MPI_Abort(MPI_COMM_WORLD, 1); }
  std::string description() const override {
    return std::to_string(size_) + " MPI ranks (" + std::to_string(local_size_) + " on this host)";
  }

 private:
  int rank_ = 0, size_ = 1, local_size_ = 1;
  void* counter_memory_ = nullptr;
  MPI_Win window_{};
};
#endif

}  // namespace

bool mpi_built() {
#ifdef DEXWRENCH_WITH_MPI
  return true;
#else
  return false;
#endif
}

std::unique_ptr<Workers> start_workers(const std::string& where) {
  if (launched_size() == 1) return std::make_unique<Alone>();
#ifdef DEXWRENCH_WITH_MPI
  return std::make_unique<Mpi>();
#else
  throw Error(where + ": launched as one of " + std::to_string(launched_size()) +
              " MPI processes, but this dexwrench was built without MPI (install libopenmpi-dev and "
              "rebuild; or use --shard I/N, one process per shard)");
#endif
}

}  // namespace dexwrench::dataset
