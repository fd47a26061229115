#include "uavnav/experiments/job_runner.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <thread>

#include "uavnav/core/atomic_file.hpp"
#include "uavnav/core/error.hpp"
#include "uavnav/core/hash.hpp"
#include "uavnav/core/parallel.hpp"
#include "uavnav/env/metrics.hpp"

#ifdef UAVNAV_HAVE_MPI
#include <mpi.h>
#endif

namespace uavnav::experiments {
namespace {

std::string result_path(const RunnerOptions& options, const JobSpec& job) {
  return (std::filesystem::path(options.results_dir) / (job.key + ".json")).string();
}

// The checksum of a job file: FNV-1a 64 of the result's canonical dump without the field.
std::string result_checksum(nlohmann::json result) {
  result.erase("checksum");
  return hex16(fnv1a64(result.dump()));
}

// Why a job file cannot be reused, or "" when it can: valid JSON of at most 64 MiB with the
// job's key, a matching checksum and every metric a finite number.
std::string job_file_problem(const std::string& path, const JobSpec& job, nlohmann::json* out) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(read_file(path, std::size_t{64} << 20));
  } catch (const std::exception& e) {
    return e.what();
  }
  if (!j.is_object()) return "not a JSON object";
  if (j.value("key", std::string()) != job.key) return "written for another job";
  if (!j.contains("checksum") || !j["checksum"].is_string() ||
      j["checksum"].get<std::string>() != result_checksum(j)) {
    return "checksum mismatch (edited or damaged)";
  }
  if (!j.contains("metrics") || !j["metrics"].is_object()) return "no metrics";
  for (const auto& info : env::metric_infos()) {
    const auto it = j["metrics"].find(info.name);
    if (it == j["metrics"].end() || !it->is_number() || !std::isfinite(it->get<double>())) {
      return std::string("metric '") + info.name + "' missing or not a finite number";
    }
  }
  *out = std::move(j);
  return "";
}

// A finished job's file, or false (with a warning naming the file when one exists but cannot
// be reused: the job is then run again).
bool load_finished(const std::string& path, const JobSpec& job, nlohmann::json* out, bool warn) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return false;
  const std::string problem = job_file_problem(path, job, out);
  if (problem.empty()) return true;
  if (warn) {
    std::fprintf(stderr, "uavnav: warning: job file '%s' cannot be reused (%s); running it again\n",
                 path.c_str(), problem.c_str());
  }
  return false;
}

std::string format_duration(double seconds) {
  if (!(seconds >= 0) || seconds > 1e7) return "--:--";
  const long s = static_cast<long>(seconds + 0.5);
  char buffer[32];
  if (s >= 3600) {
    std::snprintf(buffer, sizeof buffer, "%ld:%02ld:%02ld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buffer, sizeof buffer, "%02ld:%02ld", s / 60, s % 60);
  }
  return buffer;
}

class Progress {
 public:
  Progress(int total, int already_done, const RunnerOptions& options, const MpiContext& mpi)
      : total_(total),
        done_(already_done),
        start_done_(already_done),
        options_(options),
        mpi_(mpi),
        start_(std::chrono::steady_clock::now()) {}

  void job_finished(const JobSpec& job, double job_seconds, bool ok) {
    std::lock_guard<std::mutex> lock(mutex_);
    ++done_;
    if (options_.quiet) return;
    const double elapsed = seconds_since_start();
    const int ran = done_ - start_done_;
    const int left = total_ - done_;
    const double eta = ran > 0 ? elapsed / ran * left : -1.0;
    if (options_.progress_bar) {
      constexpr int kWidth = 30;
      const int filled = total_ > 0 ? kWidth * done_ / total_ : kWidth;
      std::fprintf(stderr, "\r[%s%s] %d/%d jobs  elapsed %s  eta %s ",
                   std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(),
                   done_, total_, format_duration(elapsed).c_str(), format_duration(eta).c_str());
      if (done_ == total_) std::fputc('\n', stderr);
    } else {
      std::fprintf(stderr, "%s[%d/%d] %s %s in %.1f s (elapsed %s, eta %s)\n",
                   mpi_.active ? ("rank " + std::to_string(mpi_.rank) + " ").c_str() : "", done_,
                   total_, job.description.c_str(), ok ? "done" : "FAILED", job_seconds,
                   format_duration(elapsed).c_str(), format_duration(eta).c_str());
    }
    std::fflush(stderr);
  }

 private:
  double seconds_since_start() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }
  std::mutex mutex_;
  int total_;
  int done_;
  int start_done_;
  const RunnerOptions& options_;
  const MpiContext& mpi_;
  std::chrono::steady_clock::time_point start_;
};

