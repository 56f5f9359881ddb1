#include "bench/config/yaml_input.h"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "bench/config/config_error.h"

namespace mmrl::bench {
namespace {

[[noreturn]] void Fail(const std::string& file, const YAML::Mark& mark, const std::string& what) {
  if (mark.line >= 0) throw ConfigError(fmt::format("{}:{}:{}: {}", file, mark.line + 1, mark.column + 1, what));
  throw ConfigError(fmt::format("{}: {}", file, what));
}

// Counts nodes as the document expands them (an alias counts each time it is used), and checks
// tags: "?" (a plain scalar or collection) and "!" (a quoted scalar) are what plain YAML gives;
// any other tag (!!python/object, !include, !!binary, ...) asks for a meaning mmrl does not give.
void Check(const YAML::Node& n, const std::string& file, int depth, long& nodes) {
  if (++nodes > kMaxYamlNodes) {
    Fail(file, n.Mark(),
         fmt::format("the document expands to more than {} values (aliases used over and over?); a config "
                     "is a few hundred",
                     kMaxYamlNodes));
  }
  if (depth > kMaxYamlDepth) Fail(file, n.Mark(), fmt::format("nested more than {} levels deep", kMaxYamlDepth));
  const std::string& tag = n.Tag();
  if (!tag.empty() && tag != "?" && tag != "!" && tag != "tag:yaml.org,2002:str" && tag != "tag:yaml.org,2002:map" &&
      tag != "tag:yaml.org,2002:seq") {
    Fail(file, n.Mark(), fmt::format("unknown YAML tag '{}': mmrl reads plain values, lists and maps", Printable(tag)));
  }
  if (n.IsMap()) {
    for (const auto& kv : n) {
      Check(kv.first, file, depth + 1, nodes);
      Check(kv.second, file, depth + 1, nodes);
    }
  } else if (n.IsSequence()) {
    for (const auto& item : n) Check(item, file, depth + 1, nodes);
  }
}

// The 1-based line of a document marker after the first document's content, 0 when none: a
// "---" before any content starts the first document; "..." ends one.
int SecondDocumentLine(const std::string& text) {
  bool content = false, ended = false;
  int number = 0;
  for (std::size_t at = 0; at <= text.size();) {
    const std::size_t end = std::min(text.find('\n', at), text.size());
    std::string_view line(text.data() + at, end - at);
    ++number;
    at = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    const bool marker = (line.substr(0, 3) == "---" || line.substr(0, 3) == "...") &&
                        (line.size() == 3 || line[3] == ' ' || line[3] == '\t');
    if (marker) {
      const bool start = line.substr(0, 3) == "---";
      if (start && (content || ended)) return number;  // "---" after a document: a second one
      if (!start) ended = content || ended;            // "..." ends the document
      continue;
    }
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos || line[first] == '#') continue;
    if (!content && !ended && line[0] == '%') continue;  // a directive (%YAML 1.2) before the document
    if (ended) return number;                            // content after "...": a second document
    content = true;
    if (end == text.size()) break;
  }
  return 0;
}

}  // namespace

YAML::Node LoadYaml(const std::string& text, const std::string& file) {
  if (text.size() > kMaxYamlBytes) {
    throw ConfigError(
        fmt::format("{}: {} bytes; a YAML file mmrl reads is at most {} (a config is a few kB): is this the "
                    "right file?",
                    file, text.size(), kMaxYamlBytes));
  }
  // yaml-cpp 0.7's LoadAll loops without end on some malformed input (found by fuzzing:
  // tests/fuzz/crashes/config/), so the first document is read with Load, and a second one is
  // found by its marker: a line "---" or "..." after the first document's content.
  if (const int line = SecondDocumentLine(text); line > 0) {
    throw ConfigError(
        fmt::format("{}:{}:1: a second YAML document (after '---' or '...'): a file holds one config, and the rest "
                    "would be ignored",
                    file, line));
  }
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(file, e.mark, "YAML syntax error: " + Printable(e.msg));
  }
  long nodes = 0;
  Check(doc, file, 0, nodes);
  return doc;
}

namespace {

// The length of the well-formed UTF-8 sequence at text[i] (1 to 4 bytes), 0 when it is not one.
std::size_t Utf8Length(const std::string& text, std::size_t i) {
  const auto u = static_cast<unsigned char>(text[i]);
  const std::size_t n = u < 0x80 ? 1 : (u >> 5) == 0x6 ? 2 : (u >> 4) == 0xe ? 3 : (u >> 3) == 0x1e ? 4 : 0;
  if (n == 0 || i + n > text.size()) return 0;
  std::uint32_t cp = n == 1 ? u : n == 2 ? u & 0x1f : n == 3 ? u & 0x0f : u & 0x07;
  for (std::size_t k = 1; k < n; ++k) {
    const auto c = static_cast<unsigned char>(text[i + k]);
    if ((c >> 6) != 0x2) return 0;
    cp = (cp << 6) | (c & 0x3f);
  }
  static constexpr std::uint32_t kLeast[] = {0, 0, 0x80, 0x800, 0x10000};
  if (cp < kLeast[n] || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff)) return 0;  // overlong, too large, surrogate
  return n;
}

}  // namespace

std::string Printable(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto u = static_cast<unsigned char>(text[i]);
    const std::size_t n = Utf8Length(text, i);
    if (n == 0 || (u < 0x20 && u != '\n' && u != '\t') || u == 0x7f) {  // a control character, or not UTF-8
      out += fmt::format("\\x{:02x}", u);
      ++i;
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  return out;
}

}  // namespace mmrl::bench
