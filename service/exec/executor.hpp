#pragma once
/// Where simulations run. The campaign orchestrator hands jobs to an Executor and collects
/// results; the in-process worker pool and the Slurm executor implement the same interface.

#include <cstdint>
#include <vector>

#include "service/exec/point_job.hpp"

namespace soilcal::service {

struct ProgressUpdate {
  std::int64_t run_id = 0;
  double fraction = 0;
  std::string phase;
};

class Executor {
 public:
  virtual ~Executor() = default;
  /// How many more jobs it takes now.
  virtual int free_slots() const = 0;
  virtual void submit(PointJob job) = 0;
  /// Results finished since the last call (each exactly once).
  virtual std::vector<PointResult> take_results() = 0;
  /// Latest progress of running jobs since the last call.
  virtual std::vector<ProgressUpdate> take_progress() = 0;
  /// Asks a submitted job to stop; its result comes back as not ok ("cancelled").
  virtual void cancel(std::int64_t run_id) = 0;
  /// Jobs submitted and not yet taken back as results.
  virtual int in_flight() const = 0;
};

}  // namespace soilcal::service
