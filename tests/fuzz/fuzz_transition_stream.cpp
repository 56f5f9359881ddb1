// Fuzz target: the experience stream blob a store keeps for self module assignment
// (core::TransitionStream::Deserialize). Beyond "no crash": a failure is std::invalid_argument,
// and bytes that are read are a well-formed stream (episodes in order, every step inside one,
// indices non-negative) that serialises back to exactly the same bytes.
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "core/transition_stream.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  mmrl::core::TransitionStream s;
  try {
    s = mmrl::core::TransitionStream::Deserialize(bytes);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  if (s.Serialize() != bytes) std::abort();  // read is what was written
  if (s.Behaviours().size() != s.Steps()) std::abort();
  for (int e = 0; e < s.Episodes(); ++e) {
    if (s.EpisodeBegin(e) >= s.EpisodeBegin(e + 1)) std::abort();  // every kept episode has a step
  }
  if (s.Episodes() > 0 && s.EpisodeBegin(s.Episodes()) != s.Steps()) std::abort();
  for (const auto& st : s.AllSteps()) {
    if (st.x < 0 || st.a < 0 || st.y < 0) std::abort();
  }
  return 0;
}
