// Running an ensemble (ensemble.hpp): the members on this process's threads, or over the
// ranks of an MPI job (ensemble_ranks.hpp); the coordinator (the one process, or rank 0)
// appends every finished row to the journal and, once all are there, writes ensemble.csv.
#include "ensemble.hpp"

#include <sched.h>   // sched_getaffinity
#include <unistd.h>  // isatty

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <thread>

#include "ensemble_journal.hpp"
#include "ensemble_members.hpp"
#include "ensemble_queue.hpp"
#include "ensemble_ranks.hpp"
#include "ensemble_rows.hpp"

namespace tfem::runner {

namespace {

// Members done so far, on stderr: redrawn in place at most 5 times a second on a terminal,
// a line every 10 s otherwise, nothing in the first second.
class member_progress {
 public:
  using clock = std::chrono::steady_clock;
  member_progress(std::size_t members, bool enabled)
      : members_(members), enabled_(enabled), terminal_(isatty(fileno(stderr))), start_(clock::now()),
        last_(start_) {}
  void show(std::size_t done, std::size_t failed, bool last = false) {
    const auto now = clock::now();
    if (!enabled_ || now - start_ < std::chrono::seconds(1)) return;
    if (shown_ && !last && now - last_ < (terminal_ ? std::chrono::milliseconds(200) : std::chrono::seconds(10)))
      return;
    if (last && !(shown_ && terminal_)) return;  // the count is complete: only a bar on the screen needs it
    shown_ = true;
    last_ = now;
    std::fprintf(stderr, "%stfem: ensemble: %zu of %zu members (%.0f%%), %zu failed, %.0f s%s", terminal_ ? "\r" : "",
                 done, members_, 100.0 * double(done) / double(members_), failed,
                 std::chrono::duration<double>(now - start_).count(), terminal_ ? "" : "\n");
  }
  void finish(std::size_t failed) {
    show(members_, failed, true);
    if (shown_ && terminal_) std::fputc('\n', stderr);
  }

 private:
  std::size_t members_;
  bool enabled_, terminal_, shown_ = false;
  clock::time_point start_, last_;
};

// SIGTERM (what mpirun sends the other ranks when one dies, and a batch system at its
// time limit) and SIGINT make the coordinator name the members not computed and stop;
// the handler only records the signal, the main loop (which looks every 50 ms) does the rest.
volatile std::sig_atomic_t stop_signal = 0;
extern "C" void record_stop_signal(int signal) { stop_signal = signal; }

void catch_stop_signals() {
  struct sigaction action;
  std::memset(&action, 0, sizeof action);
  action.sa_handler = record_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
}

// Member numbers (from 1) as ranges, "3, 5-9, 12", at most `limit` ranges and then how
// many more; `count` gets the number of members listed.
std::string missing_members(const std::vector<std::optional<member_row>>& rows, std::size_t& count,
                            std::size_t limit = 20) {
  std::string text;
  std::size_t ranges = 0;
  count = 0;
  for (std::size_t m = 0; m < rows.size();) {
    if (rows[m]) {
      ++m;
      continue;
    }
    std::size_t end = m;
    while (end + 1 < rows.size() && !rows[end + 1]) ++end;
    count += end - m + 1;
    if (ranges++ < limit)
      text += (text.empty() ? "" : ", ") + std::to_string(m + 1) + (end > m ? "-" + std::to_string(end + 1) : "");
    m = end + 1;
  }
  if (ranges > limit) text += " and " + std::to_string(ranges - limit) + " more ranges";
  return text;
}

[[noreturn]] void stop_incomplete(const std::string& why, const std::vector<std::optional<member_row>>& rows,
                                  const std::string& journal) {
  std::size_t missing = 0;
  const std::string list = missing_members(rows, missing);
  std::fprintf(stderr,
               "tfem: ensemble: stopped (%s): %zu of %zu members not computed: %s; the %zu rows finished are in %s "
               "(the same command with --resume computes the rest)\n",
               why.c_str(), missing, rows.size(), list.c_str(), rows.size() - missing, journal.c_str());
  std::fflush(stderr);
  // Not returning: the member threads are still running, and their results are not wanted.
  std::_Exit(ensemble_incomplete);
}

// For the tests of a lost process: TFEM_ENSEMBLE_TEST_KILL=R:M makes rank R (0 without MPI)
// kill itself with SIGKILL once it has passed on M rows (the coordinator: to the journal).
std::size_t test_kill_after(int rank) {
  const char* e = std::getenv("TFEM_ENSEMBLE_TEST_KILL");
  int r = -1;
  unsigned long m = 0;
  if (!e || std::sscanf(e, "%d:%lu", &r, &m) != 2 || r != rank) return 0;
  return std::size_t(m);
}

// The CPUs of this process's affinity mask (what taskset or mpirun's binding allow), else
// all the machine's.
unsigned usable_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0 && CPU_COUNT(&set) > 0) return unsigned(CPU_COUNT(&set));
  return std::max(1u, std::thread::hardware_concurrency());
}

