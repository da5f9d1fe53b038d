#pragma once
//! @file text.hpp
//! Text that came from a user (scenario names, file names, YAML keys and values) on its way to a
//! terminal, a CSV cell or a JSON string. Nothing here allocates more than its output.
//!
//! - `terminal_safe`: bytes a terminal would act on (C0 controls including ESC, DEL, the C1
//!   controls U+0080..U+009F, and bytes that are not valid UTF-8) are written as `\xNN`
//!   (`\u00NN` for C1), and a backslash as `\\`, so an escape sequence in a scenario name can
//!   neither move the cursor nor retitle the window; printable UTF-8 passes unchanged.
//! - `valid_utf8`: invalid UTF-8 replaced by U+FFFD (for JSON, which must be UTF-8).
//! - `edit_distance`: Levenshtein distance, for did-you-mean suggestions.

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

namespace sbmpo::io {

namespace detail::text {

//! Length of the valid UTF-8 sequence starting at s[i] (1..4), or 0 when it is invalid
//! (overlong forms, surrogates and code points above U+10FFFF are invalid).
inline std::size_t utf8_sequence(std::string_view s, std::size_t i, unsigned* code_point) noexcept {
  const auto b = [&](std::size_t k) { return static_cast<unsigned char>(s[k]); };
  const unsigned c0 = b(i);
  if (c0 < 0x80) {
    *code_point = c0;
    return 1;
  }
  std::size_t n = 0;
  unsigned cp = 0, min = 0;
  if ((c0 & 0xE0) == 0xC0) n = 2, cp = c0 & 0x1F, min = 0x80;
  else if ((c0 & 0xF0) == 0xE0) n = 3, cp = c0 & 0x0F, min = 0x800;
  else if ((c0 & 0xF8) == 0xF0) n = 4, cp = c0 & 0x07, min = 0x10000;
  else return 0;
  if (i + n > s.size()) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    if ((b(i + k) & 0xC0) != 0x80) return 0;
    cp = (cp << 6) | (b(i + k) & 0x3F);
  }
  if (cp < min || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return 0;
  *code_point = cp;
  return n;
}

inline void append_hex(std::string& out, const char* prefix, unsigned v, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%s%0*X", prefix, digits, v);
  out += buf;
}

}  // namespace detail::text

//! `s` with every byte a terminal could act on escaped (see the file comment).
inline std::string terminal_safe(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    unsigned cp = 0;
    const std::size_t n = detail::text::utf8_sequence(s, i, &cp);
    if (n == 0) {
      detail::text::append_hex(out, "\\x", static_cast<unsigned char>(s[i]), 2);
      ++i;
      continue;
    }
    if (cp < 0x20 || cp == 0x7F) {
      detail::text::append_hex(out, "\\x", cp, 2);
    } else if (cp >= 0x80 && cp <= 0x9F) {
      detail::text::append_hex(out, "\\u", cp, 4);
    } else if (cp == '\\') {
      out += "\\\\";
    } else {
      out.append(s.data() + i, n);
    }
    i += n;
  }
  return out;
}

//! `s` with each invalid UTF-8 byte replaced by U+FFFD; valid text is returned unchanged.
inline std::string valid_utf8(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    unsigned cp = 0;
    const std::size_t n = detail::text::utf8_sequence(s, i, &cp);
    if (n == 0) {
      out += "\xEF\xBF\xBD";
      ++i;
    } else {
      out.append(s.data() + i, n);
      i += n;
    }
  }
  return out;
}

//! Levenshtein distance between `a` and `b` (bytes).
inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

//! The closest of `choices` to `word` when it is within 2 edits (or a third of its length).
template <class Choices>
std::string closest_match(std::string_view word, const Choices& choices) {
  std::string best;
  std::size_t best_d = static_cast<std::size_t>(-1);
  for (const auto& c : choices) {
    const std::size_t d = edit_distance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  return best_d <= std::max<std::size_t>(2, word.size() / 3) ? best : std::string();
}

}  // namespace sbmpo::io
