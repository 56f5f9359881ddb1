#include "bench/planner/mdp_files.h"

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include <fmt/format.h>

namespace mmrl::bench {
namespace {

namespace fs = std::filesystem;

// A whole file in memory, read line by line with its line number for messages.
class Lines {
 public:
  explicit Lines(const fs::path& path) : path_(path.string()) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw MdpFileError(path_ + ": cannot open");
    std::stringstream s;
    s << in.rdbuf();
    text_ = s.str();
  }
  /// The next line that is not a comment (after the header); false at the end.
  bool Next(std::string_view& line) {
    while (pos_ < text_.size()) {
      const std::size_t end = std::min(text_.find('\n', pos_), text_.size());
      line = std::string_view(text_).substr(pos_, end - pos_);
      pos_ = end + 1;
      ++number_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      if (line.empty() || line.front() == '%') continue;
      return true;
    }
    return false;
  }
  /// The first line, the Matrix Market banner.
  std::string Banner() {
    const std::size_t end = std::min(text_.find('\n'), text_.size());
    pos_ = end + 1;
    number_ = 1;
    return text_.substr(0, end);
  }
  [[noreturn]] void Fail(const std::string& what) const { throw MdpFileError(fmt::format("{}:{}: {}", path_, number_, what)); }

 private:
  std::string path_, text_;
  std::size_t pos_ = 0;
  int number_ = 0;
};

// Splits `line` into numbers of type T; false when a field is not one.
template <class T>
bool Parse(std::string_view line, T* out, int n) {
  const char* p = line.data();
  const char* end = p + line.size();
  for (int i = 0; i < n; ++i) {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
    auto [next, ec] = std::from_chars(p, end, out[i]);
    if (ec != std::errc()) return false;
    p = next;
  }
  while (p < end && (*p == ' ' || *p == '\t')) ++p;
  return p == end;
}

// Reads "row col value" from `line`.
bool ParseEntry(std::string_view line, int& row, int& col, double& value) {
  const char* p = line.data();
  const char* end = p + line.size();
  auto skip = [&] {
    while (p < end && (*p == ' ' || *p == '\t')) ++p;
  };
  auto read = [&](auto& out) {
    skip();
    auto [next, ec] = std::from_chars(p, end, out);
    p = next;
    return ec == std::errc();
  };
  const bool ok = read(row) && read(col) && read(value);
  skip();
  return ok && p == end;
}

struct Coordinate {
  int rows = 0, cols = 0;
  std::vector<std::pair<std::pair<int, int>, double>> entries;  // 0-based (row, col), value
};

Coordinate ReadCoordinate(const fs::path& path) {
  Lines lines(path);
  if (lines.Banner().rfind("%%MatrixMarket matrix coordinate real general", 0) != 0) {
    lines.Fail("expected the banner '%%MatrixMarket matrix coordinate real general'");
  }
  std::string_view line;
  long size[3];
  if (!lines.Next(line) || !Parse(line, size, 3) || size[0] < 1 || size[1] < 1 || size[2] < 0) {
    lines.Fail("expected 'rows cols nonzeros'");
  }
  Coordinate c;
  c.rows = static_cast<int>(size[0]);
  c.cols = static_cast<int>(size[1]);
  c.entries.reserve(static_cast<std::size_t>(size[2]));
  for (long k = 0; k < size[2]; ++k) {
    if (!lines.Next(line)) lines.Fail(fmt::format("expected {} entries, found {}", size[2], k));
    int rc[2] = {0, 0};
    double v = 0;
    if (!ParseEntry(line, rc[0], rc[1], v)) lines.Fail("expected 'row col value'");
    if (rc[0] < 1 || rc[0] > c.rows || rc[1] < 1 || rc[1] > c.cols) {
      lines.Fail(fmt::format("entry ({}, {}) outside the {} x {} matrix", rc[0], rc[1], c.rows, c.cols));
    }
    c.entries.push_back({{rc[0] - 1, rc[1] - 1}, v});
  }
  std::sort(c.entries.begin(), c.entries.end());
  for (std::size_t k = 1; k < c.entries.size(); ++k) {
    if (c.entries[k].first == c.entries[k - 1].first) {
      throw MdpFileError(fmt::format("{}: entry ({}, {}) appears twice", path.string(), c.entries[k].first.first + 1,
                                     c.entries[k].first.second + 1));
    }
  }
  return c;
}

solver::Factor ToFactor(const Coordinate& c, const fs::path& path) {
  if (c.rows != c.cols) throw MdpFileError(fmt::format("{}: a factor must be square, got {} x {}", path.string(), c.rows, c.cols));
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(c.entries.size());
  for (const auto& [rc, v] : c.entries) t.emplace_back(rc.first, rc.second, v);
  solver::Factor f(c.rows, c.cols);
  f.setFromTriplets(t.begin(), t.end());
  return f;
}

solver::SparseRows ToRows(const Coordinate& c, const fs::path& path) {
  if (c.rows != c.cols) throw MdpFileError(fmt::format("{}: P must be square, got {} x {}", path.string(), c.rows, c.cols));
  solver::RowBuilder rows(c.rows, static_cast<long>(c.entries.size()));
  int row = 0;
  for (const auto& [rc, v] : c.entries) {
    while (row < rc.first) {
      rows.NextRow();
      ++row;
    }
    rows.Add(rc.second, v);
  }
  while (row < c.rows) {
    rows.NextRow();
    ++row;
  }
  return rows.Finish();
}

int CountActions(const fs::path& dir) {
  if (!fs::is_directory(dir)) throw MdpFileError(dir.string() + ": not a folder of MDP files");
  int a = 0;
  while (fs::exists(dir / fmt::format("Pb_{}.mtx", a))) ++a;
  if (a == 0) throw MdpFileError((dir / "Pb_0.mtx").string() + ": missing (is this an MDP folder written by gen_mdp.py?)");
  return a;
}

Eigen::MatrixXd ReadRewards(const fs::path& path, int S, int A) {
  Lines lines(path);
  if (lines.Banner().rfind("%%MatrixMarket matrix array real general", 0) != 0) {
    lines.Fail("expected the banner '%%MatrixMarket matrix array real general'");
  }
  std::string_view line;
  long size[2];
  if (!lines.Next(line) || !Parse(line, size, 2)) lines.Fail("expected 'rows cols'");
  if (size[0] != S || size[1] != A) lines.Fail(fmt::format("expected R of {} x {} (S x A), got {} x {}", S, A, size[0], size[1]));
  Eigen::MatrixXd R(S, A);
  for (long k = 0; k < static_cast<long>(S) * A; ++k) {  // column-major, as the format says
    double v = 0;
    if (!lines.Next(line) || !Parse(line, &v, 1)) lines.Fail("expected one number per line");
    R(k % S, k / S) = v;
  }
  return R;
}

std::vector<unsigned char> ReadTerminal(const fs::path& path, int S) {
  Lines lines(path);
  std::vector<unsigned char> t;
  std::string_view line;
  while (lines.Next(line)) {
    if (line != "0" && line != "1") lines.Fail("expected 0 or 1");
    t.push_back(line == "1" ? 1 : 0);
  }
  if (static_cast<int>(t.size()) != S) throw MdpFileError(fmt::format("{}: expected {} lines (S), got {}", path.string(), S, t.size()));
  return t;
}

void WriteCoordinate(const fs::path& path, const solver::Factor& f, const std::string& comment) {
  std::ofstream out(path);
  out << "%%MatrixMarket matrix coordinate real general\n% " << comment << "\n"
      << f.rows() << " " << f.cols() << " " << f.nonZeros() << "\n";
  for (int r = 0; r < f.outerSize(); ++r) {
    for (solver::Factor::InnerIterator it(f, r); it; ++it) out << fmt::format("{} {} {:.17g}\n", r + 1, it.col() + 1, it.value());
  }
  out.flush();
  if (!out) throw MdpFileError(path.string() + ": write failed");
}

}  // namespace

