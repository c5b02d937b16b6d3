#pragma once
// The command-line handling every subcommand shares.

#include <boost/program_options.hpp>
#include <fstream>
#include <istream>
#include <optional>
#include <string>

namespace v2vlp::app {

// Parses a subcommand's arguments (argv[0] is its name). --help prints `help` (when given) and
// the options (`shown` when given, to keep hidden options out; else `opts`): exit status 0. An
// unknown, malformed or missing required option prints
// "v2vlp NAME: <what> (see v2vlp NAME --help)": exit status 2. nullopt: carry on with `vm`.
std::optional<int> parse_options(int argc, char** argv, const boost::program_options::options_description& opts,
                                 boost::program_options::variables_map& vm, const char* help = nullptr,
                                 const boost::program_options::positional_options_description* positional = nullptr,
                                 const boost::program_options::options_description* shown = nullptr);

// An input named on the command line: "-" is standard input, anything else a file. `source` is
// the name that error messages give (the path, or "<stdin>").
struct InputSource {
  std::ifstream file;
  std::istream* stream = nullptr;
  std::string source;
};

// Opens `path` into `input`. false (after "v2vlp NAME: cannot open 'path'" on stderr) when the
// file cannot be opened.
bool open_input(const std::string& path, const char* command, InputSource& input);

}  // namespace v2vlp::app
