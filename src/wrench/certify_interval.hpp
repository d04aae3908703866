#pragma once
// The interval arithmetic of certified tension intervals (docs/model.md §11), internal to
// the certification's files of src/wrench (certify_kernel.cpp, certify_two_cable.cpp,
// tension_certify.cpp, polygon_certify.cpp: each compiled with -frounding-math
// -ffp-contract=off, the rounding mode upward while these types are used: RoundingGuard).
//
// I: one interval of doubles; IV<W>: W (2, 4 or 8) independent intervals whose every operation is
// the operation of I on each lane (the same IEEE operations in the same order, hence bitwise the
// same bounds), written with GCC's vector extensions so that one instruction serves 2, 4 or 8
// lanes; DT: a value and its derivative (forward mode) over either.
#include <algorithm>
#include <cfenv>
#include <cmath>
#include <type_traits>
#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace vacts::wrench::certify {

/// Outward-rounded interval of doubles, stored as (-lower, upper), for use while the rounding mode
/// is upward (RoundingGuard). Every bound is then one upward-rounded operation: an upper bound is
/// the upward rounding of the exact value, a lower bound the negation of the upward rounding of
/// the negated value (negation is exact). A product is the largest of the four end products for
/// each bound (8 products, no case analysis on signs), and sqrt needs no other rounding mode.
/// This replaced Boost.Interval (rounded_arith_opp), whose sign-case branches in every product
/// and two rounding-mode switches per sqrt made an enclosure ~650 ns; same enclosures up to the
/// last few bits (both round outward; a quotient here is a product with the reciprocal, and the
/// lower bound of a sqrt may be one ulp lower), docs/model.md §11.
struct I {
  double nlo, hi;  // -lower, upper; left uninitialised by default: the bisection's stack of
  I() = default;   // pending segments (80 x 18 intervals) must cost nothing to declare
  I(double c) : nlo(-c), hi(c) {}  // NOLINT(google-explicit-constructor): a point
  I(double lower, double upper) : nlo(-lower), hi(upper) {}
  static I raw(double nlo, double hi) {
    I r;
    r.nlo = nlo;
    r.hi = hi;
    return r;
  }
  [[nodiscard]] double lower() const { return -nlo; }
  [[nodiscard]] double upper() const { return hi; }
};

// 32-byte vectors are passed between functions only inside always_inline code (every function
// that takes or returns one is inlined into its caller), never across an ABI boundary.
#pragma GCC diagnostic ignored "-Wpsabi"

/// W lanes of doubles: W = 2, one SSE2 instruction per operation on the x86-64 baseline; W = 4,
/// one AVX instruction, used only in functions compiled for AVX2; W = 8, one AVX-512 instruction,
/// only in functions compiled for AVX-512 (certify_kernel.cpp chooses at run time). max is as
/// std::max writes it ((a < b) ? b : a), lane by lane: the same value as I's, NaN and signed zeros
/// included (maxpd x, y is x > y ? x : y); sqrt the correctly rounded root in the current rounding
/// mode, as sqrtsd.
template <int W>
struct Lanes;
template <>
struct Lanes<2> {
  using V = double __attribute__((vector_size(16)));
  [[gnu::always_inline]] static V splat(double c) { return V{c, c}; }
#if defined(__x86_64__)
  [[gnu::always_inline]] static V max(V a, V b) {
    return _mm_max_pd(b, a);
  }
  [[gnu::always_inline]] static V sqrt(V a) {
    return _mm_sqrt_pd(a);
  }
  /// a where m (a lane's bits all set), else b: and, andnot, or (SSE2 has no blend).
  template <class M>
  [[gnu::always_inline]] static V select(M m, V a, V b) {
    const V mv = __builtin_bit_cast(V, m);
    return _mm_or_pd(_mm_and_pd(mv, a), _mm_andnot_pd(mv, b));
  }
#else
  [[gnu::always_inline]] static V max(V a, V b) {
    return a < b ? b : a;
  }
  [[gnu::always_inline]] static V sqrt(V a) {
    return V{std::sqrt(a[0]), std::sqrt(a[1])};
  }
  template <class M>
  [[gnu::always_inline]] static V select(M m, V a, V b) {
    return m ? a : b;
  }
#endif
};
template <>
struct Lanes<4> {
  using V = double __attribute__((vector_size(32)));
  [[gnu::always_inline]] static V splat(double c) { return V{c, c, c, c}; }
#if defined(__x86_64__)
  // The builtins, not the _mm256 intrinsics: these functions are inlined into AVX2 code only,
  // and a builtin is checked where it is expanded, an intrinsic where it is inlined.
  [[gnu::always_inline]] static V max(V a, V b) {
    return __builtin_ia32_maxpd256(b, a);
  }
  [[gnu::always_inline]] static V sqrt(V a) {
    return __builtin_ia32_sqrtpd256(a);
  }
  /// a where m (a lane's bits all set), else b: vblendvpd on the mask's sign bits.
  template <class M>
  [[gnu::always_inline]] static V select(M m, V a, V b) {
    return __builtin_ia32_blendvpd256(b, a, __builtin_bit_cast(V, m));
  }
#else
  [[gnu::always_inline]] static V max(V a, V b) {
    return a < b ? b : a;
  }
  [[gnu::always_inline]] static V sqrt(V a) {
    return V{std::sqrt(a[0]), std::sqrt(a[1]), std::sqrt(a[2]), std::sqrt(a[3])};
  }
  template <class M>
  [[gnu::always_inline]] static V select(M m, V a, V b) {
    return m ? a : b;
  }
#endif
};

