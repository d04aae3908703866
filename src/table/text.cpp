#include "vacts/table/text.hpp"

#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace vacts::table {

char* put_double(char* p, double v) {
  if (std::isnan(v)) return p;  // NaN is never written: an empty field (model.md section 9)
  if (std::isinf(v)) {
    if (v < 0) *p++ = '-';
    std::memcpy(p, "inf", 3);
    return p + 3;
  }
  // Shortest representation that round-trips (Ryu in libstdc++): exact and cheap.
  return std::to_chars(p, p + kMaxDoubleChars, v).ptr;
}

char* put_uint(char* p, std::uint64_t v) {
  return std::to_chars(p, p + kMaxUintChars, v).ptr;
}

bool needs_quotes(std::string_view field) {
  return field.find_first_of(",\"\r\n") != std::string_view::npos;
}

char* put_field(char* p, std::string_view field) {
  if (!needs_quotes(field)) {
    if (!field.empty()) std::memcpy(p, field.data(), field.size());  // data() may be null
    return p + field.size();
  }
  *p++ = '"';
  for (char c : field) {
    if (c == '"') *p++ = '"';
    *p++ = c;
  }
  *p++ = '"';
  return p;
}

bool parse_double(std::string_view text, double& value) {
  if (text.empty()) {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (text == "inf") {
    value = std::numeric_limits<double>::infinity();
    return true;
  }
  if (text == "-inf") {
    value = -std::numeric_limits<double>::infinity();
    return true;
  }
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

void TextBuffer::append(std::string_view s) {
  char* p = room(s.size());
  if (!s.empty()) std::memcpy(p, s.data(), s.size());  // data() may be null
  commit(p + s.size());
}

void TextBuffer::grow(std::size_t n) {
  std::size_t cap = capacity_ == 0 ? 4096 : capacity_;
  while (cap - size_ < n)
    cap *= 2;
  std::unique_ptr<char[]> bigger(new char[cap]);
  if (size_ > 0) std::memcpy(bigger.get(), data_.get(), size_);
  data_ = std::move(bigger);
  capacity_ = cap;
}

}  // namespace vacts::table
