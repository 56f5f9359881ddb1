#include "core/transition_stream.h"

#include <cstring>
#include <stdexcept>

#include "common/check.h"

namespace mmrl::core {

void TransitionStream::Add(int x, int a, int y, int behaviour) {
  MMRL_ASSERT(x >= 0 && a >= 0 && a < 32768 && y >= 0 && y < 32768 && behaviour >= 0 && behaviour < 128);
  steps_.push_back({static_cast<std::int32_t>(x), static_cast<std::int16_t>(a), static_cast<std::int16_t>(y)});
  behaviour_.push_back(static_cast<std::int8_t>(behaviour));
}

void TransitionStream::EndEpisode() {
  if (steps_.size() > starts_.back()) starts_.push_back(steps_.size());
}

void TransitionStream::Append(const TransitionStream& other) {
  EndEpisode();
  const std::size_t base = steps_.size();
  steps_.insert(steps_.end(), other.steps_.begin(),
                other.steps_.begin() + static_cast<std::ptrdiff_t>(other.starts_.back()));
  behaviour_.insert(behaviour_.end(), other.behaviour_.begin(),
                    other.behaviour_.begin() + static_cast<std::ptrdiff_t>(other.starts_.back()));
  for (std::size_t e = 1; e < other.starts_.size(); ++e) starts_.push_back(base + other.starts_[e]);
}

std::span<const OpponentStep> TransitionStream::Episode(int e) const {
  MMRL_ASSERT(e >= 0 && e < Episodes());
  const std::size_t b = starts_[static_cast<std::size_t>(e)], end = starts_[static_cast<std::size_t>(e) + 1];
  return {steps_.data() + b, end - b};
}

namespace {

constexpr char kMagic[8] = {'M', 'M', 'R', 'L', 'S', 'T', 'R', '1'};
static_assert(sizeof(OpponentStep) == 8, "OpponentStep is stored as 8 bytes");

template <class T>
void Put(std::string& out, const T* data, std::size_t n) {
  out.append(reinterpret_cast<const char*>(data), n * sizeof(T));  // little-endian on our targets
}

template <class T>
void Take(const std::string& in, std::size_t& at, T* data, std::size_t n) {
  if (n > (in.size() - at) / sizeof(T))
    throw std::invalid_argument("TransitionStream::Deserialize: the bytes end early");
  if (n == 0) return;  // an empty vector's data() may be null, which memcpy may not be given
  std::memcpy(data, in.data() + at, n * sizeof(T));
  at += n * sizeof(T);
}

}  // namespace

std::string TransitionStream::Serialize() const {
  const std::uint64_t episodes = static_cast<std::uint64_t>(Episodes()), steps = starts_.back();
  std::string out(kMagic, sizeof kMagic);
  Put(out, &episodes, 1);
  Put(out, &steps, 1);
  std::vector<std::uint64_t> starts(starts_.begin(), starts_.end() - 1);  // closed episodes only
  Put(out, starts.data(), starts.size());
  Put(out, steps_.data(), steps);
  Put(out, behaviour_.data(), steps);
  return out;
}

TransitionStream TransitionStream::Deserialize(const std::string& bytes) {
  if (bytes.size() < sizeof kMagic || bytes.compare(0, sizeof kMagic, kMagic, sizeof kMagic) != 0) {
    throw std::invalid_argument("TransitionStream::Deserialize: not a serialised transition stream");
  }
  std::size_t at = sizeof kMagic;
  std::uint64_t episodes = 0, steps = 0;
  Take(bytes, at, &episodes, 1);
  Take(bytes, at, &steps, 1);
  if (episodes > steps || steps > bytes.size())
    throw std::invalid_argument("TransitionStream::Deserialize: bad counts");
  std::vector<std::uint64_t> starts(episodes);
  Take(bytes, at, starts.data(), starts.size());
  TransitionStream s;
  s.steps_.resize(steps);
  s.behaviour_.resize(steps);
  Take(bytes, at, s.steps_.data(), steps);
  Take(bytes, at, s.behaviour_.data(), steps);
  if (at != bytes.size()) throw std::invalid_argument("TransitionStream::Deserialize: trailing bytes");
  s.starts_.clear();
  for (std::size_t e = 0; e < starts.size(); ++e) {
    if ((e == 0 && starts[e] != 0) || (e > 0 && starts[e] <= starts[e - 1]) || starts[e] >= steps) {
      throw std::invalid_argument("TransitionStream::Deserialize: episode starts out of order");
    }
    s.starts_.push_back(starts[e]);
  }
  if (episodes == 0 && steps != 0)
    throw std::invalid_argument("TransitionStream::Deserialize: steps outside any episode");
  s.starts_.push_back(steps);
  for (const auto& st : s.steps_) {
    if (st.x < 0 || st.a < 0 || st.y < 0) throw std::invalid_argument("TransitionStream::Deserialize: negative index");
  }
  return s;
}

}  // namespace mmrl::core