template <>
struct Lanes<8> {
  using V = double __attribute__((vector_size(64)));
  [[gnu::always_inline]] static V splat(double c) { return V{c, c, c, c, c, c, c, c}; }
#if defined(__x86_64__)
  // Builtins, as for 4 lanes: inlined into the AVX-512 functions only. All 8 lanes (mask -1),
  // rounded in the current mode (_MM_FROUND_CUR_DIRECTION = 4), as sqrtsd.
#if defined(__clang__)
  // clang has no _mask forms: its own builtins, those its _mm512_max_pd and _mm512_sqrt_pd
  // expand to (vmaxpd with the same operands b, a, and vsqrtpd; all lanes, rounding 4), so that
  // clang parses this header (clang-tidy). GCC compiles the code, with the builtins below.
  [[gnu::always_inline]] static V max(V a, V b) {
    return __builtin_ia32_maxpd512(b, a, 4);
  }
  [[gnu::always_inline]] static V sqrt(V a) {
    return __builtin_ia32_sqrtpd512(a, 4);
  }
  template <class M>
  [[gnu::always_inline]] static V select(M m, V a, V b) {
    return m ? a : b;
  }
#else
  [[gnu::always_inline]] static V max(V a, V b) {
    return __builtin_ia32_maxpd512_mask(b, a, a, static_cast<unsigned char>(-1), 4);
  }
  [[gnu::always_inline]] static V sqrt(V a) {
    return __builtin_ia32_sqrtpd512_mask(a, a, static_cast<unsigned char>(-1), 4);
  }
  /// a where m (a lane's bits all set), else b: the mask's sign bits into a mask register
  /// (vpmovq2m, AVX-512 DQ), then vblendmpd.
  template <class M>
  [[gnu::always_inline]] static V select(M m, V a, V b) {
    using Q = long long __attribute__((vector_size(64)));
    return __builtin_ia32_blendmpd_512_mask(b, a,
                                            __builtin_ia32_cvtq2mask512(__builtin_bit_cast(Q, m)));
  }
#endif
#else
  [[gnu::always_inline]] static V max(V a, V b) {
    return a < b ? b : a;
  }
  [[gnu::always_inline]] static V sqrt(V a) {
    V r;
    for (int l = 0; l < 8; ++l)
      r[l] = std::sqrt(a[l]);
    return r;
  }
  template <class M>
  [[gnu::always_inline]] static V select(M m, V a, V b) {
    return m ? a : b;
  }
#endif
};

