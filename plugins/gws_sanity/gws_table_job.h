// job.gws_table: the sanity check of GWS estimators (paper Sec. V-A, Tables I-II).
//
// For each column (a contact count m and a `gws` method) it draws test cases (m contact
// points sampled on the surface of each object, one friction coefficient per case,
// resampled until force closure), runs the method on every case and measures
//   RLE  mean relative length error of (a random subset of) its points (x 1e-2),
//   SP   sparsity: mean min angle from uniform probe directions to its points (rad),
//   t    wall time per case (ms), and its epsilon,
// then prints the table beside the paper's numbers and writes table.md / table.json.
#pragma once

#include <memory>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "dexwrench/config.h"
#include "dexwrench/contact_model.h"
#include "dexwrench/gws_method.h"
#include "dexwrench/job.h"
#include "dexwrench/mesh.h"

namespace dexwrench {

class Registry;

class GwsTableJob final : public Job {
 public:
  GwsTableJob(const Registry& registry, const Config& config);
  int run(const JobContext& context) override;

  struct Column {
    std::string label;
    int m = 5;
    std::int64_t cases = 0;  // this column's cases (<= the job's)
    std::unique_ptr<GwsMethod> method;
    double paper_rle = 0, paper_sp = 0, paper_t_ms = 0;  // NaN: not reported
  };
  struct Case {
    std::string object;
    double mu = 0.5;
    std::vector<double> p, n;  // [m][3]
    int attempts = 0;
  };

 private:
  std::vector<Case> make_cases(int m) const;

  std::string title_, output_;
  std::vector<TriangleMesh> objects_;
  std::vector<double> mus_;
  std::int64_t cases_, rle_points_, sp_probes_, max_attempts_;
  std::uint64_t seed_;
  bool force_closure_;
  std::unique_ptr<ContactModel> truth_;
  std::vector<Column> columns_;
};

}  // namespace dexwrench
