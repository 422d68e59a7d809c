// What vsrun prints reaches a terminal as text: every message on std::cout and std::cerr goes
// through EscapedOutput, which writes a control byte as \xNN (ESC, NUL, CR, DEL, the C1
// controls U+0080..U+009F) and so does each byte of what is not UTF-8. A spec, a results
// folder and a folder name are untrusted, and messages quote them: a name holding an escape
// sequence would otherwise set the terminal's title or clear its screen. Newlines and tabs stay.
#pragma once

#include <cstring>
#include <ostream>
#include <streambuf>
#include <string>

namespace vs::cli {

// `text` with its control bytes and non-UTF-8 bytes written as \xNN. With `complete` false, a
// UTF-8 sequence cut off at the end is left in `*rest` (it may continue in the next write).
inline std::string escape_terminal_text(const std::string& text, bool complete, std::string* rest) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  const auto escaped = [&](unsigned char b) {
    out += "\\x";
    out += hex[b >> 4];
    out += hex[b & 15];
  };
  std::size_t i = 0;
  while (i < text.size()) {
    const unsigned char b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      if ((b < 0x20 && b != '\n' && b != '\t') || b == 0x7f)
        escaped(b);
      else
        out += static_cast<char>(b);
      ++i;
      continue;
    }
    // A UTF-8 sequence: its length from the lead byte, its continuation bytes 10xxxxxx.
    const std::size_t len = b >= 0xc2 && b <= 0xdf ? 2 : b >= 0xe0 && b <= 0xef ? 3
                          : b >= 0xf0 && b <= 0xf4 ? 4 : 0;
    std::size_t have = 1;
    while (len && have < len && i + have < text.size() &&
           (static_cast<unsigned char>(text[i + have]) & 0xc0) == 0x80)
      ++have;
    if (len && have < len && i + have == text.size() && !complete) {
      *rest = text.substr(i);
      return out;
    }
    const bool c1 = b == 0xc2 && have == 2 && static_cast<unsigned char>(text[i + 1]) < 0xa0;
    if (!len || have < len || c1) {
      escaped(b);  // not UTF-8 (or a C1 control): byte by byte
      ++i;
      continue;
    }
    out.append(text, i, len);
    i += len;
  }
  rest->clear();
  return out;
}

// Replaces the buffer of `stream` for its lifetime: text is escaped a line at a time (and at
// every flush) and written to the stream's own buffer, which is put back at the end.
class EscapedOutput final : public std::streambuf {
 public:
  explicit EscapedOutput(std::ostream& stream) : stream_(stream), out_(stream.rdbuf(this)) {}
  ~EscapedOutput() override {
    write_pending(true);
    out_->pubsync();
    stream_.rdbuf(out_);
  }
  EscapedOutput(const EscapedOutput&) = delete;
  EscapedOutput& operator=(const EscapedOutput&) = delete;

 protected:
  int_type overflow(int_type c) override {
    if (traits_type::eq_int_type(c, traits_type::eof())) return traits_type::not_eof(c);
    pending_.push_back(traits_type::to_char_type(c));
    if (c == '\n') write_pending(false);
    return c;
  }
  std::streamsize xsputn(const char* s, std::streamsize n) override {
    pending_.append(s, static_cast<std::size_t>(n));
    if (std::memchr(s, '\n', static_cast<std::size_t>(n))) write_pending(false);
    return n;
  }
  int sync() override {
    write_pending(false);
    return out_->pubsync();
  }

 private:
  void write_pending(bool complete) {
    std::string rest;
    const std::string text = escape_terminal_text(pending_, complete, &rest);
    out_->sputn(text.data(), static_cast<std::streamsize>(text.size()));
    pending_ = std::move(rest);
  }

  std::ostream& stream_;
  std::streambuf* out_;
  std::string pending_;
};

}  // namespace vs::cli
