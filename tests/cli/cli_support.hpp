#pragma once
// Runs the built `v2vlp` executable as a child process (posix_spawn) with files for stdin,
// stdout and stderr, so that CLI tests see exactly what a user sees: output, messages and
// the exit status.

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "v2vlp/io/csv.hpp"

extern char** environ;

namespace v2vlp::cli_test {

// The executable under test: set by CMake ($<TARGET_FILE:v2vlp>), overridable by V2VLP_CLI.
inline std::string cli_path() {
  if (const char* p = std::getenv("V2VLP_CLI")) return p;
  return V2VLP_CLI_PATH;
}

struct RunResult {
  int exit_status = -1;  // the process's exit status, or -1 when it did not exit normally
  std::string out, err;
  // stderr split into lines (without the newline)
  std::vector<std::string> err_lines() const {
    std::vector<std::string> lines;
    std::istringstream in(err);
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    return lines;
  }
};

// A scratch directory, removed with its files at the end of the scope.
class TempDir {
 public:
  TempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "v2vlp-cli-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    path_ = tmpl;
  }
  ~TempDir() {
    for (const auto& f : files_) ::unlink(f.c_str());
    ::rmdir(path_.c_str());
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  // Writes `text` to a file of this directory and returns its path.
  std::string write(const std::string& name, const std::string& text) {
    const std::string p = file(name);
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  // A path in this directory (removed at the end of the scope).
  std::string file(const std::string& name) {
    files_.push_back(path_ + "/" + name);
    return files_.back();
  }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  std::vector<std::string> files_;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Runs `v2vlp args...` with `stdin_text` on stdin (empty stdin when nullopt).
inline RunResult run_cli(const std::vector<std::string>& args, const std::optional<std::string>& stdin_text = std::nullopt) {
  TempDir dir;
  const std::string in_path = dir.write("stdin", stdin_text.value_or(""));
  const std::string out_path = dir.file("stdout"), err_path = dir.file("stderr");

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 0, in_path.c_str(), O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_addopen(&actions, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);

  const std::string exe = cli_path();
  std::vector<std::string> storage{exe};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + exe);
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) throw std::runtime_error("waitpid failed");

  RunResult r;
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out_path);
  r.err = slurp(err_path);
  return r;
}

// A CSV text parsed with the project's own reader: header and rows of fields.
struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;

  std::size_t col(const std::string& name) const {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    throw std::out_of_range("no column " + name);
  }
  const std::string& at(std::size_t row, const std::string& name) const { return rows.at(row).at(col(name)); }
  double number(std::size_t row, const std::string& name) const {
    const auto v = io::parse_double(at(row, name));
    if (!v) throw std::runtime_error("not a number in column " + name + ": '" + at(row, name) + "'");
    return *v;
  }
};

inline Table parse_table(const std::string& text) {
  std::istringstream in(text);
  io::CsvReader reader(in, "output");
  Table t;
  t.header = reader.header();
  for (io::CsvRow row; reader.next(row);) t.rows.push_back(row.fields);
  return t;
}

// Joins fields into one CSV line (fields here never need quoting).
inline std::string csv_line(const std::vector<std::string>& fields) {
  std::string s;
  for (std::size_t i = 0; i < fields.size(); ++i) s += (i ? "," : "") + fields[i];
  return s + "\n";
}

}  // namespace v2vlp::cli_test
