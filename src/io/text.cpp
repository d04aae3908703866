#include "vacts/io/text.hpp"

// {fmt}'s Dragonbox (Debian's libfmt-dev), header-only so that it inlines here: the shortest
// decimal digits of a double that read back to it, the closest of them to the double. With the
// layout below it takes 2/3 of the instructions of libstdc++'s std::to_chars (Ryu plus its choice
// of layout; callgrind, a sweep's numbers) and 54-61 ns instead of 61-79 ns per number
// (sweep_bench BM_FormatDouble, a quiet 2-vCPU Xeon). It is {fmt}'s internal
// API (fmt::detail), so it is used in this one function only, and tests/table_test.cpp holds
// put_double equal to std::to_chars byte for byte on millions of doubles of every kind.
// (FMT_HEADER_ONLY is defined for this file by CMakeLists.txt.)
#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace vacts::io {

namespace {

// "00" "01" .. "99": two digits per division (a division by a constant is a multiplication, but
// 17 of them per number were most of put_double's cost).
constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/// Writes the `n` low decimal digits of v (v < 10^n, leading zeros written), right to left from
/// `end`; 32-bit arithmetic (cheaper multiplications than 64-bit).
void put_digits32(char* end, std::uint32_t v, int n) {
  while (n >= 2) {
    end -= 2;
    std::memcpy(end, kDigitPairs + 2 * static_cast<std::size_t>(v % 100), 2);
    v /= 100;
    n -= 2;
  }
  if (n == 1) end[-1] = static_cast<char>('0' + v);
}

/// Writes the `n` decimal digits of `digits` (exactly n: digits < 10^n, 1 <= n <= 19) at p, most
/// significant first; returns the end. A significand has up to 17 digits: the low 8 and the rest
/// are written as two 32-bit numbers.
char* put_digits(char* p, std::uint64_t digits, int n) {
  char* const end = p + n;
  if (n > 8) {
    const std::uint64_t high = digits / 100000000;
    put_digits32(end, static_cast<std::uint32_t>(digits - high * 100000000), 8);
    if (n > 16) {  // 17..19 digits: high has up to 11, more than 32 bits can hold above 9
      const std::uint64_t top = high / 100000000;
      put_digits32(end - 8, static_cast<std::uint32_t>(high - top * 100000000), 8);
      put_digits32(end - 16, static_cast<std::uint32_t>(top), n - 16);
    } else {
      put_digits32(end - 8, static_cast<std::uint32_t>(high), n - 8);
    }
  } else {
    put_digits32(end, static_cast<std::uint32_t>(digits), n);
  }
  return end;
}

/// Number of decimal digits of v >= 1: floor(log10 v) + 1, from the bit length (1233 / 4096 is
/// log10(2) to 4 digits, which is exact enough below 2^64) and one comparison.
int count_digits(std::uint64_t v) {
  static constexpr std::uint64_t kPow10[20] = {1ull,
                                               10ull,
                                               100ull,
                                               1000ull,
                                               10000ull,
                                               100000ull,
                                               1000000ull,
                                               10000000ull,
                                               100000000ull,
                                               1000000000ull,
                                               10000000000ull,
                                               100000000000ull,
                                               1000000000000ull,
                                               10000000000000ull,
                                               100000000000000ull,
                                               1000000000000000ull,
                                               10000000000000000ull,
                                               100000000000000000ull,
                                               1000000000000000000ull,
                                               10000000000000000000ull};
  const int t = ((64 - __builtin_clzll(v | 1)) * 1233) >> 12;
  return t - (v < kPow10[t] ? 1 : 0) + 1;
}

}  // namespace

char* put_double(char* p, double v) {
  if (std::isnan(v)) return p;  // NaN is never written: an empty field (docs/model.md §9)
  if (std::isinf(v)) {
    if (v < 0) *p++ = '-';
    return std::copy_n("inf", 3, p);
  }
  if (v == 0.0) {
    if (std::signbit(v)) *p++ = '-';
    *p = '0';
    return p + 1;
  }
  // What std::to_chars(p, end, v) writes (C++17 [charconv.to.chars]): the shortest digits that
  // read back to v (the closest to v among them), laid out as printf's %f or %e would, whichever
  // is shorter, %f on a tie. The digits d_1..d_n and exponent e (v = d_1..d_n x 10^e) are
  // Dragonbox's.
  const auto dec = fmt::detail::dragonbox::to_decimal(v);
  const std::uint64_t digits = dec.significand;
  const int n = count_digits(digits), e = dec.exponent;
  const int sci_exp = n - 1 + e;  // v = d_1.d_2..d_n x 10^sci_exp
  const int abs_exp = sci_exp < 0 ? -sci_exp : sci_exp;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (abs_exp >= 100 ? 3 : 2);
  const int fixed_len = e >= 0 ? n + e : (n + e > 0 ? n + 1 : 2 - e);
  if (fixed_len <= sci_len && e > 0 && !(std::abs(v) < 9007199254740992.0)) {
    // %f of an integer beyond 2^53 with zeros after the digits: the shortest text then holds the
    // double's exact digits (the closest), not the digits padded with zeros, as std::to_chars does.
    return std::to_chars(p, p + kMaxDoubleChars, v).ptr;
  }
  if (v < 0) *p++ = '-';
  if (fixed_len <= sci_len) {
    if (e >= 0) {  // an integer below 2^53: exactly the digits and e zeros
      p = put_digits(p, digits, n);
      std::memset(p, '0', static_cast<std::size_t>(e));
      return p + e;
    }
    const int int_digits = n + e;
    if (int_digits > 0) {  // d_1..d_k . d_k+1..d_n
      char* q = put_digits(p + 1, digits, n);
      for (int i = 0; i < int_digits; ++i)
        p[i] = p[i + 1];
      p[int_digits] = '.';
      return q;
    }
    p[0] = '0';  // 0.00d_1..d_n
    p[1] = '.';
    std::memset(p + 2, '0', static_cast<std::size_t>(-int_digits));
    return put_digits(p + 2 - int_digits, digits, n);
  }
  // d_1[.d_2..d_n]e(+|-)XX[X]
  char* q = put_digits(p + 1, digits, n);
  p[0] = p[1];
  if (n > 1) {
    p[1] = '.';
  } else {
    q = p + 1;
  }
  *q++ = 'e';
  *q++ = sci_exp < 0 ? '-' : '+';
  if (abs_exp >= 100) *q++ = static_cast<char>('0' + abs_exp / 100);
  *q++ = static_cast<char>('0' + (abs_exp / 10) % 10);
  *q++ = static_cast<char>('0' + abs_exp % 10);
  return q;
}

std::string shortest_text(double v) {
  if (std::isnan(v)) return "nan";
  char b[kMaxDoubleChars];
  return {b, put_double(b, v)};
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

}  // namespace vacts::io
