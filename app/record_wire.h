// Records as bytes, for messages between MPI ranks: a little-endian, length-prefixed encoding of
// exactly the declared fields of common/records.h, in their declared order (`Fields`; doubles bit
// for bit, so a record sent and received is the record, and rows written from it are the rows a
// single process writes). A field added to a record is on the wire with no change here. No MPI here: the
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
  Writer& Agent(const records::AgentRecord& a);
  Writer& Seed(const records::LearnSeedRecord& s);  ///< without its agents
  Writer& Plan(const records::PlanRecord& p);       ///< one module's planning (inside Seed)
  Writer& Trace(const std::vector<records::TraceRow>& rows);
  Writer& Unit(const bench::UnitRow& u);
  const std::string& Bytes() const { return out_; }

 private:
  /// Any declared record or field type; the field named `skip` goes as an empty list.
  template <class T>
  void Value(const T& v, const char* skip = nullptr);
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
  records::AgentRecord Agent();
  records::LearnSeedRecord Seed();
  records::PlanRecord Plan();
  std::vector<records::TraceRow> Trace();
  bench::UnitRow Unit();
  bool Done() const { return at_ == in_.size(); }

 private:
  template <class T>
  void Value(T& v);
  template <class T>
  T Read();
  std::size_t Left() const;
  bool Flag();  ///< a bool or an optional's presence: 0 or 1, anything else malformed
  const std::string& in_;
  std::size_t at_ = 0;
};

}  // namespace mmrl::app::wire