std::string hex(std::uint64_t x) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(x));
  return text;
}

// The members' names and values, hashed (64-bit FNV-1a over their bytes).
std::string members_hash(const ensemble_members& members) {
  std::uint64_t h = 14695981039346656037ull;
  auto add = [&h](const void* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      h ^= static_cast<const unsigned char*>(data)[i];
      h *= 1099511628211ull;
    }
  };
  for (const auto& c : members.columns) add(c.name.c_str(), c.name.size() + 1);
  add(members.values.data(), members.values.size() * sizeof(double));
  return hex(h);
}

}  // namespace

int run_ensemble(const scheme_runner& scheme, const scheme_description& d, const run_request& base,
                 const ensemble_settings& settings) {
  if (settings.events && d.event_names.empty())
    throw std::runtime_error("--events: model '" + d.model_name + "' has no [events]");
  // Declared first, so that MPI_Finalize comes after everything else has gone.
  const std::unique_ptr<ensemble_ranks> ranks = settings.mpi ? join_mpi_job() : nullptr;
  const int rank = ranks ? ranks->rank() : 0;
  const bool coordinator = rank == 0;
  namespace fs = std::filesystem;
  const std::string path = (fs::path(settings.out) / "ensemble.csv").string();
  const std::string events_path = (fs::path(settings.out) / "events.csv").string();
  const std::string journal_path = (fs::path(settings.out) / "ensemble.journal").string();

  // Every rank reads the members (the same command gives the same list); the coordinator
  // alone has the rows, the journal and the members still to run. An error on any rank
  // stops every rank before anything runs.
  ensemble_members members;
  std::vector<std::optional<member_row>> rows;
  std::unique_ptr<ensemble_journal> journal;
  std::vector<std::size_t> todo;
  std::string error;
  try {
    members = settings.grid.empty() ? members_from_samples(settings.samples, d) : members_from_grid(settings.grid, d);
    if (coordinator) {
      rows.resize(members.size());
      const ensemble_identity id{members.size(), members_hash(members), settings.scheme_identity, settings.options};
      if (settings.resume) {
        journal = std::make_unique<ensemble_journal>(journal_path, id, rows);
      } else {
        fs::create_directories(settings.out);
        journal = std::make_unique<ensemble_journal>(journal_path, id);
        fs::remove(path);  // a run stopped early must not leave an older ensemble.csv looking like its own
      }
      for (std::size_t m = 0; m < rows.size(); ++m)
        if (!rows[m]) todo.push_back(m);
    }
  } catch (const std::exception& e) {
    error = e.what();
  }
  if (ranks && !ranks->all_ok(error.empty())) {
    if (error.empty()) return 2;  // the rank that failed says why
    throw std::runtime_error(rank > 0 ? "rank " + std::to_string(rank) + ": " + error : error);
  }
  if (!error.empty()) throw std::runtime_error(error);
  const std::size_t n = members.size();

  // The cores this process may run on: mpirun binds each rank to one core by default
  // (for up to 2 ranks), and then a rank's threads would share that core.
  const unsigned cores = usable_cores();
  if (settings.threads > cores && !settings.quiet)
    std::fprintf(stderr,
                 "tfem: ensemble: %s%s--threads %u, but this process may run on %u core%s only%s\n",
                 ranks ? "rank " : "", ranks ? (std::to_string(rank) + ": ").c_str() : "", settings.threads, cores,
                 cores == 1 ? "" : "s",
                 ranks ? " (mpirun binds each rank to a core by default: give mpirun --bind-to none, or "
                         "--map-by slot:PE=N for N threads a rank)"
                       : "");
  unsigned threads = settings.threads > 0 ? settings.threads
                                          : std::max(1u, cores / unsigned(ranks ? ranks->size_on_this_node() : 1));
  threads = unsigned(std::min<std::size_t>(threads, coordinator && !ranks ? std::max<std::size_t>(1, todo.size()) : n));

  std::size_t resumed = 0, done = 0, failed = 0;
  for (const auto& r : rows)
    if (r) {
      ++resumed;
      failed += r->failed ? 1 : 0;
    }
  done = resumed;
  if (coordinator && settings.resume && !settings.quiet) {
    std::size_t missing = 0;
    const std::string list = missing_members(rows, missing);
    std::fprintf(stderr, "tfem: ensemble: resuming %s: %zu of %zu members done, running the other %zu%s%s%s\n",
                 journal_path.c_str(), resumed, n, missing, missing ? " (members " : "", list.c_str(), missing ? ")" : "");
  }

  // std::thread and a queue rather than OpenMP: the runner library is linked into every
  // runner `tfem run` compiles, with the link flags of tfem's own build (build_cache.cpp),
  // and -fopenmp would put libgomp on that line for every scheme and in the installed
  // tfem's; taking members one at a time from the queue is all the dynamic scheduling
  // members need (each costs milliseconds to seconds, chaotic ones more than regular ones);
  // and ThreadSanitizer understands std::thread but not an uninstrumented libgomp.
  // scheme.run() is const and keeps its state on the stack (stepper, monitors, sinks); the
  // runtime's only static, simplified_newton's eigenstructure table, is a const local
  // static (initialised once, thread-safe since C++11).
  member_queue queue;
  if (coordinator) {
    queue.add(todo);
    queue.close();
  }
  auto work = [&] {
    std::size_t m = 0;
    while (queue.take(m))
      queue.finish(run_member_row(scheme, d, base, members, m, settings.initial, settings.lyapunov, settings.events));
  };
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::thread> pool;
  try {
    for (unsigned t = 0; t < threads; ++t) pool.emplace_back(work);
  } catch (const std::system_error&) {
    // Fewer threads than asked (the system refused one): the ones started do the work.
  }
  if (pool.empty()) throw std::runtime_error("cannot start a thread for the members");

  // The main thread: rows to the journal (or to rank 0), MPI's messages, the progress
  // count and the stop signals. With other ranks it looks every millisecond, so that a rank
  // asking for members waits no longer than that; alone, every 50 ms (or when a row is done).
  const std::size_t kill_after = test_kill_after(rank);
  std::size_t passed_on = 0, ran_here = 0;  // ran_here: the coordinator's own threads
  member_progress progress(n, coordinator && !settings.quiet);
  if (coordinator) catch_stop_signals();
  const auto wait = std::chrono::milliseconds(ranks && ranks->size() > 1 ? 1 : 50);
  bool others_done = !ranks;
  // Whatever goes wrong here (a lost rank, a journal that cannot be written) ends the
  // process at once: the member threads are still running and cannot be joined.
  for (;;) {
    std::vector<member_row> finished = queue.finished_rows(wait);
    if (!coordinator) {
      passed_on += finished.size();
      try {
        if (ranks->work(queue, pool.size(), finished)) break;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "tfem: ensemble: rank %d: %s\n", rank, e.what());
        std::fflush(stderr);
        std::_Exit(ensemble_incomplete);
      }
      // Holding members of its own, so that the test sees them missing.
      if (kill_after && passed_on >= kill_after && queue.queued() > 0) std::raise(SIGKILL);
      continue;
    }
    try {
      const std::size_t own = finished.size();
      if (ranks) others_done = ranks->serve(queue, finished);
      ran_here += own;
      for (auto& r : finished) {
        journal->append(r);
        failed += r.failed ? 1 : 0;
        ++done;
        const std::size_t m = r.member;
        rows[m] = std::move(r);
        if (kill_after && ++passed_on >= kill_after) std::raise(SIGKILL);
      }
    } catch (const std::exception& e) {
      stop_incomplete(e.what(), rows, journal_path);
    }
    if (stop_signal) stop_incomplete(std::string("signal ") + std::to_string(int(stop_signal)), rows, journal_path);
    if (done == n && others_done) break;
    progress.show(done, failed);
  }
  for (auto& t : pool) t.join();
  if (!coordinator) return 0;
  progress.finish(failed);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::vector<member_row> ordered;
  ordered.reserve(n);
  for (auto& r : rows) ordered.push_back(std::move(*r));
  write_rows(path, ensemble_csv_header(d, members), ordered, &member_row::row);
  if (settings.events)
    write_rows(events_path, events_csv_header(d, members), ordered, &member_row::events);
  else
    fs::remove(events_path);  // a stale one would look like this ensemble's
  journal->remove();

  if (!settings.quiet) {
    std::string inputs;
    for (const auto& c : members.columns) inputs += (inputs.empty() ? "" : ", ") + c.name;
    std::printf("%s  cG(%d)  %s: ensemble of %zu members (%s from %s), %zu failed\n", d.model_name.c_str(), d.k,
                d.quadrature_name.c_str(), n, inputs.c_str(),
                settings.grid.empty() ? settings.samples.c_str() : "--grid", failed);
    if (resumed > 0) std::printf("  resumed            %zu members from the journal, ran %zu\n", resumed, n - resumed);
    if (ranks)
      std::printf("  ranks              %d: rank 0 ran %zu members, the other ranks %zu\n  threads            %zu on rank 0\n",
                  ranks->size(), ran_here, n - resumed - ran_here, pool.size());
    else
      std::printf("  threads            %zu\n", pool.size());
    std::printf("  wall time          %.3f s\n", wall);
    if (settings.lyapunov.tau > 0)
      std::printf("  Lyapunov           tau = %g, d0 = %g (ftli column)\n", settings.lyapunov.tau, settings.lyapunov.d0);
    std::printf("  wrote              %s\n", path.c_str());
    if (settings.events) std::printf("                     %s\n", events_path.c_str());
  }
  if (failed > 0) {
    std::fprintf(stderr, "tfem: ensemble: %zu of %zu members failed (the status column of %s says why)\n", failed, n,
                 path.c_str());
    return some_members_failed;
  }
  return 0;
}

}  // namespace tfem::runner
