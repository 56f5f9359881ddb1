#include "bench/planner/mdp_files.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include <unistd.h>

#include <fmt/format.h>

#include "bench/config/config_error.h"
#include "bench/config/mdp_manifest.h"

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
  [[noreturn]] void Fail(const std::string& what) const {
    throw MdpFileError(fmt::format("{}:{}: {}", path_, number_, what));
  }
  /// Bytes not yet read: a header's counts are checked against them before anything is allocated.
  std::size_t Remaining() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }
  int Number() const { return number_; }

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

// The shortest line an entry can take ("1 1 1\n"), and a value ("0\n"): a header that declares
// more entries than its file could hold is refused before anything is allocated.
constexpr std::size_t kMinEntryBytes = 6, kMinValueBytes = 2;
// Rows of a transition matrix must sum to 1 within this (files print 7 or more digits).
constexpr double kRowSumTolerance = 1e-6;

struct Entry {
  int row = 0, col = 0;  // 0-based
  double value = 0;
  int line = 0;  // where it was read, for messages
  bool operator<(const Entry& o) const { return row != o.row ? row < o.row : col < o.col; }
  bool SamePlace(const Entry& o) const { return row == o.row && col == o.col; }
};

struct Coordinate {
  std::string path;
  int rows = 0, cols = 0;
  std::vector<Entry> entries;  // sorted by (row, col)
};

Coordinate ReadCoordinate(const fs::path& path) {
  Lines lines(path);
  if (lines.Banner().rfind("%%MatrixMarket matrix coordinate real general", 0) != 0) {
    lines.Fail("expected the banner '%%MatrixMarket matrix coordinate real general'");
  }
  std::string_view line;
  long size[3];
  if (!lines.Next(line) || !Parse(line, size, 3)) lines.Fail("expected 'rows cols nonzeros' (three whole numbers)");
  if (size[0] < 1 || size[1] < 1 || size[0] > kMaxMdpDimension || size[1] > kMaxMdpDimension) {
    lines.Fail(fmt::format("expected 1 to {} rows and columns, got {} x {}", kMaxMdpDimension, size[0], size[1]));
  }
  if (size[2] < 0 || static_cast<double>(size[2]) > static_cast<double>(size[0]) * static_cast<double>(size[1])) {
    lines.Fail(fmt::format("expected 0 to rows x cols = {} nonzeros, got {}",
                           static_cast<double>(size[0]) * static_cast<double>(size[1]), size[2]));
  }
  if (static_cast<std::size_t>(size[2]) > lines.Remaining() / kMinEntryBytes + 1) {
    lines.Fail(
        fmt::format("declares {} entries, but the {} bytes after the header hold at most {} (is the file cut short?)",
                    size[2], lines.Remaining(), lines.Remaining() / kMinEntryBytes + 1));
  }
  Coordinate c;
  c.path = path.string();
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
    if (!std::isfinite(v) || v < 0 || v > 1) lines.Fail(fmt::format("expected a probability in [0, 1], got {}", line));
    c.entries.push_back({rc[0] - 1, rc[1] - 1, v, lines.Number()});
  }
  if (lines.Next(line)) lines.Fail(fmt::format("more entries than the {} the header declares", size[2]));
  std::stable_sort(c.entries.begin(), c.entries.end());  // stable: of two duplicates, the earlier line first
  for (std::size_t k = 1; k < c.entries.size(); ++k) {
    if (c.entries[k - 1].SamePlace(c.entries[k])) {
      throw MdpFileError(fmt::format("{}:{}: entry ({}, {}) appears twice (first on line {})", c.path,
                                     c.entries[k].line, c.entries[k].row + 1, c.entries[k].col + 1,
                                     c.entries[k - 1].line));
    }
  }
  return c;
}

// Every row of a transition matrix sums to 1, except the rows `may_be_empty` allows to have no
// entries (terminal states of a joint matrix: their successors are never read).
void CheckStochastic(const Coordinate& c, const std::vector<unsigned char>* may_be_empty) {
  std::size_t k = 0;
  for (int row = 0; row < c.rows; ++row) {
    const std::size_t first = k;
    double sum = 0;
    for (; k < c.entries.size() && c.entries[k].row == row; ++k) sum += c.entries[k].value;
    if (first == k && may_be_empty && (*may_be_empty)[static_cast<std::size_t>(row)]) continue;
    if (std::abs(sum - 1.0) > kRowSumTolerance) {
      const std::string where =
          first == k ? "it has no entries"
                     : fmt::format("entries on lines {} to {}", c.entries[first].line, c.entries[k - 1].line);
      throw MdpFileError(
          fmt::format("{}: row {} sums to {:.9g}, expected 1 (within {:g}; {}): a transition matrix's rows are "
                      "probability distributions",
                      c.path, row + 1, sum, kRowSumTolerance, where));
    }
  }
}