/// W intervals, each with the operations of I.
template <int W>
struct IV {
  using L = Lanes<W>;
  using V = typename L::V;
  static constexpr int kLanes = W;
  V nlo, hi;
  IV() = default;
  [[gnu::always_inline]] IV(double c)  // NOLINT(google-explicit-constructor): a point
      : nlo(L::splat(-c)), hi(L::splat(c)) {}
  /// Lane l the point c[l] (a constant of lane l's cable: LaneCables).
  [[gnu::always_inline]] IV(V c)  // NOLINT(google-explicit-constructor): points
      : nlo(-c), hi(c) {}
  [[gnu::always_inline]] static IV raw(V nlo, V hi) {
    IV r;
    r.nlo = nlo;
    r.hi = hi;
    return r;
  }
  /// Lane l of the result is [lower[l], upper[l]].
  [[gnu::always_inline]] static IV of(V lower, V upper) { return raw(-lower, upper); }
  [[nodiscard]] [[gnu::always_inline]] I lane(int l) const { return I::raw(nlo[l], hi[l]); }
};

// The operations of I and of IV, written once for both: S is double for I.
template <class J>
struct Ops;
template <>
struct Ops<I> {
  using S = double;
  [[gnu::always_inline]] static double max(double a, double b) { return std::max(a, b); }
  [[gnu::always_inline]] static double sqrt(double a) { return std::sqrt(a); }
  [[gnu::always_inline]] static double zero() { return 0.0; }
};
template <int W>
struct Ops<IV<W>> {
  using S = typename IV<W>::V;
  [[gnu::always_inline]] static S max(S a, S b) { return Lanes<W>::max(a, b); }
  [[gnu::always_inline]] static S sqrt(S a) { return Lanes<W>::sqrt(a); }
  [[gnu::always_inline]] static S zero() { return Lanes<W>::splat(0.0); }
};
template <class J>
concept Interval = std::is_same_v<J, I> || std::is_same_v<J, IV<2>> || std::is_same_v<J, IV<4>> ||
    std::is_same_v<J, IV<8>>;

/// a where m, else b, lane by lane: m a comparison of the lanes (each lane all bits set or
/// clear), or combinations of comparisons by & and |; on doubles m a bool. For lanes the blend
/// instruction of the width (Lanes<W>::select), not `m ? a : b`: GCC 12 evaluates a vector ?:
/// whose condition is not one comparison lane by lane, with a conditional move per lane (the
/// AVX-512 kernel of certify_kernel.cpp 70 % larger and 60 % slower with the selects of
/// CertifySteps::unit), and turns the same blend written with & and | back into that. The same
/// values either way. (Lanes<W>::select reinterprets the mask's bits by __builtin_bit_cast, not
/// std::bit_cast: a function that returns a vector, which the link-time optimisation of `vacts`
/// compiled out of line and warned about under -Wpsabi.)
template <class M, class V>
[[gnu::always_inline]] inline V sel(const M& m, const V& a, const V& b) {
  if constexpr (std::is_arithmetic_v<V>) {
    return m ? a : b;
  } else {
    return Lanes<sizeof(V) / sizeof(double)>::select(m, a, b);
  }
}

