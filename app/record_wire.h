// Records as bytes, for messages between MPI ranks: a little-endian, length-prefixed encoding of
// exactly the fields of common/records.h (doubles bit for bit, so a record sent and received is
// the record, and rows written from it are the rows a single process writes). No MPI here: the
// encoding is tested on its own (tests/app/record_wire_test.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "bench/store/result_store.h"
#include "common/records.h"

namespace mmrl::app::wire {

class Writer {
 public:
  Writer& Int(std::int64_t v);
  Writer& Real(double v);
  Writer& Text(const std::string& s);
  Writer& Agent(const reports::AgentRecord& a);
  Writer& Seed(const reports::LearnSeedRecord& s);  ///< without its agents
  Writer& Plan(const reports::PlanRecord& p);       ///< one module's planning (inside Seed)
  Writer& Trace(const std::vector<reports::TraceRow>& rows);
  Writer& Unit(const bench::UnitRow& u);
  const std::string& Bytes() const { return out_; }

 private:
  std::string out_;
};

/// Reads what a Writer wrote, in the same order; std::runtime_error on a short or malformed message.
class Reader {
 public:
  explicit Reader(const std::string& bytes) : in_(bytes) {}
  explicit Reader(std::string&&) = delete;  ///< reads in place: the bytes must outlive the reader
  std::int64_t Int();
  double Real();
  std::string Text();
  reports::AgentRecord Agent();
  reports::LearnSeedRecord Seed();
  reports::PlanRecord Plan();
  std::vector<reports::TraceRow> Trace();
  bench::UnitRow Unit();
  bool Done() const { return at_ == in_.size(); }

 private:
  const std::string& in_;
  std::size_t at_ = 0;
};

}  // namespace mmrl::app::wire