solver::Factor ToFactor(const Coordinate& c, const fs::path& path) {
  if (c.rows != c.cols)
    throw MdpFileError(fmt::format("{}: a factor must be square, got {} x {}", path.string(), c.rows, c.cols));
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(c.entries.size());
  for (const Entry& e : c.entries) t.emplace_back(e.row, e.col, e.value);
  solver::Factor f(c.rows, c.cols);
  f.setFromTriplets(t.begin(), t.end());
  return f;
}

solver::SparseRows ToRows(const Coordinate& c, const fs::path& path) {
  if (c.rows != c.cols)
    throw MdpFileError(fmt::format("{}: P must be square, got {} x {}", path.string(), c.rows, c.cols));
  solver::RowBuilder rows(c.rows, static_cast<long>(c.entries.size()));
  int row = 0;
  for (const Entry& e : c.entries) {
    while (row < e.row) {
      rows.NextRow();
      ++row;
    }
    rows.Add(e.col, e.value);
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
  if (a == 0)
    throw MdpFileError((dir / "Pb_0.mtx").string() + ": missing (is this an MDP folder written by gen_mdp.py?)");
  // Every Po_<a> of the A actions, and P_<a> for all of them or none; nothing beyond A - 1.
  auto fail = [&](const std::string& file, const char* what) {
    throw MdpFileError(fmt::format("{}: {} (the folder has Pb_0.mtx to Pb_{}.mtx, so {} actions)",
                                   (dir / file).string(), what, a - 1, a));
  };
  const bool joint = fs::exists(dir / "P_0.mtx");
  for (int b = 0; b < a; ++b) {
    if (!fs::exists(dir / fmt::format("Po_{}.mtx", b))) fail(fmt::format("Po_{}.mtx", b), "missing");
    if (joint && !fs::exists(dir / fmt::format("P_{}.mtx", b)))
      fail(fmt::format("P_{}.mtx", b), "missing while P_0.mtx is there");
  }
  for (const char* prefix : {"Po", "P"}) {
    if (fs::exists(dir / fmt::format("{}_{}.mtx", prefix, a)))
      fail(fmt::format("{}_{}.mtx", prefix, a), "one action too many");
  }
  return a;
}

// A folder written by gen_mdp.py or export-mdp lists its files and their sizes in meta.json: a
// folder whose files do not all belong to that model (a joint matrix left by an older export, a
// factor rewritten by hand) is refused rather than solved as a mixture of two models.
void CheckBelongTogether(const fs::path& dir, int A, bool joint) {
  const fs::path meta_path = dir / "meta.json";
  std::optional<MdpManifest> meta;
  try {
    meta = ReadMdpManifest(meta_path.string());
  } catch (const ConfigError& e) {
    throw MdpFileError(e.what());
  }
  if (!meta || !meta->lists_files) return;  // hand-made, or an older meta.json: nothing to check against
  if (meta->joint.empty() && fs::exists(dir / "P_0.mtx")) {
    throw MdpFileError(
        fmt::format("{}: not part of this model: {} lists no joint matrices (P_<a>.mtx), so this one is left "
                    "from an older export; write the model into a fresh folder",
                    (dir / "P_0.mtx").string(), meta_path.string()));
  }
  for (const auto& [kind, names] :
       {std::pair{"Pb", &meta->pb}, std::pair{"Po", &meta->po}, std::pair{"P", &meta->joint}}) {
    if (!names->empty() && static_cast<int>(names->size()) != A) {
      throw MdpFileError(
          fmt::format("{}: lists {} {} files, the folder has {} actions", meta_path.string(), names->size(), kind, A));
    }
  }
  for (const auto& [name, want] : meta->bytes) {
    if (!joint && name.rfind("P_", 0) == 0)
      continue;  // the factored form does not read them (deleting them saves disk)
    const fs::path f = dir / name;
    if (!fs::exists(f)) throw MdpFileError(fmt::format("{}: missing ({} lists it)", f.string(), meta_path.string()));
    const auto got = fs::file_size(f);
    if (got != want) {
      throw MdpFileError(
          fmt::format("{}: {} bytes, but {} says {}: the folder's files do not belong to one model (rewritten "
                      "since?); write the model into a fresh folder",
                      f.string(), got, meta_path.string(), want));
    }
  }
}

Eigen::MatrixXd ReadRewards(const fs::path& path, int S, int A) {
  Lines lines(path);
  if (lines.Banner().rfind("%%MatrixMarket matrix array real general", 0) != 0) {
    lines.Fail("expected the banner '%%MatrixMarket matrix array real general'");
  }
  std::string_view line;
  long size[2];
  if (!lines.Next(line) || !Parse(line, size, 2)) lines.Fail("expected 'rows cols'");
  if (size[0] != S || size[1] != A)
    lines.Fail(fmt::format("expected R of {} x {} (S x A), got {} x {}", S, A, size[0], size[1]));
  const double values = static_cast<double>(S) * A;
  if (values > static_cast<double>(lines.Remaining() / kMinValueBytes + 1)) {
    lines.Fail(
        fmt::format("S x A = {} values, but the {} bytes after the header hold at most {} (is the file cut short?)",
                    values, lines.Remaining(), lines.Remaining() / kMinValueBytes + 1));
  }
  Eigen::MatrixXd R(S, A);
  for (long k = 0; k < static_cast<long>(S) * A; ++k) {  // column-major, as the format says
    double v = 0;
    if (!lines.Next(line) || !Parse(line, &v, 1)) lines.Fail("expected one number per line");
    if (!std::isfinite(v)) lines.Fail(fmt::format("expected a finite reward, got {}", line));
    R(k % S, k / S) = v;
  }
  if (lines.Next(line)) lines.Fail(fmt::format("more values than S x A = {}", values));
  return R;
}

std::vector<unsigned char> ReadTerminal(const fs::path& path, int S) {
  Lines lines(path);
  std::vector<unsigned char> t;
  std::string_view line;
  while (lines.Next(line)) {
    if (line != "0" && line != "1") lines.Fail("expected 0 or 1");
    if (static_cast<int>(t.size()) == S) lines.Fail(fmt::format("more than S = {} lines", S));
    t.push_back(line == "1" ? 1 : 0);
  }
  if (static_cast<int>(t.size()) != S)
    throw MdpFileError(fmt::format("{}: expected {} lines (S), got {}", path.string(), S, t.size()));
  return t;
}

// S = nb * no states must be addressable by the solvers' 32-bit indices.
int StatesOf(long nb, long no, const fs::path& dir) {
  if (static_cast<double>(nb) * static_cast<double>(no) > kMaxMdpDimension) {
    throw MdpFileError(fmt::format("{}: Pb of {} x {} and Po of {} x {} give {} states; the solvers address at most {}",
                                   dir.string(), nb, nb, no, no, static_cast<long long>(nb) * no, kMaxMdpDimension));
  }
  return static_cast<int>(nb * no);
}

std::uint64_t PhysicalMemory() {
  return static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) * static_cast<std::uint64_t>(sysconf(_SC_PAGE_SIZE));
}