solver::FactoredMdp ReadFactoredMdp(const std::string& folder) {
  const fs::path dir(folder);
  const int A = CountActions(dir);
  solver::FactoredMdp m;
  for (int a = 0; a < A; ++a) {
    const fs::path pb = dir / fmt::format("Pb_{}.mtx", a), po = dir / fmt::format("Po_{}.mtx", a);
    m.Pb.push_back(ToFactor(ReadCoordinate(pb), pb));
    m.Po.push_back(ToFactor(ReadCoordinate(po), po));
  }
  m.nb = static_cast<int>(m.Pb[0].rows());
  m.no = static_cast<int>(m.Po[0].rows());
  m.R = ReadRewards(dir / "R.mtx", m.States(), A);
  m.terminal = ReadTerminal(dir / "terminal.txt", m.States());
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    throw MdpFileError(folder + ": " + e.what());
  }
  return m;
}

solver::SparseMdp ReadExplicitMdp(const std::string& folder) {
  const fs::path dir(folder);
  const int A = CountActions(dir);
  solver::SparseMdp m;
  if (fs::exists(dir / "P_0.mtx")) {
    for (int a = 0; a < A; ++a) {
      const fs::path p = dir / fmt::format("P_{}.mtx", a);
      try {
        m.P.push_back(ToRows(ReadCoordinate(p), p));
      } catch (const std::invalid_argument& e) {
        throw MdpFileError(p.string() + ": " + e.what());
      }
    }
    m.terminal = ReadTerminal(dir / "terminal.txt", m.P[0].Size());
    m.R = ReadRewards(dir / "R.mtx", m.P[0].Size(), A);
  } else {  // written with --no-joint: the joint matrices are the Kronecker products of the factors
    m = solver::ToExplicit(ReadFactoredMdp(folder));
  }
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    throw MdpFileError(folder + ": " + e.what());
  }
  return m;
}

