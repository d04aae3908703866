#pragma once
// Cheap CSV text: shortest round-trip numbers (std::to_chars), RFC 4180 fields, and a growable
// byte buffer written through a raw cursor (docs/model.md §9: "numbers are written so that they
// read back to the same double"). No iostreams and no per-field allocation: a sweep formats
// millions of rows per second into per-chunk buffers.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <string_view>

namespace vacts::io {

/// Longest text `put_double` can produce ("-2.2250738585072014e-308" is 24 characters).
inline constexpr std::size_t kMaxDoubleChars = 32;
/// Longest text `put_uint` can produce (UINT64_MAX has 20 digits).
inline constexpr std::size_t kMaxUintChars = 20;

/// Writes `v` at `p` in the shortest form that reads back to the same double (std::to_chars),
/// `-inf` / `inf` for infinities, and nothing for NaN (an empty CSV field). `p` must have
/// kMaxDoubleChars bytes of room, and the bytes of that room past the returned end may be
/// overwritten (the digits are stored 8 at a time). Returns the end of what was written.
char* put_double(char* p, double v);

/// Fewest significant digits a table can be asked for (`--digits`, docs/model.md §9), and most:
/// 17 digits tell every double apart.
inline constexpr int kMinDigits = 1;
inline constexpr int kMaxDigits = 17;

/// Writes `v` rounded to `digits` significant digits (kMinDigits..kMaxDigits), correctly rounded
/// from the double (round half to even on its exact value, as printf's `%.*e`), trailing zeros
/// dropped, laid out as put_double lays out its digits (%f or %e, the shorter, %f on a tie); an
/// integer in %f form gets ".0" (`100.0`, `0.0`, `-0.0`) so that every number reads as a float.
/// Infinities and NaN as put_double (`inf`, `-inf`, an empty field), and so is a value whose
/// rounding would lie beyond the largest double (|v| near 1.8e308: it would read as infinity).
/// Room and return as put_double.
char* put_double_digits(char* p, double v, int digits);

/// `v` as text: what put_double writes for a finite value or an infinity, and `nan` for NaN (of
/// either sign). The one shortest-double formatter of the program, for messages, reports and
/// text files alike (a CSV field keeps put_double's empty NaN).
std::string shortest_text(double v);

/// put_double with a memory of the last value written: a sweep's slower axes keep their value for
/// many rows in a row (the first axis changes once per product of the others' counts), and the
/// shortest-form conversion is the dearest step of a row's text. Same bytes as put_double.
class RepeatedDouble {
 public:
  /// Writes `v` at `p` (kMaxDoubleChars bytes of room) as put_double does; returns the end.
  char* put(char* p, double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);  // the same bits, not ==: 0.0 and -0.0 differ in text
    if (!valid_ || bits != bits_) {
      len_ = static_cast<std::size_t>(put_double(text_, v) - text_);
      bits_ = bits;
      valid_ = true;
    }
    // The whole buffer (a constant size: a few vector moves, not a call): p has the room, and
    // what follows the number overwrites the bytes past it.
    std::memcpy(p, text_, kMaxDoubleChars);
    return p + len_;
  }

 private:
  std::uint64_t bits_ = 0;
  std::size_t len_ = 0;
  bool valid_ = false;
  char text_[kMaxDoubleChars] = {};
};

/// put_double for the values of one sweep axis, their texts kept by their index in the axis (up
/// to kMaxValues values): the fastest axis comes back to its first value every `count` rows, and
/// a thread then writes each of its values' text once instead of once per row (the inclinations
/// of the case-study sweeps: one Dragonbox conversion of ~9 per row). An axis with more values
/// keeps the last value's text (RepeatedDouble). The index only says where a text is kept: a
/// kept text is written only for the bits it was made from. Same bytes as put_double.
class AxisText {
 public:
  static constexpr std::uint64_t kMaxValues = 8192;
  /// No table: the last value's text only.
  AxisText() = default;
  /// `count`: the axis' number of values (the indices put is given are below it).
  explicit AxisText(std::uint64_t count) {
    if (count <= kMaxValues) {
      table_ = std::make_unique<Entry[]>(count);
      size_ = count;
    }
  }
  /// Writes `v`, value `index` of the axis, at `p` (kMaxDoubleChars bytes of room) as put_double
  /// does; returns the end.
  char* put(char* p, double v, std::uint64_t index) {
    if (index >= size_) return last_.put(p, v);
    Entry& e = table_[index];
    std::uint64_t bits;
    std::memcpy(&bits, &v, sizeof bits);
    if (!e.valid || e.bits != bits) {
      e.len = static_cast<std::uint8_t>(put_double(e.text, v) - e.text);
      e.bits = bits;
      e.valid = true;
    }
    std::memcpy(p, e.text, kMaxDoubleChars);  // the whole buffer, as RepeatedDouble
    return p + e.len;
  }

 private:
  struct Entry {
    std::uint64_t bits = 0;
    std::uint8_t len = 0;
    bool valid = false;
    char text[kMaxDoubleChars] = {};
  };
  RepeatedDouble last_;
  std::unique_ptr<Entry[]> table_;
  std::uint64_t size_ = 0;
};

/// Writes the decimal digits of `v` at `p` (kMaxUintChars bytes of room); returns the end.
char* put_uint(char* p, std::uint64_t v);

/// Whether a CSV field must be quoted (RFC 4180: it holds a comma, a double quote, CR or LF).
bool needs_quotes(std::string_view field);

/// Upper bound on the bytes `put_field` writes for `field`.
inline std::size_t field_bound(std::string_view field) {
  return 2 * field.size() + 2;
}

/// Writes `field` at `p`, quoted with inner quotes doubled when `needs_quotes`; returns the end.
char* put_field(char* p, std::string_view field);

/// Parses a field written by put_double: empty -> NaN, `inf` / `-inf`, or a number read with
/// std::from_chars. Returns false when the text is not a complete number.
bool parse_double(std::string_view text, double& value);

/// A growable byte buffer filled through a cursor: `room(n)` guarantees n writable bytes at the
/// end and returns a pointer to them; `commit(end)` records what was written. Capacity is kept
/// across `clear()`, so a reused buffer stops allocating after its first chunk.
class TextBuffer {
 public:
  TextBuffer() = default;
  TextBuffer(TextBuffer&&) noexcept = default;
  TextBuffer& operator=(TextBuffer&&) noexcept = default;

  char* room(std::size_t n) {
    if (capacity_ - size_ < n) grow(n);
    return data_.get() + size_;
  }
  void commit(const char* end) { size_ = static_cast<std::size_t>(end - data_.get()); }
  void append(std::string_view s);
  void clear() { size_ = 0; }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] std::string_view view() const { return {data_.get(), size_}; }

 private:
  void grow(std::size_t n);
  std::unique_ptr<char[]> data_;
  std::size_t size_ = 0;
  std::size_t capacity_ = 0;
};

}  // namespace vacts::io
