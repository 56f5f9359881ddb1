#include "bench/store/store_json.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "bench/store/sqlite_db.h"

namespace mmrl::bench::json {
namespace {

std::string Quote(std::string_view s) {
  std::string out = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buf;
    } else {
      out += c;
    }
  }
  return out + "\"";
}

std::string Number(double v) {
  if (std::isnan(v)) return "\"NaN\"";
  if (std::isinf(v)) return v > 0 ? "\"Infinity\"" : "\"-Infinity\"";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Number(long v) { return std::to_string(v); }
std::string Number(int v) { return std::to_string(v); }

template <typename T, typename F>
std::string Array(const std::vector<T>& v, F item) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += ',';
    out += item(v[i]);
  }
  return out + "]";
}

// A parsed value: an array of values, or a scalar kept as its text (strings unquoted).
struct Value {
  bool array = false, string = false;
  std::string text;
  std::vector<Value> items;
};

class Parser {
 public:
  explicit Parser(std::string_view text) : s_(text) {}

  Value Document() {
    Value v = Parse();
    Skip();
    if (i_ != s_.size()) Fail("trailing text");
    return v;
  }

 private:
  [[noreturn]] void Fail(const char* what) const {
    throw StoreError("malformed JSON in the store (" + std::string(what) + " at offset " + std::to_string(i_) +
                     "): " + std::string(s_.substr(0, 80)));
  }
  void Skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  Value Parse() {
    Skip();
    if (i_ >= s_.size()) Fail("unexpected end");
    Value v;
    if (s_[i_] == '[') {
      v.array = true;
      ++i_;
      Skip();
      if (i_ < s_.size() && s_[i_] == ']') {
        ++i_;
        return v;
      }
      while (true) {
        v.items.push_back(Parse());
        Skip();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
        } else if (i_ < s_.size() && s_[i_] == ']') {
          ++i_;
          return v;
        } else {
          Fail("expected ',' or ']'");
        }
      }
    }
    if (s_[i_] == '"') {
      v.string = true;
      for (++i_; i_ < s_.size() && s_[i_] != '"'; ++i_) {
        if (s_[i_] != '\\') {
          v.text += s_[i_];
          continue;
        }
        if (++i_ >= s_.size()) Fail("unterminated escape");
        const char e = s_[i_];
        if (e == 'u') {
          if (i_ + 4 >= s_.size()) Fail("short \\u escape");
          const long code = std::strtol(std::string(s_.substr(i_ + 1, 4)).c_str(), nullptr, 16);
          if (code > 0x7f) Fail("non-ASCII \\u escape");
          v.text += static_cast<char>(code);
          i_ += 4;
        } else {
          v.text += e == 'n' ? '\n' : e == 't' ? '\t' : e == 'r' ? '\r' : e;
        }
      }
      if (i_ >= s_.size()) Fail("unterminated string");
      ++i_;
      return v;
    }
    const std::size_t start = i_;
    while (i_ < s_.size() && std::string_view("+-.0123456789eE").find(s_[i_]) != std::string_view::npos) ++i_;
    if (i_ == start) Fail("expected a value");
    v.text = std::string(s_.substr(start, i_ - start));
    return v;
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

double ToDouble(const Value& v) {
  if (v.array) throw StoreError("malformed JSON in the store: a list where a number belongs");
  if (v.string) {
    if (v.text == "NaN") return std::numeric_limits<double>::quiet_NaN();
    if (v.text == "Infinity") return std::numeric_limits<double>::infinity();
    if (v.text == "-Infinity") return -std::numeric_limits<double>::infinity();
    throw StoreError("malformed JSON in the store: '" + v.text + "' is not a number");
  }
  char* end = nullptr;
  const double d = std::strtod(v.text.c_str(), &end);
  if (*end != '\0') throw StoreError("malformed JSON in the store: '" + v.text + "' is not a number");
  return d;
}

long ToLong(const Value& v) {
  char* end = nullptr;
  errno = 0;
  const long n = v.array || v.string ? 0 : std::strtol(v.text.c_str(), &end, 10);
  if (v.array || v.string || *end != '\0' || errno != 0) {
    throw StoreError("malformed JSON in the store: '" + v.text + "' is not an integer");
  }
  return n;
}

const std::vector<Value>& Items(const Value& v) {
  if (!v.array) throw StoreError("malformed JSON in the store: expected a list, got '" + v.text + "'");
  return v.items;
}

template <typename T, typename F>
std::vector<T> List(std::string_view text, F convert) {
  const Value document = Parser(text).Document();
  std::vector<T> out;
  for (const Value& item : Items(document)) out.push_back(convert(item));
  return out;
}

}  // namespace

std::string Strings(const std::vector<std::string>& v) {
  return Array(v, [](const std::string& s) { return Quote(s); });
}
std::string Ints(const std::vector<int>& v) {
  return Array(v, [](int x) { return Number(x); });
}
std::string Doubles(const std::vector<double>& v) {
  return Array(v, [](double x) { return Number(x); });
}
std::string Matrix(const std::vector<std::vector<long>>& m) {
  return Array(m, [](const std::vector<long>& row) { return Array(row, [](long x) { return Number(x); }); });
}
std::string Matrix(const std::vector<std::vector<double>>& m) {
  return Array(m, [](const std::vector<double>& row) { return Doubles(row); });
}

std::vector<std::string> ParseStrings(std::string_view text) {
  return List<std::string>(text, [](const Value& v) {
    if (!v.string) throw StoreError("malformed JSON in the store: expected a string, got '" + v.text + "'");
    return v.text;
  });
}
std::vector<int> ParseInts(std::string_view text) {
  return List<int>(text, [](const Value& v) { return static_cast<int>(ToLong(v)); });
}
std::vector<double> ParseDoubles(std::string_view text) { return List<double>(text, ToDouble); }
std::vector<std::vector<long>> ParseLongMatrix(std::string_view text) {
  return List<std::vector<long>>(text, [](const Value& row) {
    std::vector<long> out;
    for (const Value& x : Items(row)) out.push_back(ToLong(x));
    return out;
  });
}
std::vector<std::vector<double>> ParseDoubleMatrix(std::string_view text) {
  return List<std::vector<double>>(text, [](const Value& row) {
    std::vector<double> out;
    for (const Value& x : Items(row)) out.push_back(ToDouble(x));
    return out;
  });
}

}  // namespace mmrl::bench::json
