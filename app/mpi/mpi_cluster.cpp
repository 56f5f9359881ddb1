// Rank 0 serves the store and hands out the units from its queue; every rank (rank 0 too, on a
// second thread) runs the units it is handed. A request is one message (tag = operation, bytes =
// app/record_wire.h) and gets one reply, but a write, which gets none (its sender goes on); a wait
// for a unit another rank runs is one request whose reply comes when that unit is stored. Nobody spins: the loops poll
// with short sleeps, so a rank's cores are left to TBB.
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

#include "app/record_wire.h"

namespace mmrl::app {
namespace {

enum Op : int {
  kHasAgent = 20,
  kHasBlob,
  kLoadAgent = 1,
  kSaveAgent,
  kLoadSeed,
  kSaveSeed,
  kLoadBlob,
  kSaveBlob,
  kSaveTrace,
  kSaveUnit,
  kNext,
  kDone,
  kFailed,
  kAwaitAgent = 30,
  kAwaitBlob,
  kReply = 100,
  kVerdict
};

// Rank 0 stopped from outside (mpirun ends the job when a rank dies): every wait below sees the
// flag within a millisecond and throws Terminated; the server loop then commits the open batch of
// writes, says what is kept, and exits. (A wait for a message from a rank that died part-way
// through sending it would otherwise never end.)
std::atomic<int> g_terminated{0};  // lock-free: safe to set in a handler, read by any thread
static_assert(std::atomic<int>::is_always_lock_free);
struct Terminated {};

void Sleep(std::chrono::microseconds& wait, std::chrono::microseconds cap) {
  std::this_thread::sleep_for(wait);
  wait = std::min(wait * 2, cap);
}

// Waits for `request` without spinning a core.
void Await(MPI_Request& request, MPI_Status* status) {
  auto wait = std::chrono::microseconds(20);
  for (int done = 0;;) {
    MPI_Test(&request, &done, status);
    if (done) return;
    if (g_terminated) throw Terminated{};
    Sleep(wait, std::chrono::microseconds(1000));
  }
}

void Send(const std::string& bytes, int to, int tag) {
  if (bytes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max())) {
    throw std::runtime_error("mpi: a message of " + std::to_string(bytes.size()) +
                             " bytes is over MPI's 2 GiB count limit");
  }
  MPI_Request r;
  MPI_Isend(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, to, tag, MPI_COMM_WORLD, &r);
  Await(r, MPI_STATUS_IGNORE);
}

// The next message from `from` with `tag` (any when negative), waiting without spinning.
std::string Receive(int from, int tag, MPI_Status* status) {
  MPI_Status st;
  auto wait = std::chrono::microseconds(20);
  for (int flag = 0;;) {
    MPI_Iprobe(from < 0 ? MPI_ANY_SOURCE : from, tag < 0 ? MPI_ANY_TAG : tag, MPI_COMM_WORLD, &flag, &st);
    if (flag) break;
    if (g_terminated) throw Terminated{};
    Sleep(wait, std::chrono::microseconds(1000));
  }
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::string bytes(static_cast<std::size_t>(n), '\0');
  MPI_Request r;  // not MPI_Recv: a large message's sender may die before its last byte
  MPI_Irecv(bytes.data(), n, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, &r);
  Await(r, MPI_STATUS_IGNORE);
  if (status) *status = st;
  return bytes;
}

wire::Writer& Counts(wire::Writer& w, const bench::SweepCounts& c) {
  return w.Int(c.explored)
      .Int(c.explore_reused)
      .Int(c.explore_resumed)
      .Int(c.learned)
      .Int(c.learn_reused)
      .Int(c.evaluated)
      .Int(c.eval_reused)
      .Int(c.eval_resumed)
      .Int(c.trials_run)
      .Int(c.traces);
}

bench::SweepCounts Counts(wire::Reader& r) {
  bench::SweepCounts c;
  for (long* f : {&c.explored, &c.explore_reused, &c.explore_resumed, &c.learned, &c.learn_reused, &c.evaluated,
                  &c.eval_reused, &c.eval_resumed, &c.trials_run, &c.traces}) {
    *f = static_cast<long>(r.Int());
  }
  return c;
}

void Add(bench::SweepCounts& a, const bench::SweepCounts& b) {
  a.explored += b.explored, a.explore_reused += b.explore_reused, a.explore_resumed += b.explore_resumed;
  a.learned += b.learned, a.learn_reused += b.learn_reused, a.evaluated += b.evaluated, a.eval_reused += b.eval_reused;
  a.eval_resumed += b.eval_resumed, a.trials_run += b.trials_run, a.traces += b.traces;
}

// What a request carries, each value as the wire writes it.
void Put(wire::Writer& w, int v) { w.Int(v); }
void Put(wire::Writer& w, bool v) { w.Int(v); }
void Put(wire::Writer& w, const std::string& v) { w.Text(v); }
void Put(wire::Writer& w, const records::AgentRecord& v) { w.Agent(v); }
void Put(wire::Writer& w, const records::LearnSeedRecord& v) { w.Seed(v); }
void Put(wire::Writer& w, const std::vector<records::TraceRow>& v) { w.Trace(v); }
void Put(wire::Writer& w, const bench::UnitRow& v) { w.Unit(v); }

// A write: its sender does not wait for a reply.
bool Told(int op) {
  return op == kSaveAgent || op == kSaveSeed || op == kSaveBlob || op == kSaveTrace || op == kSaveUnit;
}

// A reply's flag.
bool Flag(const std::string& reply) {
  wire::Reader r(reply);
  return r.Int() != 0;
}

// A reply's flag, and when it is set, what `read` reads after it.
template <class F>
auto IfFound(const std::string& reply, F read) -> std::optional<decltype(read(std::declval<wire::Reader&>()))> {
  wire::Reader r(reply);
  if (r.Int() == 0) return std::nullopt;
  return read(r);
}

// The records of rank 0, as another rank reaches them: one request, one reply.
class RemoteRecords final : public RecordStore {
 public:
  RemoteRecords(int rank, int ranks) : rank_(rank), ranks_(ranks) {}
  std::optional<records::AgentRecord> LoadAgent(int point, int learn_seed, const std::string& agent, bool adaptive,
                                                int trials) override {
    return IfFound(Ask(kLoadAgent, point, learn_seed, agent, adaptive, trials),
                   [](wire::Reader& r) { return r.Agent(); });
  }
  bool HasAgent(int point, int learn_seed, const std::string& agent, bool adaptive, int trials) override {
    return Flag(Ask(kHasAgent, point, learn_seed, agent, adaptive, trials));
  }
  void SaveAgent(int point, int learn_seed, int agent_index, const records::AgentRecord& agent) override {
    Tell(kSaveAgent, point, learn_seed, agent_index, agent);
  }
  std::optional<records::LearnSeedRecord> LoadLearnSeed(int point, int learn_seed) override {
    return IfFound(Ask(kLoadSeed, point, learn_seed), [](wire::Reader& r) { return r.Seed(); });
  }
  void SaveLearnSeed(int point, const records::LearnSeedRecord& seed) override { Tell(kSaveSeed, point, seed); }
  std::optional<std::string> LoadBlob(int learn_seed, const std::string& key) override {
    return IfFound(Ask(kLoadBlob, learn_seed, key), [](wire::Reader& r) { return r.Text(); });
  }
  bool HasBlob(int learn_seed, const std::string& key) override { return Flag(Ask(kHasBlob, learn_seed, key)); }
  void SaveBlob(int learn_seed, const std::string& key, const std::string& bytes) override {
    Tell(kSaveBlob, learn_seed, key, bytes);
  }
  void SaveTrace(int point, int learn_seed, int agent_index, const records::AgentRecord& bare, int trial,
                 const std::vector<records::TraceRow>& rows) override {
    Tell(kSaveTrace, point, learn_seed, agent_index, bare, trial, rows);
  }
  void SaveUnit(const bench::UnitRow& unit) override { Tell(kSaveUnit, unit); }
  std::optional<bench::HandedUnit> NextUnit(int rank) override {
    return IfFound(Ask(kNext, rank), [](wire::Reader& r) {
      bench::HandedUnit u;
      u.index = static_cast<int>(r.Int());
      for (auto n = r.Int(); n > 0; --n) u.points.push_back(static_cast<int>(r.Int()));
      return u;
    });
  }
  // Waits are one request each: rank 0 replies once the unit is stored.
  std::optional<records::AgentRecord> AwaitAgent(int point, int learn_seed, const std::string& agent, bool adaptive,
                                                 int trials) override {
    return IfFound(Ask(kAwaitAgent, point, learn_seed, agent, adaptive, trials),
                   [](wire::Reader& r) { return r.Agent(); });
  }
  std::optional<std::string> AwaitBlob(int learn_seed, const std::string& key) override {
    return IfFound(Ask(kAwaitBlob, learn_seed, key), [](wire::Reader& r) { return r.Text(); });
  }
  bool Shared() const override { return true; }
  int Rank() const override { return rank_; }
  int Ranks() const override { return ranks_; }

