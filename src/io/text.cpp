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
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>

namespace vacts::io {

namespace {

/// The 8 decimal digits of v < 10^8 (leading zeros included) as 8 ASCII bytes, the most
/// significant in the lowest byte (the order of memory on a little-endian machine), computed in
/// parallel lanes of one 64-bit word ("SWAR"): v splits into two 4-digit halves (32-bit lanes),
/// each into two 2-digit quarters (16-bit lanes), each into two digits (bytes). A division of a
/// lane by 100 is (x * 10486) >> 20, exact for x < 10^4 (the error 10486 / 2^20 - 1/100 < 2e-7
/// stays below 1/x's granularity), and by 10 is (x * 103) >> 10, exact for x < 100; no lane's
/// product reaches the next lane, and the masks drop what the shifts bring in from above. A few
/// multiplications for 8 digits where the pairwise table took 4 divisions and 4 loads.
std::uint64_t eight_digits(std::uint32_t v) {
  const std::uint64_t abcd = v / 10000, efgh = v % 10000;
  const std::uint64_t halves = abcd | (efgh << 32);
  const std::uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007F0000007Full;
  const std::uint64_t quarters = hundreds | ((halves - hundreds * 100) << 16);
  const std::uint64_t tens = ((quarters * 103) >> 10) & 0x000F000F000F000Full;
  const std::uint64_t digits = tens | ((quarters - tens * 10) << 8);
  return digits + 0x3030303030303030ull;
}

/// Stores the 8 bytes of w at p, byte 0 first.
void store8(char* p, std::uint64_t w) {
  if constexpr (std::endian::native == std::endian::big) w = __builtin_bswap64(w);
  std::memcpy(p, &w, 8);
}

/// The n low digits of v (v < 10^n, 1 <= n <= 8) as 8 bytes in memory order, most significant
/// first, then (8 - n) zero bytes.
std::uint64_t low_digits(std::uint32_t v, int n) {
  // In memory order, the last n of the 8 digits: a shift towards the first byte.
  return eight_digits(v) >> (8 * (8 - n));
}

/// Writes the `n` decimal digits of `digits` (exactly n: digits < 10^n, 1 <= n <= 19) at p, most
/// significant first; returns the end, and sets `head` to the first 8 of the bytes written
/// (memory order; zeros past the n-th), which put_point uses instead of reading them back. A
/// significand has up to 17 digits: groups of 8 from the right, the leftmost group (n mod 8
/// digits, or 8) first. Each group is one 8-byte store, the leftmost one's zero bytes spilling
/// right over where the next group (or, after the last digit, the rest of the number's text) is
/// written after it: put_double has kMaxDoubleChars bytes of room, and its digits end at most 24
/// bytes into them, so a spill (at most 7 bytes past the end) stays within the room, and
/// whatever follows the number overwrites it.
char* put_digits(char* p, std::uint64_t digits, int n, std::uint64_t& head) {
  char* const end = p + n;
  if (n <= 8) {
    head = low_digits(static_cast<std::uint32_t>(digits), n);
    store8(p, head);
    return end;
  }
  const std::uint64_t high = digits / 100000000;
  const std::uint64_t low = eight_digits(static_cast<std::uint32_t>(digits - high * 100000000));
  if (n <= 16) {
    const int m = n - 8;  // the leftmost group's digits, 1..8; `low` follows them
    const std::uint64_t first = low_digits(static_cast<std::uint32_t>(high), m);
    store8(p, first);
    head = m == 8 ? first : first | (low << (8 * m));
  } else {
    // 17..19 digits: high has 9 to 11, more than 32 bits can hold above 9.
    const int m = n - 16;  // 1..3
    const std::uint64_t top = high / 100000000;
    const std::uint64_t first = low_digits(static_cast<std::uint32_t>(top), m);
    const std::uint64_t middle = eight_digits(static_cast<std::uint32_t>(high - top * 100000000));
    store8(p, first);
    store8(end - 16, middle);
    head = first | (middle << (8 * m));
  }
  store8(end - 8, low);
  return end;
}

/// put_digits without the head.
char* put_digits(char* p, std::uint64_t digits, int n) {
  std::uint64_t head;
  return put_digits(p, digits, n, head);
}

/// 10^k for k = 0..19.
constexpr std::uint64_t kPow10[20] = {1ull,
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

/// Number of decimal digits of v >= 1: floor(log10 v) + 1, from the bit length (1233 / 4096 is
/// log10(2) to 4 digits, which is exact enough below 2^64) and one comparison.
int count_digits(std::uint64_t v) {
  const int t = ((64 - __builtin_clzll(v | 1)) * 1233) >> 12;
  return t - (v < kPow10[t] ? 1 : 0) + 1;
}

/// Given the digits d_1..d_n written at p + 1 (n > k >= 1) and `head`, the first 8 of them
/// (put_digits), writes d_1..d_k '.' over p[0..k]: the integer digits moved over the byte
/// before them and the point after them. Usually k <= 2 ("4.718...", "16.49..."): one 8-byte
/// store of a word composed from `head` (bytes past the point are the digits as they were, one
/// byte on), not a call of memmove for a byte or two, which is what GCC makes of a loop. Nor
/// are the digits read back: a load of p[0..8) just after put_digits' stores at p + 1 can be
/// served by no single store, and waits until they reach the cache (8 % of a row on 2 threads,
/// where the output buffer's lines first come back from the writer's core).
inline void put_point(char* p, int k, std::uint64_t head) {
  if constexpr (std::endian::native == std::endian::little) {
    if (k < 8) {
      const std::uint64_t low = (std::uint64_t{1} << (8 * k)) - 1;  // bytes 0..k-1 in memory
      const std::uint64_t point = std::uint64_t{0xFF} << (8 * k);   // byte k
      const std::uint64_t word =
          (head & low) | ((head << 8) & ~(low | point)) | (std::uint64_t{'.'} << (8 * k));
      std::memcpy(p, &word, 8);
      return;
    }
  }
  std::memmove(p, p + 1, static_cast<std::size_t>(k));
  p[k] = '.';
}

/// Writes the decimal d_1..d_n x 10^e (`digits` has exactly n digits, no trailing zeros needed)
/// with a leading '-' when `negative`, laid out as std::to_chars' shortest form does: printf's %f
/// or %e, whichever is shorter, %f on a tie. `point` (the --digits form, docs/model.md §9): an
/// integer in %f gets ".0", so that every written number reads as a float; the comparison of the
/// lengths counts those two bytes. `p` has kMaxDoubleChars bytes of room (see put_digits).
// Inlined into both callers: put_double computes the same lengths first (CSE), and `point` is a
// constant in each (callgrind: +0.2k instructions per case-study row as a call).
[[gnu::always_inline]] inline char* put_decimal(char* p, bool negative, std::uint64_t digits, int n,
                                                int e, bool point) {
  const int sci_exp = n - 1 + e;  // d_1.d_2..d_n x 10^sci_exp
  const int abs_exp = sci_exp < 0 ? -sci_exp : sci_exp;
  const int sci_len = n + (n > 1 ? 1 : 0) + 2 + (abs_exp >= 100 ? 3 : 2);
  const int fixed_len = e >= 0 ? n + e + (point ? 2 : 0) : (n + e > 0 ? n + 1 : 2 - e);
  if (negative) *p++ = '-';
  if (fixed_len <= sci_len) {
    if (e >= 0) {  // an integer: exactly the digits and e zeros
      p = put_digits(p, digits, n);
      std::memset(p, '0', static_cast<std::size_t>(e));
      p += e;
      if (point) {
        *p++ = '.';
        *p++ = '0';
      }
      return p;
    }
    const int int_digits = n + e;
    if (int_digits > 0) {  // d_1..d_k . d_k+1..d_n
      std::uint64_t head;
      char* q = put_digits(p + 1, digits, n, head);
      put_point(p, int_digits, head);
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
  return put_decimal(p, v < 0, digits, n, e, false);
}

char* put_double_digits(char* p, double v, int digits) {
  if (std::isnan(v) || std::isinf(v)) return put_double(p, v);
  if (v == 0.0) {
    if (std::signbit(v)) *p++ = '-';
    return std::copy_n("0.0", 3, p);
  }
  // The digits correctly rounded from the double's exact value x (round half to even), as
  // printf's %.*e. Rounding the shortest form s naively would round twice: the double nearest
  // 2.675 is 2.67499999999999982..., whose shortest form "2.675" rounds to 2.68 at 3 digits,
  // where the double rounds to 2.67. But s decides the rounding of x everywhere except at such
  // a tie, and the fast path below takes s (Dragonbox's digits, as put_double) where it does:
  //  - s has n <= N <= 15 digits: x rounds to s. |x - s| <= ulp(x)/2 <= 2^-53 x (x normal),
  //    while the nearest N-digit midpoint is at least 0.5 10^(1-N) s / 10 >= 5e-16 s from s
  //    (also below a power of ten s, where x's grid is 10 times finer: 0.5 10^-N s).
  //  - s has n > N digits and its digits after the N-th are not exactly 5 (a tie of s): x rounds
  //    as s does. Were an N-digit midpoint b between x and s (b = x included), b would lie in
  //    x's round-trip interval, as both x and s do, with N + 1 <= n digits: shorter than s if
  //    N + 1 < n, or as short but nearer to x, each excluded by Dragonbox's choice of s (the
  //    shortest, then the nearest); nor can a power of ten lie between them (it would be the
  //    1-digit s).
  // A tie of s, subnormals, |x| near the ends of the range and N >= 16 take libstdc++'s
  // std::to_chars with a precision (Ryu printf, exact, GCC 11 and later) instead;
  // tests/sweep_digits_test.cpp holds every path equal to glibc's printf("%.*e").
  const double a = std::abs(v);
  if (digits <= 15 && a > 1e-300 && a < 1e300) {
    const auto dec = fmt::detail::dragonbox::to_decimal(a);
    std::uint64_t sig = dec.significand;
    int n = count_digits(sig), e = dec.exponent;
    bool fast = true;
    if (n > digits) {
      const std::uint64_t unit = kPow10[n - digits];
      const std::uint64_t tail = sig % unit, half = unit / 2;
      sig /= unit;
      e += n - digits;
      n = digits;
      if (tail == half) {
        fast = false;                                  // a tie of s: x's own digits decide
      } else if (tail > half && ++sig == kPow10[n]) {  // 9.99 -> 10.0: one digit fewer
        sig /= 10;
        ++e;
      }
    }
    if (fast) {
      while (n > 1 && sig % 10 == 0) {
        sig /= 10;
        --n;
        ++e;
      }
      return put_decimal(p, v < 0, sig, n, e, true);
    }
  }
  char b[40];
  const auto r = std::to_chars(b, b + sizeof b, a, std::chars_format::scientific, digits - 1);
  std::uint64_t sig = 0;
  int n = 0;
  const char* q = b;
  for (; q < r.ptr && *q != 'e'; ++q) {
    if (*q == '.') continue;
    sig = sig * 10 + static_cast<std::uint64_t>(*q - '0');
    ++n;
  }
  int exp10 = 0;
  std::from_chars(q + (q[1] == '+' ? 2 : 1), r.ptr, exp10);  // "e+XX" or "e-XX"
  if (exp10 == 308) {
    // Within a half unit of the last digit below DBL_MAX (1.7976931348623157e308), the rounded
    // decimal can lie beyond every double (1.8e308 at 2 digits) and would read as infinity: the
    // exact shortest form then, a finite number that reads back.
    double back = 0.0;
    if (std::from_chars(b, r.ptr, back).ec == std::errc::result_out_of_range)
      return put_double(p, v);
  }
  int e = exp10 - (n - 1);  // v ~ sig x 10^e
  while (n > 1 && sig % 10 == 0) {
    sig /= 10;
    --n;
    ++e;
  }
  return put_decimal(p, v < 0, sig, n, e, true);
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
