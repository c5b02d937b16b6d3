#pragma once
// Subcommands of the `v2vlp` executable register themselves here at static-initialisation
// time, so that each command lives in its own file and main() knows none of them by name.

#include <string>
#include <vector>

namespace v2vlp::app {

struct Command {
  const char* name;
  const char* summary;
  int (*run)(int argc, char** argv);  // argv[0] is the subcommand name
};

std::vector<Command>& command_registry();

struct CommandRegistrar {
  explicit CommandRegistrar(Command c) { command_registry().push_back(c); }
};

}  // namespace v2vlp::app

#define V2VLP_COMMAND(name, summary, fn) \
  static const ::v2vlp::app::CommandRegistrar v2vlp_command_registrar_##fn({name, summary, fn})
