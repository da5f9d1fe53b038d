#pragma once
//! @file loaded_scenario.hpp
//! What the YAML reader (scenario_yaml.hpp) returns and throws: `LoadedScenario` (the
//! spacecraft::Problem of a file plus what the file says beyond it), `ScenarioError` (one line,
//! `FILE: KEY.PATH: MESSAGE`) and the reader's limits, `ReadOptions`. No yaml-cpp here.

#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sbmpo/io/closed_loop.hpp"
#include "sbmpo/io/file_read.hpp"
#include "sbmpo/spacecraft/problem.hpp"

namespace sbmpo::io {

//! A scenario that cannot be planned: file, key path and message, formatted on one line.
class ScenarioError : public std::runtime_error {
 public:
  ScenarioError(std::string file, std::string key_path, std::string message, int line = 0,
                int column = 0)
      : std::runtime_error(format(file, key_path, message, line, column)),
        file_(std::move(file)),
        key_path_(std::move(key_path)),
        message_(std::move(message)),
        line_(line),
        column_(column) {}
  const std::string& file() const noexcept { return file_; }
  const std::string& key_path() const noexcept { return key_path_; }
  const std::string& message() const noexcept { return message_; }
  int line() const noexcept { return line_; }      //!< 1-based; 0 when not a syntax error
  int column() const noexcept { return column_; }  //!< 1-based; 0 when not a syntax error

  static std::string format(const std::string& file, const std::string& key_path,
                            const std::string& message, int line = 0, int column = 0) {
    std::string s = file;
    if (line > 0) s += ":" + std::to_string(line) + ":" + std::to_string(column);
    s += ": ";
    if (!key_path.empty()) s += key_path + ": ";
    return s + message;
  }

 private:
  std::string file_, key_path_, message_;
  int line_, column_;
};

//! Limits and defaults of the reader.
struct ReadOptions {
  std::size_t max_scenario_bytes = std::size_t{16} << 20;  //!< 16 MiB
  std::size_t max_mesh_bytes = std::size_t{512} << 20;     //!< 512 MiB per mesh file
  //! `planner.time_budget_s` when the file does not set it (the library's default is 0, none;
  //! sbmpo-plan's is 60 s).
  double default_time_budget_s = 60.0;
  //! Read a long top-level obstacle list in chunks instead of one YAML tree (less memory, the
  //! same result: detail/obstacle_slices.hpp). false: always one tree.
  bool stream_obstacles = true;
};

//! A mesh file a scenario names, resolved against the scenario's folder.
struct MeshInput {
  std::string key_path;  //!< "obstacles[2].mesh.file"
  std::string path;      //!< the path opened
  FileId id;             //!< its identity (for the output-is-an-input check)
};

//! What a scenario file holds: the Problem, and what the file says beyond it.
struct LoadedScenario {
  spacecraft::Problem problem;
  std::optional<ClosedLoopSettings> closed_loop;  //!< present when the file has `closed_loop:`
  std::string file;       //!< as given ("-" for standard input)
  std::string directory;  //!< relative mesh paths are resolved against it
  FileId id;              //!< the scenario file's identity
  std::vector<MeshInput> meshes;
};

}  // namespace sbmpo::io