void WriteCoordinate(const fs::path& path, const solver::Factor& f, const std::string& comment) {
  std::ofstream out(path);
  out << "%%MatrixMarket matrix coordinate real general\n% " << comment << "\n"
      << f.rows() << " " << f.cols() << " " << f.nonZeros() << "\n";
  for (int r = 0; r < f.outerSize(); ++r) {
    for (solver::Factor::InnerIterator it(f, r); it; ++it)
      out << fmt::format("{} {} {:.17g}\n", r + 1, it.col() + 1, it.value());
  }
  out.flush();
  if (!out) throw MdpFileError(path.string() + ": write failed");
}

}  // namespace

solver::FactoredMdp ReadFactoredMdp(const std::string& folder) {
  const fs::path dir(folder);
  const int A = CountActions(dir);
  CheckBelongTogether(dir, A, /*joint=*/false);
  solver::FactoredMdp m;
  for (int a = 0; a < A; ++a) {
    const fs::path pb = dir / fmt::format("Pb_{}.mtx", a), po = dir / fmt::format("Po_{}.mtx", a);
    const Coordinate b = ReadCoordinate(pb), o = ReadCoordinate(po);
    if (a == 0) StatesOf(b.rows, o.rows, dir);  // before a row is checked: the sizes may be absurd
    CheckStochastic(b, nullptr);
    CheckStochastic(o, nullptr);
    m.Pb.push_back(ToFactor(b, pb));
    m.Po.push_back(ToFactor(o, po));
  }
  const int S = StatesOf(m.Pb[0].rows(), m.Po[0].rows(), dir);
  m.nb = static_cast<int>(m.Pb[0].rows());
  m.no = static_cast<int>(m.Po[0].rows());
  m.R = ReadRewards(dir / "R.mtx", S, A);
  m.terminal = ReadTerminal(dir / "terminal.txt", S);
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
  CheckBelongTogether(dir, A, /*joint=*/fs::exists(dir / "P_0.mtx"));
  solver::SparseMdp m;
  if (fs::exists(dir / "P_0.mtx")) {
    std::vector<Coordinate> joint;
    for (int a = 0; a < A; ++a) joint.push_back(ReadCoordinate(dir / fmt::format("P_{}.mtx", a)));
    const int S = joint[0].rows;
    m.terminal = ReadTerminal(dir / "terminal.txt", S);
    for (const Coordinate& c : joint) {
      if (c.rows != S || c.cols != S)
        throw MdpFileError(fmt::format("{}: expected {} x {} like P_0.mtx, got {} x {}", c.path, S, S, c.rows, c.cols));
      CheckStochastic(c, &m.terminal);
      m.P.push_back(ToRows(c, c.path));
    }
    m.R = ReadRewards(dir / "R.mtx", S, A);
  } else {  // written without --joint: the joint matrices are the Kronecker products of the factors
    const solver::FactoredMdp f = ReadFactoredMdp(folder);
    double entries = 0, most = 0;  // in all, and in one action's matrix (each is indexed by 32 bits)
    for (int a = 0; a < f.Actions(); ++a) {
      const double n = static_cast<double>(f.Pb[a].nonZeros()) * static_cast<double>(f.Po[a].nonZeros());
      entries += n;
      most = std::max(most, n);
    }
    if (entries * 12.0 > 0.8 * static_cast<double>(PhysicalMemory()) || most > kMaxMdpDimension) {
      throw MdpFileError(
          fmt::format("{}: the explicit form of these factors holds {:.3g} entries ({:.3g} GiB), more than this "
                      "machine's memory or 32-bit indices allow; use --form factored",
                      folder, entries, entries * 12.0 / (1u << 30)));
    }
    m = solver::ToExplicit(f);
  }
  try {
    m.Validate();
  } catch (const std::invalid_argument& e) {
    throw MdpFileError(folder + ": " + e.what());
  }
  return m;
}