 private:
  // Sends request `op` with `values` to rank 0 and returns its reply.
  template <class... T>
  std::string Ask(int op, const T&... values) {
    Tell(op, values...);
    return Receive(0, kReply, nullptr);
  }
  // Sends a write to rank 0, which sends no reply: the rank goes on with its next unit while rank 0
  // stores it. MPI keeps one sender's messages in order, so a later request of this rank (a wait
  // for what it stored) is served after it; a write that fails ends the job from rank 0.
  template <class... T>
  void Tell(int op, const T&... values) {
    wire::Writer w;
    (Put(w, values), ...);
    Send(w.Bytes(), 0, op);
  }
  int rank_, ranks_;
};

// Rank 0's answer to one request; nullopt for a wait whose unit is not stored yet (asked again
// after the next write).
std::optional<std::string> Serve(RecordStore& store, int op, const std::string& request) {
  wire::Reader r(request);
  wire::Writer w;
  switch (op) {
    case kAwaitAgent:
    case kLoadAgent: {
      const int point = static_cast<int>(r.Int()), seed = static_cast<int>(r.Int());
      const std::string agent = r.Text();
      const bool adaptive = r.Int() != 0;
      const int trials = static_cast<int>(r.Int());
      const auto a = store.LoadAgent(point, seed, agent, adaptive, trials);
      if (!a && op == kAwaitAgent) return std::nullopt;
      w.Int(a.has_value());
      if (a) w.Agent(*a);
      break;
    }
    case kHasAgent: {
      const int point = static_cast<int>(r.Int()), seed = static_cast<int>(r.Int());
      const std::string agent = r.Text();
      const bool adaptive = r.Int() != 0;
      w.Int(store.HasAgent(point, seed, agent, adaptive, static_cast<int>(r.Int())));
      break;
    }
    case kSaveAgent: {
      const int point = static_cast<int>(r.Int()), seed = static_cast<int>(r.Int()), index = static_cast<int>(r.Int());
      store.SaveAgent(point, seed, index, r.Agent());
      break;
    }
    case kLoadSeed: {
      const int point = static_cast<int>(r.Int()), seed = static_cast<int>(r.Int());
      const auto s = store.LoadLearnSeed(point, seed);
      w.Int(s.has_value());
      if (s) w.Seed(*s);
      break;
    }
    case kSaveSeed: {
      const int point = static_cast<int>(r.Int());
      store.SaveLearnSeed(point, r.Seed());
      break;
    }
    case kAwaitBlob:
    case kLoadBlob: {
      const int seed = static_cast<int>(r.Int());
      const auto b = store.LoadBlob(seed, r.Text());
      if (!b && op == kAwaitBlob) return std::nullopt;
      w.Int(b.has_value());
      if (b) w.Text(*b);
      break;
    }
    case kHasBlob: {
      const int seed = static_cast<int>(r.Int());
      w.Int(store.HasBlob(seed, r.Text()));
      break;
    }
    case kSaveBlob: {
      const int seed = static_cast<int>(r.Int());
      const std::string key = r.Text();
      store.SaveBlob(seed, key, r.Text());
      break;
    }
    case kSaveTrace: {
      const int point = static_cast<int>(r.Int()), seed = static_cast<int>(r.Int()), index = static_cast<int>(r.Int());
      const records::AgentRecord bare = r.Agent();
      const int trial = static_cast<int>(r.Int());
      store.SaveTrace(point, seed, index, bare, trial, r.Trace());
      break;
    }
    case kSaveUnit:
      store.SaveUnit(r.Unit());
      break;
    case kNext: {
      const auto u = store.NextUnit(static_cast<int>(r.Int()));
      w.Int(u.has_value());
      if (u) {
        w.Int(u->index).Int(static_cast<std::int64_t>(u->points.size()));
        for (const int p : u->points) w.Int(p);
      }
      break;
    }
    default:
      throw std::runtime_error("mpi: unknown request " + std::to_string(op));
  }
  return w.Bytes();
}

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
    RemoteRecords remote(rank_, size_);
    try {
      const bench::SweepCounts counts = work(remote);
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
