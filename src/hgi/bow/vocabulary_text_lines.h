#pragma once
// Line and number scanning for the DBoW2 text format: a view over one line, parsed with
// std::from_chars (locale-free and several times faster than iostreams); internal to bow.

#include <charconv>
#include <cstddef>
#include <string>

namespace hgi::bow {

class TextCursor {
 public:
  TextCursor() = default;
  TextCursor(const char* first, const char* last) : p_(first), end_(last) {}

  /// Parses the next whitespace-separated number; false if absent or malformed.
  template <class T>
  bool parse(T* out) {
    skipSpace();
    if (p_ == end_) return false;
    const auto r = std::from_chars(p_, end_, *out);
    if (r.ec != std::errc() || (r.ptr != end_ && !IsSpace(*r.ptr))) return false;
    p_ = r.ptr;
    return true;
  }
  /// True when only whitespace is left.
  bool atEnd() {
    skipSpace();
    return p_ == end_;
  }
  /// Whitespace-separated tokens left on the line (does not move the cursor).
  std::size_t countTokens() const {
    std::size_t count = 0;
    bool in_token = false;
    for (const char* q = p_; q != end_; ++q) {
      const bool space = IsSpace(*q);
      if (!space && !in_token) ++count;
      in_token = !space;
    }
    return count;
  }

 private:
  static bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }
  void skipSpace() {
    while (p_ != end_ && IsSpace(*p_)) ++p_;
  }
  const char* p_ = nullptr;
  const char* end_ = nullptr;
};

class TextLines {
 public:
  explicit TextLines(const std::string& text) : p_(text.data()), end_(text.data() + text.size()) {}
  /// Moves to the next line; false at the end of the text.
  bool next(TextCursor* line) {
    if (p_ == end_) return false;
    const char* eol = p_;
    while (eol != end_ && *eol != '\n') ++eol;
    *line = TextCursor(p_, eol);
    p_ = eol == end_ ? eol : eol + 1;
    ++number_;
    return true;
  }
  /// 1-based number of the current line.
  std::size_t number() const { return number_; }

 private:
  const char* p_;
  const char* end_;
  std::size_t number_ = 0;
};

}  // namespace hgi::bow
