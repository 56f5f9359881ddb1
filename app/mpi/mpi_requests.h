// The requests MPI ranks send rank 0, and what both sides share to send them (internal to
// app/mpi/): a request is one message (tag = its Op, bytes = app/record_wire.h) and gets one
// reply, but a write gets none (its sender goes on; one sender's messages arrive in order); a wait
// for a unit another rank runs is one request whose reply comes when that unit is stored. Nobody
// spins: the loops poll with short sleeps, so a rank's cores are left to TBB.
#pragma once

#include <mpi.h>

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "app/record_store.h"
#include "app/record_wire.h"
#include "bench/experiment/sweep_runner.h"

namespace mmrl::app::mpi {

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
extern std::atomic<int> g_terminated;  ///< lock-free: set in rank 0's signal handler, read by any thread
struct Terminated {};

/// Sleeps `wait`, then doubles it up to `cap`.
void Sleep(std::chrono::microseconds& wait, std::chrono::microseconds cap);
/// Waits for `request` without spinning (Terminated once g_terminated is set).
void Await(MPI_Request& request, MPI_Status* status);
void Send(const std::string& bytes, int to, int tag);
/// The next message from `from` with `tag` (any when negative), waiting without spinning.
std::string Receive(int from, int tag, MPI_Status* status);

/// A rank's counts, as its last message carries them to rank 0.
wire::Writer& Counts(wire::Writer& w, const bench::SweepCounts& c);
bench::SweepCounts Counts(wire::Reader& r);
void Add(bench::SweepCounts& a, const bench::SweepCounts& b);

/// A write: its sender does not wait for a reply.
bool Told(int op);

/// Rank 0's records as rank `rank` of `ranks` reaches them, by requests.
std::unique_ptr<RecordStore> MakeRemoteRecords(int rank, int ranks);

/// Rank 0's answer to one request; nullopt for a wait whose unit is not stored yet (asked again
/// after the next write).
std::optional<std::string> Serve(RecordStore& store, int op, const std::string& request);

}  // namespace mmrl::app::mpi
