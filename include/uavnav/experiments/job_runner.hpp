// Runs independent jobs on a thread pool (and across MPI ranks), one result file per job.
// Each finished job's result is written atomically to results_dir/<key>.json, so an
// interrupted run loses nothing finished; a rerun skips jobs whose file is there.
// Results come back in job order, so the outputs do not depend on threads or ranks.
#pragma once

#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "uavnav/experiments/experiment.hpp"

namespace uavnav::experiments {

using JobFunction = std::function<nlohmann::json(const JobSpec&)>;

struct RunnerOptions {
  int threads = 1;
  std::string results_dir;   // where <key>.json files go
  bool progress_bar = false; // a redrawn line on a terminal; plain log lines otherwise
  bool quiet = false;
};

struct RunnerReport {
  int total = 0;
  int skipped = 0;  // already finished before this run
  int ran = 0;      // over all MPI ranks
  int failed = 0;
  int threads = 0;  // threads this rank used (at most the jobs it had to run)
  std::vector<std::string> failures;  // "key: message"
};

// Runs the jobs of this process (all of them, or under MPI this rank's share) and returns
// every job's result in job order (on MPI rank 0; other ranks get an empty vector).
// Throws InputError when a job failed, after all other jobs finished.
std::vector<nlohmann::json> run_jobs(const std::vector<JobSpec>& jobs, const JobFunction& job_fn,
                                     const RunnerOptions& options, RunnerReport* report = nullptr);

// MPI: initialised once per process when launched by mpirun/srun (and built with MPI).
struct MpiContext {
  int rank = 0;
  int size = 1;
  bool active = false;
};
const MpiContext& mpi_context();  // initialises MPI on first call when under a launcher
void mpi_finalize();              // call once at the end of main (no-op without MPI)

}  // namespace uavnav::experiments
