#include "bench/runner/json_text.h"

#include <algorithm>
#include <cstddef>
#include <iterator>
#include <unordered_map>
#include <utility>
#include <vector>

#include "codec/core/file_io.h"

namespace famc {
namespace {

// Message parts taken from the input (keys, paths, number literals) are cut
// to this many bytes, so a megabyte key does not make a megabyte message.
constexpr size_t kMaxQuoted = 120;

// `s` cut in the middle to at most kMaxQuoted bytes, on UTF-8 character
// boundaries.
std::string Abbreviate(const std::string& s) {
  if (s.size() <= kMaxQuoted) return s;
  auto boundary = [&](size_t i) {
    while (i > 0 && i < s.size() && (static_cast<unsigned char>(s[i]) & 0xC0) == 0x80) --i;
    return i;
  };
  const size_t head = boundary(kMaxQuoted * 2 / 3);
  const size_t tail = boundary(s.size() - kMaxQuoted / 3);
  return s.substr(0, head) + "..." + s.substr(tail);
}

// The character iterator given to nlohmann's parser: it records the last
// character read, because the SAX interface passes a position only to
// parse_error and the handler must say where a depth or duplicate-key error is.
class TrackedChar {
 public:
  using iterator_category = std::forward_iterator_tag;
  using value_type = char;
  using difference_type = std::ptrdiff_t;
  using pointer = const char*;
  using reference = const char&;

  TrackedChar(const char* at, const char** last_read) : at_(at), last_read_(last_read) {}
  reference operator*() const {
    *last_read_ = at_;
    return *at_;
  }
  TrackedChar& operator++() {
    ++at_;
    return *this;
  }
  TrackedChar operator++(int) {
    TrackedChar before = *this;
    ++at_;
    return before;
  }
  bool operator==(const TrackedChar& other) const { return at_ == other.at_; }

 private:
  const char* at_;
  const char** last_read_;
};

// Builds the DOM from SAX events without recursion: `open_` is the chain of
// containers not yet closed, each the last element of the one before it (so
// pointers into a parent stay valid: the parent grows only once the child is
// closed).
class DomBuilder final : public nlohmann::json_sax<FiguresJson> {
 public:
  DomBuilder(std::string_view text, const std::string& source) : text_(text), source_(source) {}

  const char** last_read() { return &last_read_; }
  const Status& error() const { return error_; }
  FiguresJson TakeRoot() { return std::move(root_); }

  bool null() override { return Add(FiguresJson(nullptr)); }
  bool boolean(bool value) override { return Add(FiguresJson(value)); }
  bool number_integer(number_integer_t value) override { return Add(FiguresJson(value)); }
  bool number_unsigned(number_unsigned_t value) override { return Add(FiguresJson(value)); }
  bool number_float(number_float_t value, const string_t& literal) override {
    // nlohmann reads an integer literal that fits neither int64 nor uint64
    // as a double: refused, not rounded (no famcbench file needs one).
    if (literal.find_first_of(".eE") == string_t::npos)
      return Fail(LiteralStart(literal), "integer " + Abbreviate(literal) +
                                             " is out of range (JSON integers are read as 64-bit: [-2^63, 2^64 - 1])");
    return Add(FiguresJson(value));
  }
  bool string(string_t& value) override { return Add(FiguresJson(std::move(value))); }
  bool binary(binary_t&) override { return Fail(LastRead(), "binary value (not JSON text)"); }

  bool start_object(std::size_t) override { return Open(FiguresJson::object()); }
  bool start_array(std::size_t) override { return Open(FiguresJson::array()); }
  bool end_object() override { return Close(); }
  bool end_array() override { return Close(); }

  bool key(string_t& key) override {
    Level& level = open_.back();
    const size_t at = StringStart(LastRead());
    const auto [first, fresh] = level.key_offsets.try_emplace(key, at);
    level.key = std::move(key);
    if (!fresh)
      return Fail(at, "duplicate key \"" + Abbreviate(level.key) + "\" (first on line " +
                          std::to_string(LineOf(first->second)) + "): an object must not repeat a key");
    return true;
  }

  // `position` counts the characters read, so the offending one is at
  // position - 1 (the end of the text when the input ended early).
  bool parse_error(std::size_t position, const std::string& last_token,
                   const nlohmann::detail::exception& ex) override {
    const size_t at = std::min(position > 0 ? position - 1 : 0, text_.size());
    if (ex.id == 406)  // out_of_range.406: a float literal beyond the double range; `at` is its last digit
      return Fail(at + 1 - std::min(last_token.size(), at + 1),
                  "number " + Abbreviate(last_token) + " is out of range (beyond +-1.8e308, a 64-bit float)");
    // "[json.exception.parse_error.101] parse error at line 1, column 10: what":
    // the location is given by Fail, in the same form as every other error.
    std::string what = ex.what();
    if (const size_t tag = what.find("] "); tag != std::string::npos) what.erase(0, tag + 2);
    if (what.rfind("parse error", 0) == 0)
      if (const size_t colon = what.find(": "); colon != std::string::npos) what.erase(0, colon + 2);
    return Fail(at, "invalid JSON: " + what);
  }