void WriteMdp(const solver::FactoredMdp& m, const std::string& folder, bool with_joint) {
  m.Validate();
  if (m.nh > 1) {
    throw std::invalid_argument("WriteMdp: the benchmark MDP format (gen_mdp.py) has two factors; this model has a heading "
                                "factor of " + std::to_string(m.nh) + " sectors");
  }
  const fs::path dir(folder);
  fs::create_directories(dir);
  for (int a = 0; a < m.Actions(); ++a) {
    WriteCoordinate(dir / fmt::format("Pb_{}.mtx", a), m.Pb[a], fmt::format("Pb action {}, written by mmrl", a));
    WriteCoordinate(dir / fmt::format("Po_{}.mtx", a), m.Po[a], fmt::format("Po action {}, written by mmrl", a));
  }
  if (with_joint) {
    for (int a = 0; a < m.Actions(); ++a) {
      std::ofstream out(dir / fmt::format("P_{}.mtx", a));
      out << "%%MatrixMarket matrix coordinate real general\n% P action " << a << " = kron(Pb, Po), written by mmrl\n"
          << m.States() << " " << m.States() << " " << m.Pb[a].nonZeros() * m.Po[a].nonZeros() << "\n";
      std::vector<std::pair<int, double>> row;
      for (int s = 0; s < m.States(); ++s) {
        row.clear();
        solver::KroneckerRow(m, a, s, row);
        for (const auto& [c, p] : row) out << fmt::format("{} {} {:.17g}\n", s + 1, c + 1, p);
      }
      out.flush();
      if (!out) throw MdpFileError((dir / fmt::format("P_{}.mtx", a)).string() + ": write failed");
    }
  }
  std::ofstream r(dir / "R.mtx");
  r << "%%MatrixMarket matrix array real general\n% expected reward R[s,a], S x A, column-major\n"
    << m.States() << " " << m.Actions() << "\n";
  for (int a = 0; a < m.Actions(); ++a) {
    for (int s = 0; s < m.States(); ++s) r << fmt::format("{:.17g}\n", m.R(s, a));
  }
  std::ofstream t(dir / "terminal.txt");
  for (unsigned char v : m.terminal) t << (v ? "1\n" : "0\n");
  std::ofstream meta(dir / "meta.json");
  meta << fmt::format("{{\n \"generator\": \"mmrl export-mdp\",\n \"nb\": {},\n \"no\": {},\n \"S\": {},\n \"A\": {},\n"
                      " \"state_index\": \"s = b*no + o (0-based); .mtx files are 1-based\",\n"
                      " \"terminal_semantics\": \"V(s)=0 for terminal s; equivalently absorbing self-loop with reward 0\"\n}}\n",
                      m.nb, m.no, m.States(), m.Actions());
  r.flush();
  t.flush();
  meta.flush();
  if (!r || !t || !meta) throw MdpFileError(folder + ": write failed");
}

}  // namespace mmrl::bench