template <Interval J>
[[gnu::always_inline]] inline J operator+(const J& a, const J& b) {
  return J::raw(a.nlo + b.nlo, a.hi + b.hi);
}
template <Interval J>
[[gnu::always_inline]] inline J operator-(const J& a, const J& b) {
  return J::raw(a.nlo + b.hi, a.hi + b.nlo);
}
template <Interval J>
[[gnu::always_inline]] inline J operator-(const J& a) {
  return J::raw(a.hi, a.nlo);
}
template <Interval J>
[[gnu::always_inline]] inline J operator+(const J& a, double c) {
  return J::raw(a.nlo - c, a.hi + c);
}
template <Interval J>
[[gnu::always_inline]] inline J operator+(double c, const J& a) {
  return a + c;
}
template <Interval J>
[[gnu::always_inline]] inline J operator-(const J& a, double c) {
  return J::raw(a.nlo + c, a.hi - c);
}
template <Interval J>
[[gnu::always_inline]] inline J operator-(double c, const J& a) {
  return J::raw(a.hi - c, c + a.nlo);
}
template <Interval J>
[[gnu::always_inline]] inline J operator*(const J& a, double c) {
  return c >= 0.0 ? J::raw(a.nlo * c, a.hi * c) : J::raw(a.hi * -c, a.nlo * -c);
}
template <Interval J>
[[gnu::always_inline]] inline J operator*(double c, const J& a) {
  return a * c;
}
template <Interval J>
[[gnu::always_inline]] inline J operator*(const J& a, const J& b) {
  using O = Ops<J>;
  const typename O::S la = -a.nlo, lb = -b.nlo, nha = -a.hi;
  const auto hi = O::max(O::max(la * lb, la * b.hi), O::max(a.hi * lb, a.hi * b.hi));
  const auto nlo = O::max(O::max(a.nlo * lb, a.nlo * b.hi), O::max(nha * lb, nha * b.hi));
  return J::raw(nlo, hi);
}
// With a constant per lane (certify::LaneCables: each lane a different cable's constants): lane
// by lane the operation of I with that lane's double, the same IEEE operations (a product's
// case on the constant's sign made per lane by selects, not by a branch), hence the same bits.
template <int W>
[[gnu::always_inline]] inline IV<W> operator+(const IV<W>& a, typename IV<W>::V c) {
  return IV<W>::raw(a.nlo - c, a.hi + c);
}
template <int W>
[[gnu::always_inline]] inline IV<W> operator+(typename IV<W>::V c, const IV<W>& a) {
  return a + c;
}
template <int W>
[[gnu::always_inline]] inline IV<W> operator-(const IV<W>& a, typename IV<W>::V c) {
  return IV<W>::raw(a.nlo + c, a.hi - c);
}
template <int W>
[[gnu::always_inline]] inline IV<W> operator-(typename IV<W>::V c, const IV<W>& a) {
  return IV<W>::raw(a.hi - c, c + a.nlo);
}
template <int W>
[[gnu::always_inline]] inline IV<W> operator*(const IV<W>& a, typename IV<W>::V c) {
  // c >= 0: (nlo c, hi c); else (hi (-c), nlo (-c)), as I's product with a double.
  const auto pos = c >= 0.0;
  const typename IV<W>::V m = pos ? c : -c;
  return IV<W>::raw((pos ? a.nlo : a.hi) * m, (pos ? a.hi : a.nlo) * m);
}
template <int W>
[[gnu::always_inline]] inline IV<W> operator*(typename IV<W>::V c, const IV<W>& a) {
  return a * c;
}

/// 1 / b for b > 0 (every divisor of the kernel is a norm whose enclosure the kernel checked to be
/// above its threshold, or a positive constant).
template <Interval J>
[[gnu::always_inline]] inline J reciprocal(const J& b) {
  return J::raw(-1.0 / b.hi, 1.0 / -b.nlo);
}
template <Interval J>
[[gnu::always_inline]] inline J operator/(double c, const J& b) {
  return reciprocal(b) * c;
}
template <int W>
[[gnu::always_inline]] inline IV<W> operator/(typename IV<W>::V c, const IV<W>& b) {
  return reciprocal(b) * c;
}
/// sqrt of a non-negative interval: the upper bound is sqrt rounded upward; for the lower bound,
/// sqrt rounded upward is the least double >= the exact root, and its product with 1 - 2^-51,
/// rounded upward, is below it (the product is at least one ulp lower before rounding), hence
/// below the exact root.
template <Interval J>
[[gnu::always_inline]] inline J sqrt(const J& a) {
  using O = Ops<J>;
  const auto lo = O::sqrt(O::max(-a.nlo, O::zero())) * (1.0 - 0x1p-51);
  return J::raw(-lo, O::sqrt(a.hi));
}
/// x^2: the upper bound the larger square of the two ends, the lower one the square of the
/// distance of x from 0 (0 when x holds 0), each one upward-rounded product (the lower one
/// negated). Tighter than x * x (never below 0) and a quarter of its products.
template <Interval J>
[[gnu::always_inline]] inline J sq(const J& x) {
  using O = Ops<J>;
  const typename O::S lo = -x.nlo, m = O::max(O::max(lo, -x.hi), O::zero());
  return J::raw((-m) * m, O::max(lo * lo, x.hi * x.hi));
}
/// a * p for p >= 0 (p.lower() >= 0: a reciprocal of a positive norm, or a square root): for
/// each bound only the two products with p's ends can be the extreme one (a's bound fixed by the
/// sign of p), the same bounds as a * p in half the products.
template <Interval J>
[[gnu::always_inline]] inline J mul_pos(const J& a, const J& p) {
  using O = Ops<J>;
  const typename O::S plo = -p.nlo;
  return J::raw(O::max(a.nlo * plo, a.nlo * p.hi), O::max(a.hi * plo, a.hi * p.hi));
}
/// a / b for b > 0: a times the reciprocal, which is positive, as mul_pos (the bounds of the
/// general product a * reciprocal(b), in half the products).
template <Interval J>
[[gnu::always_inline]] inline J operator/(const J& a, const J& b) {
  return mul_pos(a, reciprocal(b));
}
[[gnu::always_inline]] inline double sq(double x) {
  return x * x;
}
[[gnu::always_inline]] inline double mul_pos(double a, double p) {
  return a * p;
}
template <Interval J>
[[gnu::always_inline]] inline J hull(const J& a, const J& b) {
  using O = Ops<J>;
  return J::raw(O::max(a.nlo, b.nlo), O::max(a.hi, b.hi));
}
[[gnu::always_inline]] inline I intersect(const I& a, const I& b) {
  return I::raw(std::min(a.nlo, b.nlo), std::min(a.hi, b.hi));
}
[[gnu::always_inline]] inline bool empty(const I& a) {
  return a.lower() > a.upper();
}