namespace {

// The folder as a plain absolute path without "." or ".." parts or a trailing separator.
fs::path Normal(const std::string& folder) {
  fs::path p = fs::weakly_canonical(fs::absolute(folder));
  if (p.filename().empty()) p = p.parent_path();
  return p;
}

// Only the files an MDP folder holds (gen_mdp.py also writes R.npy and terminal.npy).
bool IsMdpFile(const std::string& name) {
  auto numbered = [&](const char* prefix) {
    const std::string pre(prefix);
    if (name.rfind(pre, 0) != 0 || name.size() <= pre.size() + 4 || name.substr(name.size() - 4) != ".mtx")
      return false;
    const std::string digits = name.substr(pre.size(), name.size() - pre.size() - 4);
    return !digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos;
  };
  return numbered("Pb_") || numbered("Po_") || numbered("P_") || name == "R.mtx" || name == "R.npy" ||
         name == "terminal.txt" || name == "terminal.npy" || name == "meta.json";
}

}  // namespace

void CheckMdpOutput(const std::string& folder) {
  const fs::path dir = Normal(folder);
  std::error_code ec;
  const fs::path cwd = fs::current_path(ec);
  if (dir == dir.root_path() || (!ec && (cwd == dir || fs::relative(cwd, dir, ec).string().rfind("..", 0) != 0))) {
    throw MdpFileError(folder +
                       ": the root, the current folder or one of its parents; give a folder of its own for the model");
  }
  if (!fs::exists(dir, ec)) return;
  if (!fs::is_directory(dir)) throw MdpFileError(folder + ": exists and is not a folder");
  if (fs::is_empty(dir)) return;
  // An MDP folder to be replaced whole: a meta.json gen_mdp.py or mmrl wrote, and nothing else
  // than the files such a folder holds (a project that happens to have a meta.json is not one).
  std::string generator;
  try {
    const auto meta = ReadMdpManifest((dir / "meta.json").string());
    generator = meta ? meta->generator : "";
  } catch (const ConfigError&) {
  }
  if (generator != "gen_mdp.py" && generator != "mmrl export-mdp") {
    throw MdpFileError(folder +
                       ": a folder that holds other files and no meta.json of gen_mdp.py or mmrl export-mdp, so not an "
                       "MDP folder; refusing to write into it (give a new folder)");
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || !IsMdpFile(e.path().filename().string())) {
      throw MdpFileError(
          fmt::format("{}: an MDP folder, but it also holds {}, which an MDP folder does not; refusing to replace "
                      "it (give a new folder)",
                      folder, e.path().filename().string()));
    }
  }
}

