#include "options.hpp"

#include <iostream>

namespace v2vlp::app {

namespace po = boost::program_options;

std::optional<int> parse_options(int argc, char** argv, const po::options_description& opts, po::variables_map& vm,
                                 const char* help, const po::positional_options_description* positional,
                                 const po::options_description* shown) {
  const char* name = argc > 0 ? argv[0] : "?";
  try {
    auto parser = po::command_line_parser(argc, argv).options(opts);
    if (positional) parser.positional(*positional);
    po::store(parser.run(), vm);
    // --help before notify(), so that it works without the required options.
    if (vm.count("help")) {
      if (help) std::cout << help << "\n";
      std::cout << (shown ? *shown : opts) << "\n";
      return 0;
    }
    po::notify(vm);
  } catch (const po::error& e) {
    std::cerr << "v2vlp " << name << ": " << e.what() << " (see v2vlp " << name << " --help)\n";
    return 2;
  }
  return std::nullopt;
}

bool open_input(const std::string& path, const char* command, InputSource& input) {
  if (path == "-") {
    input.stream = &std::cin;
    input.source = "<stdin>";
    return true;
  }
  input.file.open(path);
  if (!input.file) {
    std::cerr << "v2vlp " << command << ": cannot open '" << path << "'\n";
    return false;
  }
  input.stream = &input.file;
  input.source = path;
  return true;
}

}  // namespace v2vlp::app
