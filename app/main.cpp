// v2vlp: one executable, one subcommand per task (`v2vlp <command> --help`).
#include <algorithm>
#include <cstring>
#include <exception>
#include <iostream>

#include "command.hpp"

namespace v2vlp::app {
std::vector<Command>& command_registry() {
  static std::vector<Command> registry;
  return registry;
}
}  // namespace v2vlp::app

namespace {
void print_usage(std::ostream& os) {
  auto commands = v2vlp::app::command_registry();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return std::strcmp(a.name, b.name) < 0; });
  os << "usage: v2vlp <command> [options]   (v2vlp <command> --help for its options)\n\ncommands:\n";
  for (const auto& c : commands) os << "  " << c.name << std::string(12 - std::min<std::size_t>(11, std::strlen(c.name)), ' ') << c.summary << "\n";
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    print_usage(argc < 2 ? std::cerr : std::cout);
    return argc < 2 ? 2 : 0;
  }
  for (const auto& c : v2vlp::app::command_registry()) {
    if (!std::strcmp(c.name, argv[1])) {
      try {
        return c.run(argc - 1, argv + 1);
      } catch (const std::exception& e) {
        std::cerr << "v2vlp " << c.name << ": error: " << e.what() << "\n";
        return 2;
      }
    }
  }
  std::cerr << "v2vlp: unknown command '" << argv[1] << "'\n\n";
  print_usage(std::cerr);
  return 2;
}