/// Bounds of a slack g over a segment [a, b] of width at most `w` (N, rounded upward) from the
/// enclosures of g at its ends (`ga`, `gb`) and of g' over it (`d`, with d.lower() <= 0 <=
/// d.upper(): g not proven monotone), docs/model.md §11. For any split s in [0, w], a point x with
/// x - a <= s has g(x) >= g(a) + d.lower() s (mean value from a), any other g(x) >= g(b) -
/// d.upper() (w - s) (from b); so min g >= min of the two, and likewise max g <= max(g(a) +
/// d.upper() s, g(b) - d.lower() (w - s)). Each s is taken where its two lines cross (the best
/// split; the bound holds for any s, so its rounding does not matter): tighter than the mean-value
/// forms from both ends, which are these bounds at s = w and s = 0. Every bound is one
/// upward-rounded expression of non-negative products (a lower bound negated), under the upward
/// rounding mode.
inline I two_sided(const I& ga, const I& gb, const I& d, double w) {
  const double dl = d.lower(), du = d.upper(), span = du - dl;
  const auto split = [w](double s) { return s >= 0.0 ? (s <= w ? s : w) : 0.0; };  // NaN: 0
  if (!(span > 0.0 && dl <= 0.0 && du >= 0.0 && w >= 0.0))
    return I::raw(HUGE_VAL, HUGE_VAL);  // no information (cannot occur where called)
  const double sl = split((ga.lower() - gb.lower() + du * w) / span);
  const double su = split((gb.upper() - ga.upper() - dl * w) / span);
  const double nlo = std::max(ga.nlo + d.nlo * sl, gb.nlo + du * (w - sl));
  const double hi = std::max(ga.hi + du * su, gb.hi + d.nlo * (w - su));
  // NaN (an infinite end): no information rather than a bound that compares false.
  return I::raw(nlo == nlo ? nlo : HUGE_VAL, hi == hi ? hi : HUGE_VAL);
}

/// The range of a slack over a segment of width `w` (an interval [0, b - a]) from its natural
/// enclosure `v`, the enclosure `d` of its derivative over the segment and its enclosures `ga`,
/// `gb` at the ends (docs/model.md §11): the hull of the ends where d excludes 0 (monotone), else
/// v intersected with the mean-value forms from both ends and the two-sided bound (v alone if an
/// intersection is empty, which cannot happen in exact arithmetic). Every range it can give lies
/// inside v.
inline I slack_range(const I& v, const I& d, const I& ga, const I& gb, const I& w) {
  if (d.lower() > 0.0 || d.upper() < 0.0) return hull(ga, gb);
  I range = v;
  bool nonempty = true;
  range = intersect(range, ga + d * w);
  nonempty = nonempty && !empty(range);
  range = intersect(range, gb - d * w);
  nonempty = nonempty && !empty(range);
  range = intersect(range, two_sided(ga, gb, d, w.upper()));
  nonempty = nonempty && !empty(range);
  return nonempty ? range : v;
}

