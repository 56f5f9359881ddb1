#include "app/record_wire.h"

#include <cstring>
#include <limits>

namespace mmrl::app::wire {
namespace {

template <class T>
void Put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// A count read from a message: never more elements than bytes left (so a corrupt count cannot
// make us allocate without bound).
std::size_t Count(Reader& r, std::size_t left) {
  const std::int64_t n = r.Int();
  if (n < 0 || static_cast<std::size_t>(n) > left) throw std::runtime_error("wire: bad count");
  return static_cast<std::size_t>(n);
}

}  // namespace

Writer& Writer::Int(std::int64_t v) {
  Put(out_, v);
  return *this;
}

Writer& Writer::Real(double v) {
  Put(out_, v);
  return *this;
}

Writer& Writer::Text(const std::string& s) {
  Int(static_cast<std::int64_t>(s.size()));
  out_ += s;
  return *this;
}

std::int64_t Reader::Int() {
  if (in_.size() - at_ < sizeof(std::int64_t)) throw std::runtime_error("wire: message too short");
  std::int64_t v;
  std::memcpy(&v, in_.data() + at_, sizeof v);
  at_ += sizeof v;
  return v;
}

double Reader::Real() {
  if (in_.size() - at_ < sizeof(double)) throw std::runtime_error("wire: message too short");
  double v;
  std::memcpy(&v, in_.data() + at_, sizeof v);
  at_ += sizeof v;
  return v;
}

std::string Reader::Text() {
  const std::int64_t n = Int();
  if (n < 0 || static_cast<std::size_t>(n) > in_.size() - at_) throw std::runtime_error("wire: bad text length");
  std::string s = in_.substr(at_, static_cast<std::size_t>(n));
  at_ += static_cast<std::size_t>(n);
  return s;
}

std::size_t Reader::Left() const { return in_.size() - at_; }

bool Reader::Flag() {
  const std::int64_t n = Int();
  if (n != 0 && n != 1) throw std::runtime_error("wire: a flag that is neither 0 nor 1");
  return n == 1;
}

// Every value by its type; a record field by field in its declared order (common/record_fields.h).
template <class T>
void Writer::Value(const T& v, const char* skip) {
  if constexpr (records::Record<T>) {
    records::ForEachField<T>([&](const char* name, auto member, const records::Col&) {
      if (skip != nullptr && std::strcmp(name, skip) == 0) {
        Int(0);  // an empty list in its place
      } else {
        Value(v.*member);
      }
    });
  } else if constexpr (records::IsVector<T>::value) {
    Int(static_cast<std::int64_t>(v.size()));
    for (const auto& e : v) Value(e);
  } else if constexpr (records::IsOptional<T>::value) {
    Int(v.has_value());
    if (v) Value(*v);
  } else if constexpr (std::is_same_v<T, std::string>) {
    Text(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    Real(v);
  } else {
    Int(static_cast<std::int64_t>(v));
  }
}

template <class T>
void Reader::Value(T& v) {
  if constexpr (records::Record<T>) {
    records::ForEachField<T>([&](const char*, auto member, const records::Col&) { Value(v.*member); });
  } else if constexpr (records::IsVector<T>::value) {
    v.resize(Count(*this, Left()));
    for (std::size_t i = 0; i < v.size(); ++i) {
      typename T::value_type e{};  // by value: std::vector<bool> has no element references
      Value(e);
      v[i] = std::move(e);
    }
  } else if constexpr (records::IsOptional<T>::value) {
    v.reset();
    if (Flag()) Value(v.emplace());
  } else if constexpr (std::is_same_v<T, std::string>) {
    v = Text();
  } else if constexpr (std::is_floating_point_v<T>) {
    v = Real();
  } else if constexpr (std::is_same_v<T, bool>) {
    v = Flag();
  } else if constexpr (std::is_integral_v<T>) {
    // Only what a Writer makes is read: a value the field cannot hold is a malformed message.
    const std::int64_t n = Int();
    if constexpr (std::is_unsigned_v<T> && sizeof(T) == sizeof(std::int64_t)) {
      v = static_cast<T>(n);  // written as the same 64 bits
    } else {
      if (n < static_cast<std::int64_t>(std::numeric_limits<T>::min()) ||
          n > static_cast<std::int64_t>(std::numeric_limits<T>::max()))
        throw std::runtime_error("wire: an integer out of its field's range");
      v = static_cast<T>(n);
    }
  } else {
    v = static_cast<T>(Int());
  }
}

Writer& Writer::Agent(const records::AgentRecord& a) {
  Value(a);
  return *this;
}
Writer& Writer::Plan(const records::PlanRecord& p) {
  Value(p);
  return *this;
}
Writer& Writer::Seed(const records::LearnSeedRecord& s) {
  Value(s, "agents");
  return *this;
}
Writer& Writer::Trace(const std::vector<records::TraceRow>& rows) {
  Value(rows);
  return *this;
}
Writer& Writer::Unit(const bench::UnitRow& u) {
  Value(u);
  return *this;
}

template <class T>
T Reader::Read() {
  T v;
  Value(v);
  return v;
}

records::AgentRecord Reader::Agent() { return Read<records::AgentRecord>(); }
records::LearnSeedRecord Reader::Seed() { return Read<records::LearnSeedRecord>(); }
records::PlanRecord Reader::Plan() { return Read<records::PlanRecord>(); }
std::vector<records::TraceRow> Reader::Trace() { return Read<std::vector<records::TraceRow>>(); }
bench::UnitRow Reader::Unit() { return Read<bench::UnitRow>(); }

}  // namespace mmrl::app::wire
