// Fuzz target: the results store reader, on mutated copies of a small valid store (the seed
// corpus; scripts/fuzz.sh makes it with `mmrl run`). The input is the whole store file. Beyond
// "no crash": every refusal is a StoreError, and reading never changes the file (a refused file
// is left untouched; a store that opens is read, not written).
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "bench/store/result_store.h"

namespace {

std::string Bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fs = std::filesystem;
  static const std::string path =
      (fs::temp_directory_path() / ("mmrl_fuzz_store_" + std::to_string(getpid()) + ".db")).string();
  for (const char* suffix : {"", "-wal", "-shm"}) fs::remove(path + suffix);
  const std::string input(reinterpret_cast<const char*>(data), size);
  {
    std::ofstream out(path, std::ios::binary);
    out << input;
  }
  try {
    for (const std::string& name : mmrl::bench::ResultStore::RunNames(path)) {
      const mmrl::bench::ResultStore store = mmrl::bench::ResultStore::OpenExisting(path, name);
      for (const auto& p : store.Points()) (void)store.ReadPoint(p.index);
      (void)store.ReadUnits();
      (void)store.ReadRunInfo();
    }
  } catch (const mmrl::bench::StoreError&) {
  }
  if (Bytes(path) != input) {
    std::fprintf(stderr, "reading the store changed its file\n");
    std::abort();
  }
  return 0;
}