#ifdef UAVNAV_HAVE_MPI
// Rank 0 receives every other rank's results (JSON text per job index).
void gather_on_root(std::vector<nlohmann::json>& results, const std::vector<int>& mine,
                    const MpiContext& mpi) {
  if (mpi.rank != 0) {
    nlohmann::json payload = nlohmann::json::array();
    for (int index : mine) payload.push_back({{"index", index}, {"result", results[index]}});
    const std::string text = payload.dump();
    const long long length = static_cast<long long>(text.size());
    MPI_Send(&length, 1, MPI_LONG_LONG, 0, 1, MPI_COMM_WORLD);
    MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, 2, MPI_COMM_WORLD);
    return;
  }
  for (int source = 1; source < mpi.size; ++source) {
    long long length = 0;
    MPI_Recv(&length, 1, MPI_LONG_LONG, source, 1, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    std::string text(static_cast<std::size_t>(length), '\0');
    MPI_Recv(text.data(), static_cast<int>(length), MPI_CHAR, source, 2, MPI_COMM_WORLD,
             MPI_STATUS_IGNORE);
    for (auto& entry : nlohmann::json::parse(text)) {
      results.at(entry["index"].get<int>()) = std::move(entry["result"]);
    }
  }
}
#endif

}  // namespace

const MpiContext& mpi_context() {
  static const MpiContext context = [] {
    MpiContext c;
#ifdef UAVNAV_HAVE_MPI
    // Only under a launcher: a plain run must not pay MPI's start-up or print its warnings.
    const bool launched = std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr ||
                          std::getenv("PMI_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
    if (launched) {
      int provided = 0;
      MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
      MPI_Comm_rank(MPI_COMM_WORLD, &c.rank);
      MPI_Comm_size(MPI_COMM_WORLD, &c.size);
      c.active = true;
    }
#endif
    return c;
  }();
  return context;
}

void mpi_finalize() {
#ifdef UAVNAV_HAVE_MPI
  int initialised = 0, finalised = 0;
  MPI_Initialized(&initialised);
  MPI_Finalized(&finalised);
  if (initialised && !finalised) MPI_Finalize();
#endif
}

std::vector<nlohmann::json> run_jobs(const std::vector<JobSpec>& jobs, const JobFunction& job_fn,
                                     const RunnerOptions& options, RunnerReport* report) {
  const MpiContext& mpi = mpi_context();
  const int n = static_cast<int>(jobs.size());
  std::vector<nlohmann::json> results(n);
  std::vector<char> finished(n, 0);
  for (int i = 0; i < n; ++i) {
    if (load_finished(result_path(options, jobs[i]), jobs[i], &results[i],
                      i % mpi.size == mpi.rank)) {
      finished[i] = 1;
    }
  }
  // This rank's share: a fixed round-robin over all jobs, so every rank agrees without talk.
  std::vector<int> mine, todo;
  for (int i = 0; i < n; ++i) {
    if (i % mpi.size != mpi.rank) continue;
    mine.push_back(i);
    if (!finished[i]) todo.push_back(i);
  }
  Progress progress(static_cast<int>(mine.size()), static_cast<int>(mine.size() - todo.size()),
                    options, mpi);
  std::atomic<int> next{0};
  std::mutex failure_mutex;
  std::vector<std::string> failures;
  auto worker = [&] {
    for (int k = next++; k < static_cast<int>(todo.size()); k = next++) {
      const JobSpec& job = jobs[todo[k]];
      const auto t0 = std::chrono::steady_clock::now();
      bool ok = true;
      try {
        nlohmann::json result = job_fn(job);
        result["key"] = job.key;
        result["checksum"] = result_checksum(result);
        write_file_atomic(result_path(options, job), result.dump(1) + "\n");
        results[todo[k]] = std::move(result);
      } catch (const std::exception& e) {
        ok = false;
        std::lock_guard<std::mutex> lock(failure_mutex);
        failures.push_back(job.key + " (" + job.description + "): " + e.what());
      }
      progress.job_finished(
          job, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), ok);
    }
  };
  const int wanted = std::max(1, std::min<int>(options.threads, static_cast<int>(todo.size())));
  std::vector<std::thread> pool;
  // The calling thread is the first worker; the others as many as the system starts.
  const int threads =
      1 + static_cast<int>(start_threads(pool, static_cast<std::size_t>(wanted - 1),
                                         [&](std::size_t) { return std::thread(worker); }));
  worker();
  for (auto& th : pool) th.join();

  int failed_total = static_cast<int>(failures.size());
  int ran_total = static_cast<int>(todo.size());
  // Counted over this rank's share only: another rank may write a job file while this one
  // is still scanning, and that job is the other rank's to count.
  int skipped_total = static_cast<int>(mine.size() - todo.size());
#ifdef UAVNAV_HAVE_MPI
  if (mpi.active) {
    int local = failed_total;
    MPI_Allreduce(&local, &failed_total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    local = ran_total;  // the final line counts every rank's jobs
    MPI_Allreduce(&local, &ran_total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    local = skipped_total;
    MPI_Allreduce(&local, &skipped_total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    if (failed_total == 0) gather_on_root(results, mine, mpi);
  }
#endif
  if (report != nullptr) {
    report->total = n;
    report->skipped = skipped_total;
    report->ran = ran_total;
    report->threads = threads;
    report->failed = failed_total;
    report->failures = failures;
  }
  if (failed_total > 0) {
    std::string message = std::to_string(failed_total) +
                          " job(s) failed; finished jobs are kept, rerun to retry the rest";
    for (const auto& f : failures) message += "\n  " + f;
    throw RunError(message);  // every job was checked before the first ran: not the input
  }
  if (mpi.active && mpi.rank != 0) return {};
  return results;
}

}  // namespace uavnav::experiments
