// Reading and writing the fields of the System schema (model/schema.hpp) in file units.
#include "vacts/model/schema.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace vacts::model {

double to_degrees(double rad) {
  const double d = rad * (180.0 / std::numbers::pi);
  const double r = std::round(d * 1e9) / 1e9;
  return std::abs(d - r) <= 1e-12 * std::max(1.0, std::abs(d)) ? r : d;
}

double to_radians(double deg) {
  return deg * (std::numbers::pi / 180.0);
}

double file_value(const Field& f, const System& sys, std::size_t e, int c) {
  // The accessors take a mutable System so that one pointer serves reading and writing.
  auto& s = const_cast<System&>(sys);
  if (f.kind == Kind::sign) return static_cast<double>(*f.sign_at(s, e));
  const double x = f.at(s, e)[c < 0 ? 0 : c];
  return f.angle ? to_degrees(x) : x;
}

void set_file_value(const Field& f, System& sys, std::size_t e, int c, double v) {
  if (f.kind == Kind::sign) {
    *f.sign_at(sys, e) = v < 0 ? -1 : 1;
    return;
  }
  f.at(sys, e)[c < 0 ? 0 : c] = f.angle ? to_radians(v) : v;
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
