#pragma once
/// @file Self-registering subcommands of the `fire_livwo` program.
///
/// A subcommand is a file cmd_<name>.cpp holding
///   static const fire_livwo::app::CommandRegistrar kRegistrar{"name", "one-line help", &add};
/// where `add(CLI::App& sub)` declares its options and sets `sub.callback(...)`. A callback
/// reports failure by throwing (std::exception): main() prints "fire_livwo <name>: error: <what>"
/// and exits with status 1; CommandError carries another status.

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace fire_livwo::app {

/// A failure with its exit status (2: bad usage/input, 1: the job failed).
class CommandError : public std::runtime_error {
 public:
  CommandError(const std::string& what, int exit_code = 1)
      : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// One registered subcommand.
struct CommandSpec {
  std::string name;                    ///< subcommand name (`fire_livwo <name>`)
  std::string help;                    ///< one-line description for --help
  std::function<void(CLI::App&)> add;  ///< declares options and the callback on the subcommand
};

/// All registered subcommands, sorted by name.
std::vector<CommandSpec>& commands();

/// Registers a subcommand at static-initialisation time.
struct CommandRegistrar {
  CommandRegistrar(std::string name, std::string help, std::function<void(CLI::App&)> add);
};

}  // namespace fire_livwo::app
