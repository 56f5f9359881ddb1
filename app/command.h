// The shape of every `mmrl` subcommand: a request (plain data), a function that declares the
// subcommand and its options on the CLI11 app, and a function that runs it. Each command lives in
// its own file; app/commands.cpp lists them, one row each, and main parses and dispatches.
// Adding a command is its file, its line in app/CMakeLists.txt and its row (docs/extending.md).
#pragma once

#include <memory>
#include <vector>

namespace CLI {
class App;
}

namespace mmrl::app {

class Cluster;

/// The help of --force, on each command that writes a folder.
inline constexpr const char* kForceHelp =
    "write into an existing folder that is not an mmrl output folder (one without .mmrl-output)";

/// One subcommand of mmrl.
class Command {
 public:
  virtual ~Command() = default;
  /// Declares the subcommand and its options on `app`, parsing into this command's request.
  virtual CLI::App* Add(CLI::App& app) = 0;
  /// Runs it once parsed. `cluster`: the MPI job when it has more than one rank, else null.
  /// Returns the exit code.
  virtual int Run(Cluster* cluster) = 0;
  /// Whether every MPI rank runs it (a sweep, a run shared by the ranks); others run on rank 0 alone.
  virtual bool OnEveryRank() const = 0;
};

/// A command made of its request and its two functions.
template <class Request>
class CommandOf final : public Command {
 public:
  using AddFn = CLI::App* (*)(CLI::App&, Request&);
  using RunFn = int (*)(const Request&, Cluster*);
  CommandOf(AddFn add, RunFn run, bool every_rank = false) : add_(add), run_(run), every_rank_(every_rank) {}
  CLI::App* Add(CLI::App& app) override { return add_(app, request_); }
  int Run(Cluster* cluster) override { return run_(request_, cluster); }
  bool OnEveryRank() const override { return every_rank_; }

 private:
  Request request_;
  AddFn add_;
  RunFn run_;
  bool every_rank_;
};

/// Every command, in the order `mmrl --help` lists them.
std::vector<std::unique_ptr<Command>> Commands();

}  // namespace mmrl::app
