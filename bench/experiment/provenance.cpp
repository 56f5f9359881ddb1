#include "bench/experiment/provenance.h"

#include "bench/runner/batch_runner.h"
#include "mmrl_revision.h"

namespace mmrl::bench {

const char* BuildRevision() { return MMRL_BUILD_REVISION; }
const char* Version() { return MMRL_VERSION; }

std::uint64_t HashText(const std::string& text) {
  Fnv1a h;
  h.Bytes(text.data(), text.size());
  return h.Value();
}

}  // namespace mmrl::bench
