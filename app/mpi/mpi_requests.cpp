// The requests between ranks: messages sent and received without spinning a core, the records
// of rank 0 as another rank reaches them (RemoteRecords), and rank 0's answer to one request.
#include "app/mpi/mpi_requests.h"

#include <chrono>
#include <limits>
#include <stdexcept>
#include <thread>

#include "app/record_wire.h"

namespace mmrl::app::mpi {

std::atomic<int> g_terminated{0};
static_assert(std::atomic<int>::is_always_lock_free);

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

// A write: its sender does not wait for a reply.
bool Told(int op) {
  return op == kSaveAgent || op == kSaveSeed || op == kSaveBlob || op == kSaveTrace || op == kSaveUnit;
}

namespace {

// What a request carries, each value as the wire writes it.
void Put(wire::Writer& w, int v) { w.Int(v); }
void Put(wire::Writer& w, bool v) { w.Int(v); }
void Put(wire::Writer& w, const std::string& v) { w.Text(v); }
void Put(wire::Writer& w, const records::AgentRecord& v) { w.Agent(v); }
void Put(wire::Writer& w, const records::LearnSeedRecord& v) { w.Seed(v); }
void Put(wire::Writer& w, const std::vector<records::TraceRow>& v) { w.Trace(v); }
void Put(wire::Writer& w, const bench::UnitRow& v) { w.Unit(v); }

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

}  // namespace

std::unique_ptr<RecordStore> MakeRemoteRecords(int rank, int ranks) {
  return std::make_unique<RemoteRecords>(rank, ranks);
}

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

}  // namespace mmrl::app::mpi
