#pragma once
//! @file scenario_inputs.hpp
//! The files a scenario reads besides itself (its meshes), listed WITHOUT building the problem:
//! the output plan of every mode (output_plan.hpp) checks each output against every input of the
//! invocation, including the scenarios a batch shard never plans, before anything is written.
//!
//! `scenario_mesh_inputs(text, directory)` walks the YAML with yaml-cpp's event parser (no node
//! tree: memory is the parser's, not the document's) and returns every `obstacles[i].mesh.file`
//! scalar (anchors and aliases followed), resolved against `directory` as the reader resolves
//! it, with its identity (stat, following symbolic links; empty when the file is not there).
//! Text that is not YAML gives what was found before the error: such a scenario is invalid, and
//! the reader reports it when (if) it is planned.

#include <cstddef>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/parser.h>

#include "sbmpo/io/file_read.hpp"
#include "sbmpo/io/loaded_scenario.hpp"

namespace sbmpo::io {

namespace detail::inputs {

//! Follows the path of the current event; records the value of every obstacles[i].mesh.file.
class MeshFileFinder : public YAML::EventHandler {
 public:
  std::vector<std::pair<std::string, std::string>> found;  //!< (key path, file as written)

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { value(""); }
  void OnAlias(const YAML::Mark&, YAML::anchor_t a) override {
    const auto it = scalars_.find(a);
    value(it == scalars_.end() ? std::string() : it->second);
  }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t a, const std::string& v) override {
    if (a != YAML::NullAnchor) scalars_[a] = v;
    value(v);
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Level {
    bool map = false;
    std::string label;       //!< the key (or index) this container sits under in its parent
    bool expect_key = true;  //!< map: the next event is a key
    std::string key;         //!< map: the key whose value comes next
    std::size_t index = 0;   //!< sequence: the next item's index
  };
  //! The label the next value gets at the current level.
  std::string next_label() const {
    if (stack_.empty()) return {};
    const Level& t = stack_.back();
    return t.map ? t.key : std::to_string(t.index);
  }
  void value(const std::string& v) {
    if (stack_.empty()) return;
    Level& t = stack_.back();
    if (t.map && t.expect_key) {
      t.key = v;
      t.expect_key = false;
      return;
    }
    // [top map] [obstacles: sequence] [item map] [mesh: map] file: value
    if (stack_.size() == 4 && stack_[0].map && !stack_[1].map && stack_[1].label == "obstacles" &&
        stack_[2].map && stack_[3].map && stack_[3].label == "mesh" && t.key == "file")
      found.emplace_back("obstacles[" + stack_[2].label + "].mesh.file", v);
    advance();
  }
  void open(bool map) {
    if (!stack_.empty() && stack_.back().map && stack_.back().expect_key) {
      // A container used as a key: not a scenario; skip it as the key.
      stack_.back().expect_key = false;
      stack_.back().key.clear();
    }
    stack_.push_back(Level{map, next_label(), true, {}, 0});
  }
  void close() {
    if (stack_.empty()) return;
    stack_.pop_back();
    advance();
  }
  //! A value is complete at the current level: a map expects a key again, a sequence moves on.
  void advance() {
    if (stack_.empty()) return;
    Level& t = stack_.back();
    if (t.map) t.expect_key = true;
    else ++t.index;
  }
  std::vector<Level> stack_;
  std::map<YAML::anchor_t, std::string> scalars_;
};

}  // namespace detail::inputs

//! The meshes `text` (a scenario) names, resolved against `directory` (see the file comment).
inline std::vector<MeshInput> scenario_mesh_inputs(const std::string& text, const std::string& directory) {
  std::vector<MeshInput> out;
  detail::inputs::MeshFileFinder finder;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    parser.HandleNextDocument(finder);
  } catch (const YAML::Exception&) {
    // Not YAML: what was found so far is all there is (the reader reports the error).
  }
  for (const auto& [key, file] : finder.found) {
    if (file.empty()) continue;
    MeshInput m;
    m.key_path = key;
    m.path = file[0] == '/' || directory.empty() ? file : directory + "/" + file;
    struct stat st {};
    if (::stat(m.path.c_str(), &st) == 0) m.id = FileId::of(st);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace sbmpo::io