/// Saves the caller's rounding mode, sets it upward, restores it on destruction (also when an
/// exception leaves the scope). On x86-64 the mode of the SSE/AVX unit alone (MXCSR's rounding
/// field): every operation of these types, and every double operation of x86-64 code, runs
/// there (the x87 unit serves long double only, which the certification never uses), and
/// fesetround, which sets the x87 control word as well, costs twice as much. Elsewhere
/// fesetround.
class RoundingGuard {
 public:
#if defined(__x86_64__)
  static constexpr unsigned kRounding = 0x6000u, kUpward = 0x4000u;  // MXCSR bits 13-14
  RoundingGuard() : saved_(_mm_getcsr()) {
    _mm_setcsr((saved_ & ~kRounding) | kUpward);
  }
  ~RoundingGuard() {
    _mm_setcsr(saved_);
  }
#else
  RoundingGuard() : saved_(std::fegetround()) {
    std::fesetround(FE_UPWARD);
  }
  ~RoundingGuard() {
    std::fesetround(saved_);
  }
#endif
  RoundingGuard(const RoundingGuard&) = delete;
  RoundingGuard& operator=(const RoundingGuard&) = delete;

 private:
#if defined(__x86_64__)
  unsigned saved_;
#else
  int saved_;
#endif
};

/// The type of a constant per lane for J (none for I).
template <class J>
struct LaneConst {
  struct None {};
  using type = None;
};
template <int W>
struct LaneConst<IV<W>> {
  using type = typename IV<W>::V;
};

