/// @file The `fire_livwo` program: dispatches to the registered subcommands (run, sim, eval,
/// register, ...; see command_registry.hpp).

#include <CLI/CLI.hpp>

#include <algorithm>
#include <exception>
#include <iostream>

#include <fire_livwo/version.hpp>

#include "command_registry.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "fire_livwo: robust LiDAR-inertial-visual-wheel-radar odometry for underground mines"};
  app.set_version_flag("--version", std::string(FIRE_LIVWO_VERSION_STRING));
  app.require_subcommand(1);
  auto& specs = fire_livwo::app::commands();
  std::sort(specs.begin(), specs.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  std::string active;
  for (const auto& spec : specs) {
    CLI::App* sub = app.add_subcommand(spec.name, spec.help);
    spec.add(*sub);
    sub->parse_complete_callback([&active, name = spec.name] { active = name; });
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const fire_livwo::app::CommandError& e) {
    std::cerr << "fire_livwo " << active << ": error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "fire_livwo " << active << ": error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