void WriteMdp(const solver::FactoredMdp& m, const std::string& folder, bool with_joint) {
  m.Validate();
  if (m.nc > 1) {
    throw std::invalid_argument(
        "WriteMdp: the benchmark MDP format (gen_mdp.py) has two factors; this model has a context "
        "factor of " +
        std::to_string(m.nc) + " values");
  }
  CheckMdpOutput(folder);
  // Written whole into a sibling of this process's own, then renamed into place: a reader never
  // sees files of two models, and a crash leaves the old model or the new one.
  const fs::path dir = Normal(folder);
  const std::string stem = "." + dir.filename().string() + ".mmrl-" + std::to_string(getpid());
  const fs::path tmp = dir.parent_path() / (stem + "-writing"), old = dir.parent_path() / (stem + "-old");
  if (fs::exists(tmp) || fs::exists(old))
    throw MdpFileError(tmp.string() + ": exists; remove it, or give another folder");
  fs::create_directories(tmp);
  std::vector<std::string> pb, po, joint;
  for (int a = 0; a < m.Actions(); ++a) {
    pb.push_back(fmt::format("Pb_{}.mtx", a));
    po.push_back(fmt::format("Po_{}.mtx", a));
    WriteCoordinate(tmp / pb.back(), m.Pb[a], fmt::format("Pb action {}, written by mmrl", a));
    WriteCoordinate(tmp / po.back(), m.Po[a], fmt::format("Po action {}, written by mmrl", a));
  }
  if (with_joint) {
    for (int a = 0; a < m.Actions(); ++a) {
      joint.push_back(fmt::format("P_{}.mtx", a));
      std::ofstream out(tmp / joint.back());
      out << "%%MatrixMarket matrix coordinate real general\n% P action " << a << " = kron(Pb, Po), written by mmrl\n"
          << m.States() << " " << m.States() << " " << m.Pb[a].nonZeros() * m.Po[a].nonZeros() << "\n";
      std::vector<std::pair<int, double>> row;
      for (int s = 0; s < m.States(); ++s) {
        row.clear();
        solver::KroneckerRow(m, a, s, row);
        for (const auto& [c, p] : row) out << fmt::format("{} {} {:.17g}\n", s + 1, c + 1, p);
      }
      out.flush();
      if (!out) throw MdpFileError((tmp / joint.back()).string() + ": write failed");
    }
  }
  {
    std::ofstream r(tmp / "R.mtx");
    r << "%%MatrixMarket matrix array real general\n% expected reward R[s,a], S x A, column-major\n"
      << m.States() << " " << m.Actions() << "\n";
    for (int a = 0; a < m.Actions(); ++a) {
      for (int s = 0; s < m.States(); ++s) r << fmt::format("{:.17g}\n", m.R(s, a));
    }
    std::ofstream t(tmp / "terminal.txt");
    for (unsigned char v : m.terminal) t << (v ? "1\n" : "0\n");
    r.flush();
    t.flush();
    if (!r || !t) throw MdpFileError(folder + ": write failed");
  }
  auto list = [](const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "\"" : ", \"") + n + "\"";
    return "[" + out + "]";
  };
  std::string sizes;
  for (const auto& names : {pb, po, joint, std::vector<std::string>{"R.mtx", "terminal.txt"}}) {
    for (const auto& n : names)
      sizes += fmt::format("{}\n  \"{}\": {}", sizes.empty() ? "" : ",", n, fs::file_size(tmp / n));
  }
  std::ofstream meta(tmp / "meta.json");
  meta << fmt::format(
      "{{\n \"generator\": \"mmrl export-mdp\",\n \"nb\": {},\n \"no\": {},\n \"S\": {},\n \"A\": {},\n"
      " \"state_index\": \"s = b*no + o (0-based); .mtx files are 1-based\",\n"
      " \"terminal_semantics\": \"V(s)=0 for terminal s; equivalently absorbing self-loop with reward 0\",\n"
      " \"files\": {{\"Pb\": {}, \"Po\": {}, \"P\": {}}},\n \"mtx_bytes\": {{{}\n }}\n}}\n",
      m.nb, m.no, m.States(), m.Actions(), list(pb), list(po), list(joint), sizes);
  meta.flush();
  if (!meta) throw MdpFileError(folder + ": write failed");
  meta.close();
  const bool replace = fs::exists(dir);  // an older model (CheckMdpOutput allowed only that)
  if (replace) fs::rename(dir, old);
  fs::rename(tmp, dir);
  if (replace) fs::remove_all(old);
}

}  // namespace mmrl::bench
