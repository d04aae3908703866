// Reading and writing the fields of the System schema (model/schema.hpp) in file units.
#include "vacts/model/schema.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

namespace vacts::model {

double to_degrees(double rad) {
  const double d = rad * (180.0 / std::numbers::pi);
  const double r = std::round(d * 1e9) / 1e9;
  return std::abs(d - r) <= 1e-12 * std::max(1.0, std::abs(d)) ? r : d;
}

std::string number_text(double x) {
  if (std::isnan(x)) return "nan";
  char buf[32];  // the shortest form of a double takes at most 24 characters
  return {buf, std::to_chars(buf, buf + sizeof buf, x).ptr};
}

std::string Bounds::describe() const {
  const bool has_lo = std::isfinite(lo);
  const bool has_hi = std::isfinite(hi);
  if (!has_lo && !has_hi) return "a finite number";
  if (has_lo && !has_hi)
    return std::string("a finite number ") + (lo_open ? "> " : ">= ") + number_text(lo);
  if (!has_lo && has_hi)
    return std::string("a finite number ") + (hi_open ? "< " : "<= ") + number_text(hi);
  return std::string("a number in ") + (lo_open ? "(" : "[") + number_text(lo) + ", " +
         number_text(hi) + (hi_open ? ")" : "]");
}

std::size_t element_count(const System& sys, Element element) {
  switch (element) {
    case Element::system:
      return 1;
    case Element::quadrotor:
      return sys.quadrotors.size();
    case Element::cable:
      return sys.cables.size();
    case Element::attachment:
      return sys.payload.attachments.size();
  }
  return 0;
}

}  // namespace vacts::model
