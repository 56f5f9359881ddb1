// Rank 0 serves the store and hands out the units from its queue; every rank (rank 0 too, on a
// second thread) runs the units it is handed. The requests themselves: mpi_requests.h.
#include "app/mpi/mpi_cluster.h"

#include <mpi.h>
#include <sched.h>
#include <time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "app/mpi/mpi_requests.h"
#include "app/record_wire.h"

namespace mmrl::app {
namespace {

using namespace mpi;  // this folder's requests (mpi_requests.h)

// Says what is kept at once (write(2) is safe in a handler: mpirun may SIGKILL rank 0 a second
// later, so the message must not wait for the commit), then flags the server loop.
void OnTerminate(int) {
  static const char message[] =
      "\nerror: the MPI job was stopped while the sweep ran (a rank died, or the job was cancelled; mpirun names the "
      "rank). Every unit finished so far is in the store: run the same command again, with any number of ranks, to "
      "resume.\n";
  if (g_terminated.exchange(1) == 0) {
    const ssize_t ignored = write(STDERR_FILENO, message, sizeof message - 1);
    (void)ignored;
  }
}

// The server loop saw the flag: the writes delivered and the open batch go into the store, then
// the rank ends.
[[noreturn]] void EndTerminated(RecordStore& served) {
  try {
    served.Tick(true);
  } catch (const std::exception&) {
    // The open batch is lost, as a crash would lose it; the store stays consistent.
  }
  // Alive a moment longer, so that mpirun forwards the message before it sees this rank end (it
  // sends SIGKILL only after odls_base_sigkill_timeout, 1 s by default).
  const timespec pause{0, 300'000'000};
  nanosleep(&pause, nullptr);
  _exit(1);
}

// Before rank 0 ends early: the writes other ranks have already sent (a rank counts a unit done
// once its writes are sent) are stored, for at most 200 ms; a message cut short ends it.
void DrainWrites(RecordStore& served) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(200);
  try {
    while (std::chrono::steady_clock::now() < until) {
      int flag = 0;
      MPI_Status st;
      if (MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS || !flag) return;
      int n = 0;
      MPI_Get_count(&st, MPI_BYTE, &n);
      std::string request(static_cast<std::size_t>(n), '\0');
      MPI_Request r;
      MPI_Irecv(request.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, &r);
      for (int done = 0; !done;) {  // a sender that died mid-message: given up at the deadline
        MPI_Test(&r, &done, MPI_STATUS_IGNORE);
        if (!done && std::chrono::steady_clock::now() >= until) return;
        if (!done) std::this_thread::sleep_for(std::chrono::microseconds(100));
      }
      if (Told(st.MPI_TAG)) Serve(served, st.MPI_TAG, request);
    }
  } catch (const std::exception&) {
    // A write that failed: what was stored before it stays.
  }
}

// A wait rank 0 has not answered yet: who asked, and what.
struct Waiting {
  int source, op;
  std::string request;
};

class MpiCluster final : public Cluster {
 public:
  MpiCluster(int* argc, char*** argv) {
    // Ranks on one node pass large messages through shared memory, by default by reading the
    // sender's memory directly (CMA). If the sender is killed mid-message that read fails and
    // Open MPI aborts rank 0 on the spot, before it can store what it holds or say so. Copying
    // through the shared segment instead costs little at our message sizes (tens of kB). A
    // user's own setting wins.
    setenv("OMPI_MCA_btl_vader_single_copy_mechanism", "none", /*overwrite=*/0);
    int provided = 0;
    MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
    if (provided < MPI_THREAD_FUNNELED) {
      std::fprintf(stderr, "error: this MPI library gives no MPI_THREAD_FUNNELED; mmrl needs it\n");
      MPI_Abort(MPI_COMM_WORLD, 2);
    }
  }
  ~MpiCluster() override { MPI_Finalize(); }
  int Rank() const override { return rank_; }
  int Size() const override { return size_; }
  long Served() const override { return served_; }
  std::string ServedByOp() const override {
    static const std::map<int, const char*> names = {{kHasAgent, "has_agent"},
                                                     {kHasBlob, "has_blob"},
                                                     {kLoadAgent, "load_agent"},
                                                     {kSaveAgent, "save_agent"},
                                                     {kLoadSeed, "load_seed"},
                                                     {kSaveSeed, "save_seed"},
                                                     {kLoadBlob, "load_blob"},
                                                     {kSaveBlob, "save_blob"},
                                                     {kSaveTrace, "save_trace"},
                                                     {kSaveUnit, "save_unit"},
                                                     {kNext, "next"},
                                                     {kDone, "done"},
                                                     {kFailed, "failed"},
                                                     {kAwaitAgent, "await_agent"},
                                                     {kAwaitBlob, "await_blob"}};
    std::string out;
    for (const auto& [op, n] : by_op_) {
      const auto it = names.find(op);
      out += (out.empty() ? "" : ",") + std::string(it == names.end() ? "?" : it->second) + "=" + std::to_string(n);
    }
    return out;
  }
  int BoundCores() const override {
    cpu_set_t set;
    CPU_ZERO(&set);
    if (sched_getaffinity(0, sizeof set, &set) != 0) return 0;  // unknown
    return CPU_COUNT(&set);
  }