 private:
  struct Level {
    FiguresJson* value = nullptr;                         // the open array or object
    std::string key;                                      // an object's last key read
    std::unordered_map<std::string, size_t> key_offsets;  // an object's keys -> where read
  };

  bool Add(FiguresJson value) {
    Place(std::move(value));
    return true;
  }

  FiguresJson* Place(FiguresJson value) {
    if (open_.empty()) {
      root_ = std::move(value);
      return &root_;
    }
    Level& top = open_.back();
    if (top.value->is_array()) {
      auto& array = top.value->get_ref<FiguresJson::array_t&>();
      array.push_back(std::move(value));
      return &array.back();
    }
    // Appended to the ordered map's vector directly: its own insertion looks
    // the key up (linear), which would make a large object quadratic; key()
    // has already refused a repeated key.
    auto& members = static_cast<FiguresJson::object_t::Container&>(top.value->get_ref<FiguresJson::object_t&>());
    members.emplace_back(top.key, std::move(value));
    return &members.back().second;
  }

  bool Open(FiguresJson container) {
    if (open_.size() >= static_cast<size_t>(kMaxJsonDepth))
      return Fail(LastRead(), "nested deeper than " + std::to_string(kMaxJsonDepth) +
                                  " levels of arrays and objects (the limit of famcbench's JSON reader)");
    FiguresJson* placed = Place(std::move(container));
    open_.push_back({placed, {}, {}});
    return true;
  }

  bool Close() {
    open_.pop_back();
    return true;
  }

  // Offset of the last character the parser read.
  size_t LastRead() const { return last_read_ == nullptr ? 0 : static_cast<size_t>(last_read_ - text_.data()); }

  // Where the number `literal` just read starts: the lexer has read the
  // character after it (unless the text ends with it).
  size_t LiteralStart(const std::string& literal) const {
    const size_t last = LastRead();
    const size_t n = literal.size();
    if (last + 1 >= n && text_.substr(last + 1 - n, n) == literal) return last + 1 - n;
    return last >= n ? last - n : 0;
  }

  // The opening quote of the string whose closing quote is at `closing`:
  // the nearest '"' before it not escaped by an odd run of backslashes.
  size_t StringStart(size_t closing) const {
    for (size_t i = closing; i-- > 0;) {
      if (text_[i] != '"') continue;
      size_t backslashes = 0;
      while (backslashes < i && text_[i - 1 - backslashes] == '\\') ++backslashes;
      if (backslashes % 2 == 0) return i;
    }
    return closing;
  }

  size_t LineOf(size_t offset) const {
    return 1 +
           static_cast<size_t>(std::count(text_.begin(), text_.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
  }

  // The key path of the value being read: the open containers' keys and
  // indexes (an inner container is its parent's last element; the innermost
  // level names the slot being read).
  std::string Path() const {
    std::string path;
    for (size_t i = 0; i < open_.size(); ++i) {
      const Level& level = open_[i];
      // Appends, not "[" + ...: GCC 12 warns falsely on a literal + std::string
      // (-Wrestrict, GCC bug 105329).
      if (level.value->is_array()) {
        const size_t n = level.value->size();
        path += '[';
        path += std::to_string(i + 1 < open_.size() ? n - 1 : n);
        path += ']';
      } else if (!level.key_offsets.empty()) {
        if (!path.empty()) path += '.';
        path += level.key;
      }
    }
    return Abbreviate(path);
  }

  bool Fail(size_t offset, const std::string& what) {
    const size_t line_start = text_.rfind('\n', offset == 0 ? 0 : offset - 1);
    const size_t column = line_start == std::string_view::npos || offset == 0 ? offset + 1 : offset - line_start;
    const std::string path = Path();
    error_ = InvalidArgumentError(source_ + ": line " + std::to_string(LineOf(offset)) + ", column " +
                                  std::to_string(column) + " (byte " + std::to_string(offset) +
                                  "): " + (path.empty() ? "" : path + ": ") + what);
    return false;
  }

  std::string_view text_;
  const std::string& source_;
  const char* last_read_ = nullptr;
  FiguresJson root_;
  std::vector<Level> open_;
  Status error_;
};

}  // namespace

StatusOr<FiguresJson> ParseJsonText(std::string_view text, const std::string& source) {
  DomBuilder builder(text, source);
  const TrackedChar begin(text.data(), builder.last_read());
  const TrackedChar end(text.data() + text.size(), builder.last_read());
  if (!FiguresJson::sax_parse(begin, end, &builder)) {
    if (builder.error().ok()) return InternalError(source + ": the JSON parser stopped without an error");
    return builder.error();
  }
  return builder.TakeRoot();
}

StatusOr<FiguresJson> ReadJsonFile(const std::string& path) {
  ASSIGN_OR_RETURN(const std::vector<uint8_t> bytes, ReadFileBytes(path));
  return ParseJsonText(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()), path);
}

std::string JsonText(const FiguresJson& json, int indent) {
  return json.dump(indent, ' ', false, FiguresJson::error_handler_t::replace);
}

std::string JsonText(const nlohmann::json& json, int indent) {
  return json.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace famc
