#pragma once
//! @file detail/obstacle_slices.hpp
//! Memory per obstacle within a small multiple of the YAML (issue 18): yaml-cpp's node tree costs
//! about 1 KB per obstacle line (300 000 spheres, 16 MB of YAML: 1.5 GB), so a long top-level
//! `obstacles:` block sequence is not loaded as one tree. yaml-cpp's EVENT parser (no tree) finds
//! where each item starts; the document is then loaded with the items blanked out (spaces, the
//! line breaks kept, so every line and column stays where it was), and the items are loaded in
//! chunks of kChunkItems consecutive source lines (a chunk of a block sequence is itself a valid
//! YAML sequence), each chunk's tree freed before the next. The reader reads every item exactly
//! as it reads it in the whole tree (same function, same key paths, `obstacles[i]...`).
//!
//! Anything unusual gives `found = false` and the caller loads the whole document as before:
//! a flow sequence (`obstacles: [...]`), no top-level block sequence under `obstacles`, a syntax
//! error (the whole-document load reports it with its line and column), or a chunk that does not
//! load on its own (an alias to an anchor in another chunk). Only the memory differs.

#include <cstddef>
#include <sstream>
#include <string>
#include <vector>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>
#include <yaml-cpp/yaml.h>

namespace sbmpo::io::detail::obstacles {

inline constexpr std::size_t kStreamFromBytes = std::size_t{1} << 20;  //!< smaller files: one tree
inline constexpr std::size_t kChunkItems = 4096;                       //!< items per loaded chunk

struct Slices {
  bool found = false;
  std::string rest;                      //!< the document with the items blanked
  std::vector<std::size_t> item_starts;  //!< byte offset of each item's content
  std::size_t end = 0;                   //!< byte offset just past the last item
};

//! Records the byte offsets of the items of the top-level `obstacles` block sequence.
class ItemFinder : public YAML::EventHandler {
 public:
  std::vector<std::size_t> starts;
  std::size_t end = 0;       //!< where the next top-level key starts (0: the end of the text)
  bool block_sequence = false;
  bool flow = false;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { node(m, false); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { node(m, false); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string& v) override {
    if (depth_ == 1 && expect_key_) {  // a top-level key
      if (in_obstacles_done_pending_) {
        end = static_cast<std::size_t>(m.pos);
        in_obstacles_done_pending_ = false;
      }
      key_ = v;
      expect_key_ = false;
      return;
    }
    node(m, false);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value s) override {
    if (depth_ == 1 && !expect_key_ && key_ == "obstacles") {
      in_obstacles_ = true;
      block_sequence = true;
      flow = s == YAML::EmitterStyle::Flow;
    } else {
      node(m, true);
    }
    ++depth_;
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    node(m, true);
    ++depth_;
  }
  void OnMapEnd() override { close(); }

 private:
  //! A node starts at `m`; `container`: its end comes with a close().
  void node(const YAML::Mark& m, bool container) {
    if (depth_ == 2 && in_obstacles_) starts.push_back(static_cast<std::size_t>(m.pos));
    if (!container) value_done();
  }
  void close() {
    --depth_;
    if (depth_ == 1 && in_obstacles_) {
      in_obstacles_ = false;
      in_obstacles_done_pending_ = true;  // the end is where the next top-level key starts
    }
    value_done();
  }
  void value_done() {
    if (depth_ == 1) expect_key_ = true;
  }
  int depth_ = 0;  // 1: inside the top-level map
  bool expect_key_ = true;
  std::string key_;
  bool in_obstacles_ = false, in_obstacles_done_pending_ = false;
};

//! The slices of `text` (see the file comment); found == false to load it whole.
inline Slices slice(const std::string& text) {
  Slices out;
  if (text.size() < kStreamFromBytes) return out;
  ItemFinder f;
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    if (!parser.HandleNextDocument(f)) return out;
  } catch (const YAML::Exception&) {
    return out;
  }
  if (!f.block_sequence || f.flow || f.starts.empty()) return out;
  out.item_starts = std::move(f.starts);
  out.end = f.end > 0 ? f.end : text.size();
  // The items' region: from the line of the first item to the line break before `end`.
  std::size_t begin = text.rfind('\n', out.item_starts.front());
  begin = begin == std::string::npos ? 0 : begin + 1;
  std::size_t stop = text.rfind('\n', out.end == 0 ? 0 : out.end - 1);
  stop = (stop == std::string::npos || stop < begin) ? out.end : stop;
  out.end = stop;
  out.rest = text;
  for (std::size_t i = begin; i < stop; ++i)
    if (out.rest[i] != '\n') out.rest[i] = ' ';
  out.found = true;
  return out;
}

//! The source text of items [first, last) of `s` in `text`: whole lines, a valid YAML sequence.
inline std::string chunk_text(const std::string& text, const Slices& s, std::size_t first, std::size_t last) {
  std::size_t begin = text.rfind('\n', s.item_starts[first]);
  begin = begin == std::string::npos ? 0 : begin + 1;
  std::size_t stop = s.end;
  if (last < s.item_starts.size()) {
    stop = text.rfind('\n', s.item_starts[last]);
    stop = stop == std::string::npos ? 0 : stop;
  }
  return text.substr(begin, stop > begin ? stop - begin : 0);
}

//! Thrown by read_chunks() when a chunk does not load on its own: load the document whole.
struct Fallback {};

//! Load the items of `s` chunk by chunk and call `read(item_node, index)` for each, in order.
//! Throws Fallback when a chunk is not a sequence of the items it should hold.
template <class Read>
void read_chunks(const std::string& text, const Slices& s, Read&& read) {
  const std::size_t n = s.item_starts.size();
  for (std::size_t first = 0; first < n; first += kChunkItems) {
    const std::size_t last = first + kChunkItems < n ? first + kChunkItems : n;
    YAML::Node chunk;
    try {
      chunk = YAML::Load(chunk_text(text, s, first, last));
    } catch (const YAML::Exception&) {
      throw Fallback{};
    }
    if (!chunk.IsSequence() || chunk.size() != last - first) throw Fallback{};
    for (std::size_t i = first; i < last; ++i) read(chunk[i - first], i);
  }
}

}  // namespace sbmpo::io::detail::obstacles