  std::string Agree(const std::string& verdict) override {
    std::string v = verdict;
    long n = static_cast<long>(v.size());
    MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD);
    v.resize(static_cast<std::size_t>(n));
    MPI_Bcast(v.data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD);
    return v;
  }

  std::vector<std::string> Gather(const std::string& mine) override {
    // A message past INT_MAX bytes is cut to nothing: rank 0 then reads "no answer" from it.
    const int n =
        mine.size() < static_cast<std::size_t>(std::numeric_limits<int>::max()) ? static_cast<int>(mine.size()) : 0;
    std::vector<int> counts(rank_ == 0 ? size_ : 0), offsets(counts.size());
    MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, MPI_COMM_WORLD);
    long total = 0;
    for (std::size_t r = 0; r < counts.size(); ++r) {
      offsets[r] = static_cast<int>(total);
      total += counts[r];
      if (total > std::numeric_limits<int>::max()) {
        std::fprintf(stderr, "error: the ranks' identities exceed 2 GiB together\n");
        MPI_Abort(MPI_COMM_WORLD, 2);
      }
    }
    std::string all(static_cast<std::size_t>(total), '\0');
    MPI_Gatherv(mine.data(), n, MPI_BYTE, all.data(), counts.data(), offsets.data(), MPI_BYTE, 0, MPI_COMM_WORLD);
    std::vector<std::string> out;
    for (std::size_t r = 0; r < counts.size(); ++r) out.push_back(all.substr(offsets[r], counts[r]));
    return out;
  }

  [[noreturn]] void Abort(int code) override {
    std::fflush(stderr);
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);
  }

  bench::SweepCounts Run(RecordStore* served, const std::function<bench::SweepCounts(RecordStore&)>& work) override {
    if (rank_ != 0) return RunWorker(work);
    std::signal(SIGTERM, OnTerminate);
    std::signal(SIGINT, OnTerminate);
    SharedRecords local(*served, 0, size_);
    bench::SweepCounts total;
    std::exception_ptr failed;
    std::atomic<bool> local_done{false};
    std::thread worker([&] {
      try {
        total = work(local);
      } catch (...) {
        failed = std::current_exception();
      }
      local_done = true;
    });
    int finished = 0;
    std::string error;
    std::vector<Waiting> waiting;
    long seen_writes = -1;
    auto idle = std::chrono::microseconds(20);  // backs off to 1 ms while no request comes: few wake-ups
    try {
      while (error.empty() && (finished < size_ - 1 || !local_done)) {
        if (g_terminated) EndTerminated(*served);
        if (local_done && failed) break;
        try {
          served->Tick();  // a batch 1 s old is committed: where a full disk or I/O error shows
        } catch (const std::exception& e) {
          error = std::string("rank 0, committing the stored units: ") + e.what();
          break;
        }
        // Waits are answered once what they wait for is stored (looked at again after each write).
        if (!waiting.empty() && served->Writes() != seen_writes) {
          seen_writes = served->Writes();
          try {
            for (auto it = waiting.begin(); it != waiting.end();) {
              if (auto reply = Serve(*served, it->op, it->request)) {
                Send(*reply, it->source, kReply);
                it = waiting.erase(it);
              } else {
                ++it;
              }
            }
          } catch (const std::exception& e) {
            error = std::string("rank 0, answering a wait: ") + e.what();
            break;
          }
        }
        int flag = 0;
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) {
          Sleep(idle, std::chrono::microseconds(1000));
          continue;
        }
        idle = std::chrono::microseconds(20);
        const std::string request = Receive(st.MPI_SOURCE, st.MPI_TAG, nullptr);
        ++served_;
        ++by_op_[st.MPI_TAG];
        if (st.MPI_TAG == kDone) {
          wire::Reader r(request);
          remote_.push_back(Counts(r));
          ++finished;
          continue;
        }
        if (st.MPI_TAG == kFailed) {
          error = "rank " + std::to_string(st.MPI_SOURCE) + ": " + request;
          break;
        }
        try {
          if (auto reply = Serve(*served, st.MPI_TAG, request)) {
            if (!Told(st.MPI_TAG)) Send(*reply, st.MPI_SOURCE, kReply);
          } else
            waiting.push_back({st.MPI_SOURCE, st.MPI_TAG, request});
        } catch (const std::exception& e) {
          error = std::string("rank 0, serving rank ") + std::to_string(st.MPI_SOURCE) + ": " + e.what();
        }
      }
    } catch (const Terminated&) {
      DrainWrites(*served);
      EndTerminated(*served);
    }
    if (error.empty() && failed) {
      try {
        std::rethrow_exception(failed);
      } catch (const std::exception& e) {
        error = std::string("rank 0: ") + e.what();
      }
    }
    if (!error.empty()) {
      // The store holds every unit finished so far (each is atomic; the writes delivered are
      // stored and the open batch committed): a rerun resumes.
      try {
        DrainWrites(*served);
        served->Tick(true);
      } catch (const std::exception&) {
        // The open batch is lost, as a crash would lose it.
      }
      std::fprintf(stderr,
                   "\nerror: %s\nThe store holds every unit finished so far: run the same command again to resume.\n",
                   error.c_str());
      std::fflush(stderr);
      MPI_Abort(MPI_COMM_WORLD, 1);
    }
    worker.join();
    served->Tick(true);
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGINT, SIG_DFL);
    for (const auto& c : remote_) Add(total, c);
    return total;
  }

 private:
  bench::SweepCounts RunWorker(const std::function<bench::SweepCounts(RecordStore&)>& work) {
    const std::unique_ptr<RecordStore> remote = MakeRemoteRecords(rank_, size_);
    try {
      const bench::SweepCounts counts = work(*remote);
      wire::Writer w;
      Send(Counts(w, counts).Bytes(), 0, kDone);
      return counts;
    } catch (const std::exception& e) {
      Send(e.what(), 0, kFailed);
      std::this_thread::sleep_for(std::chrono::seconds(30));  // rank 0 ends the job meanwhile
      MPI_Abort(MPI_COMM_WORLD, 1);
      throw;
    }
  }

  int rank_ = 0, size_ = 1;
  long served_ = 0;
  std::map<int, long> by_op_;
  std::vector<bench::SweepCounts> remote_;
};

}  // namespace

bool LaunchedByMpirun() {
  return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMIX_RANK") != nullptr;
}

std::unique_ptr<Cluster> MakeMpiCluster(int* argc, char*** argv) { return std::make_unique<MpiCluster>(argc, argv); }

}  // namespace mmrl::app
