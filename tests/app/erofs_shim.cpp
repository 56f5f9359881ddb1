// A fault for the read-only test (read_only_store_test.sh), loaded with LD_PRELOAD: after the first
// MMRL_TEST_EROFS_AFTER writes to files whose path contains MMRL_TEST_EROFS_MATCH, every further
// one fails as the kernel fails it on a file system remounted read-only (EROFS), and statvfs of
// such a path says ST_RDONLY from then on. Deterministic: the same N fails the same write of the
// same sweep. MMRL_TEST_EROFS_AFTER=count fails nothing and prints "erofs_shim: N writes" at exit.
// A tmpfs cannot be remounted read-only while the store is open for writing (EBUSY), so the fault
// is injected at the system-call boundary SQLite calls, and SQLite's own error path runs unchanged.
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/statvfs.h>
#include <sys/types.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace {

std::atomic<long> writes{0};

const char* Match() {
  static const char* match = std::getenv("MMRL_TEST_EROFS_MATCH");
  return match != nullptr && *match != '\0' ? match : nullptr;
}

bool Counting() {
  static const bool counting = [] {
    const char* v = std::getenv("MMRL_TEST_EROFS_AFTER");
    return v != nullptr && std::strcmp(v, "count") == 0;
  }();
  return counting;
}

long After() {
  static const long after = [] {
    const char* v = std::getenv("MMRL_TEST_EROFS_AFTER");
    return v == nullptr ? -1 : Counting() ? std::numeric_limits<long>::max() : std::atol(v);
  }();
  return after;
}

struct CountAtExit {
  ~CountAtExit() {
    if (Counting()) std::fprintf(stderr, "erofs_shim: %ld writes\n", writes.load());
  }
} count_at_exit;

bool Tripped() { return After() >= 0 && writes.load() > After(); }

bool Refused(int fd) {
  const char* match = Match();
  if (match == nullptr || After() < 0) return false;
  char link[64], path[4096];
  std::snprintf(link, sizeof link, "/proc/self/fd/%d", fd);
  const ssize_t n = readlink(link, path, sizeof path - 1);
  if (n <= 0) return false;
  path[n] = '\0';
  if (std::strstr(path, match) == nullptr) return false;
  return writes.fetch_add(1) >= After();
}

template <typename F>
F Next(const char* name) {
  return reinterpret_cast<F>(dlsym(RTLD_NEXT, name));
}

}  // namespace

extern "C" {

ssize_t write(int fd, const void* buf, size_t count) {
  static auto next = Next<ssize_t (*)(int, const void*, size_t)>("write");
  if (Refused(fd)) {
    errno = EROFS;
    return -1;
  }
  return next(fd, buf, count);
}

ssize_t pwrite(int fd, const void* buf, size_t count, off_t offset) {
  static auto next = Next<ssize_t (*)(int, const void*, size_t, off_t)>("pwrite");
  if (Refused(fd)) {
    errno = EROFS;
    return -1;
  }
  return next(fd, buf, count, offset);
}

ssize_t pwrite64(int fd, const void* buf, size_t count, off64_t offset) {
  static auto next = Next<ssize_t (*)(int, const void*, size_t, off64_t)>("pwrite64");
  if (Refused(fd)) {
    errno = EROFS;
    return -1;
  }
  return next(fd, buf, count, offset);
}

int statvfs(const char* path, struct statvfs* buf) {
  static auto next = Next<int (*)(const char*, struct statvfs*)>("statvfs");
  const int rc = next(path, buf);
  if (rc == 0 && Match() && Tripped() && std::strstr(path, Match()) != nullptr) buf->f_flag |= ST_RDONLY;
  return rc;
}

int ftruncate(int fd, off_t length) {
  static auto next = Next<int (*)(int, off_t)>("ftruncate");
  if (Refused(fd)) {
    errno = EROFS;
    return -1;
  }
  return next(fd, length);
}

int ftruncate64(int fd, off64_t length) {
  static auto next = Next<int (*)(int, off64_t)>("ftruncate64");
  if (Refused(fd)) {
    errno = EROFS;
    return -1;
  }
  return next(fd, length);
}

}  // extern "C"
