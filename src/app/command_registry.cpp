#include "command_registry.hpp"

#include <utility>

namespace fire_livwo::app {

std::vector<CommandSpec>& commands() {
  static std::vector<CommandSpec> registry;  // function-local: safe across translation units
  return registry;
}

CommandRegistrar::CommandRegistrar(std::string name, std::string help,
                                   std::function<void(CLI::App&)> add) {
  commands().push_back(CommandSpec{std::move(name), std::move(help), std::move(add)});
}

}  // namespace fire_livwo::app