/// A value and its derivative with respect to the tension, both as enclosures (forward-mode
/// automatic differentiation over intervals): v encloses g(X), d encloses g'(X).
template <Interval J>
struct DT {
  J v, d;
  DT() = default;  // uninitialised, as I: the stack of pending segments holds 9 per level
  DT(double c) : v(c), d(0.0) {}  // NOLINT(google-explicit-constructor): constants of the kernel
  /// Lane constants (LaneCables): lane l the point c[l], derivative 0.
  DT(const typename LaneConst<J>::type& c) : v(c), d(0.0) {}  // NOLINT(google-explicit-constructor)
  DT(J v_, J d_) : v(v_), d(d_) {}
};
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator+(const DT<J>& a, const DT<J>& b) {
  return {a.v + b.v, a.d + b.d};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator-(const DT<J>& a, const DT<J>& b) {
  return {a.v - b.v, a.d - b.d};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator-(const DT<J>& a) {
  return {-a.v, -a.d};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator*(const DT<J>& a, const DT<J>& b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d};
}
// Every divisor is positive (a norm checked above its threshold), so each quotient is a product
// with the positive reciprocal (mul_pos: the general product's bounds in half the products).
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator/(const DT<J>& a, const DT<J>& b) {
  const J r = reciprocal(b.v);
  const J q = mul_pos(a.v, r);
  return {q, mul_pos(a.d - q * b.d, r)};
}
// With a point constant: one interval product, not three (the kernel's constants are doubles).
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator*(const DT<J>& a, double c) {
  return {a.v * c, a.d * c};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator*(double c, const DT<J>& a) {
  return {a.v * c, a.d * c};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator+(const DT<J>& a, double c) {
  return {a.v + c, a.d};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator-(const DT<J>& a, double c) {
  return {a.v - c, a.d};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator+(double c, const DT<J>& a) {
  return {c + a.v, a.d};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator-(double c, const DT<J>& a) {
  return {c - a.v, -a.d};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> operator/(double c, const DT<J>& a) {
  const J r = reciprocal(a.v);
  const J q = r * c;
  return {q, -mul_pos(q * a.d, r)};
}
template <int W>
[[gnu::always_inline]] inline DT<IV<W>> operator*(const DT<IV<W>>& a, typename IV<W>::V c) {
  return {a.v * c, a.d * c};
}
template <int W>
[[gnu::always_inline]] inline DT<IV<W>> operator*(typename IV<W>::V c, const DT<IV<W>>& a) {
  return {a.v * c, a.d * c};
}
template <int W>
[[gnu::always_inline]] inline DT<IV<W>> operator+(const DT<IV<W>>& a, typename IV<W>::V c) {
  return {a.v + c, a.d};
}
template <int W>
[[gnu::always_inline]] inline DT<IV<W>> operator+(typename IV<W>::V c, const DT<IV<W>>& a) {
  return {c + a.v, a.d};
}
template <int W>
[[gnu::always_inline]] inline DT<IV<W>> operator-(const DT<IV<W>>& a, typename IV<W>::V c) {
  return {a.v - c, a.d};
}
template <int W>
[[gnu::always_inline]] inline DT<IV<W>> operator-(typename IV<W>::V c, const DT<IV<W>>& a) {
  return {c - a.v, -a.d};
}
template <int W>
[[gnu::always_inline]] inline DT<IV<W>> operator/(typename IV<W>::V c, const DT<IV<W>>& a) {
  const IV<W> r = reciprocal(a.v);
  const IV<W> q = r * c;
  return {q, -mul_pos(q * a.d, r)};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> sqrt(const DT<J>& a) {
  const J r = sqrt(a.v);
  return {r, a.d / (2.0 * r)};
}
/// (x^2)' = 2 x x'; (a p)' = a' p + a p' with p >= 0 (sq and mul_pos of the intervals).
template <Interval J>
[[gnu::always_inline]] inline DT<J> sq(const DT<J>& a) {
  return {sq(a.v), (a.d * a.v) * 2.0};
}
template <Interval J>
[[gnu::always_inline]] inline DT<J> mul_pos(const DT<J>& a, const DT<J>& p) {
  return {mul_pos(a.v, p.v), mul_pos(a.d, p.v) + a.v * p.d};
}
using D = DT<I>;
template <int W>
using DV = DT<IV<W>>;

// Three-way tests of the kernel's selects: 1 true for every t, 0 false for every t, -1 both occur
// (for IV: over every lane; lanes that disagree give -1, and the caller evaluates them one by one).
inline int above(double x, double threshold) {
  return x > threshold ? 1 : 0;
}
[[gnu::always_inline]] inline int above(const I& x, double threshold) {
  if (x.lower() > threshold) return 1;
  if (x.upper() <= threshold) return 0;
  return -1;
}
template <int W>
[[gnu::always_inline]] inline int above(const IV<W>& x, double threshold) {
  int all_above = 1, all_below = 1;
  for (int l = 0; l < W; ++l) {
    const int a = above(x.lane(l), threshold);
    all_above &= a == 1 ? 1 : 0;
    all_below &= a == 0 ? 1 : 0;
  }
  return all_above != 0 ? 1 : (all_below != 0 ? 0 : -1);
}
template <Interval J>
[[gnu::always_inline]] inline int above(const DT<J>& x, double threshold) {
  return above(x.v, threshold);
}

/// |x|'s least value over x (0 where x holds 0) and its largest, lane by lane.
template <Interval J>
[[gnu::always_inline]] inline typename Ops<J>::S least_magnitude(const J& x) {
  using O = Ops<J>;
  return O::max(O::max(-x.nlo, -x.hi), O::zero());
}
template <Interval J>
[[gnu::always_inline]] inline typename Ops<J>::S magnitude(const J& x) {
  return Ops<J>::max(x.nlo, x.hi);
}
/// The larger component CertifySteps::unit finds for the interval components y, z (the test of
/// its lane masks, for one interval): 3 or 4 where |z| >= |y| for every value and z > 0 or z < 0,
/// 1 or 2 where |y| > |z| for every value and y > 0 or y < 0, 0 neither
/// (enclose_exit_direction reports it).
[[gnu::always_inline]] inline int dominant(const I& y, const I& z) {
  if (least_magnitude(z) >= std::max(magnitude(y), 0x1p-1074)) return z.hi < 0.0 ? 4 : 3;
  if (least_magnitude(y) > magnitude(z)) return y.hi < 0.0 ? 2 : 1;
  return 0;
}

/// x where m, else y, lane by lane (m a comparison of the lanes' doubles; for I a bool): both
/// bounds, and for a DT its value and derivative.
template <Interval J, class M>
[[gnu::always_inline]] inline J pick(const M& m, const J& x, const J& y) {
  return J::raw(sel(m, x.nlo, y.nlo), sel(m, x.hi, y.hi));
}
template <Interval J, class M>
[[gnu::always_inline]] inline DT<J> pick(const M& m, const DT<J>& x, const DT<J>& y) {
  return {pick(m, x.v, y.v), pick(m, x.d, y.d)};
}

}  // namespace vacts::wrench::certify
