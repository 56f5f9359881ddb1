// Fuzz target: the messages MPI ranks exchange (app/record_wire.h). The first input byte picks
// what the receiver reads (an agent's trials, a learning seed, a plan, a trace, a unit's cost),
// the rest is the message. Beyond "no crash": a failure is std::runtime_error, and a message read
// to its end encodes back to exactly the same bytes (a record sent is the record received).
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "app/record_wire.h"

namespace {

using mmrl::app::wire::Reader;
using mmrl::app::wire::Writer;

// Reads one record of kind `kind`; the bytes a Writer makes of it ("" when it has no exact
// inverse: a seed travels without its agents).
std::string ReadAndEncode(int kind, Reader& r) {
  Writer w;
  switch (kind % 5) {
    case 0:
      return w.Agent(r.Agent()).Bytes();
    case 1:
      r.Seed();
      return "";
    case 2:
      return w.Plan(r.Plan()).Bytes();
    case 3:
      return w.Trace(r.Trace()).Bytes();
    default:
      return w.Unit(r.Unit()).Bytes();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string message(reinterpret_cast<const char*>(data) + 1, size - 1);
  Reader r(message);
  std::string again;
  try {
    again = ReadAndEncode(data[0], r);
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (r.Done() && data[0] % 5 != 1 && again != message) std::abort();
  return 0;
}
