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
