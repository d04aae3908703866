// Quadrotors placed by their position (docs/model.md §10b); the closure rule is model/closure.hpp.
#include "vacts/study/geometry.hpp"

#include <string>

#include "vacts/model/placement.hpp"
#include "vacts/model/system.hpp"

namespace vacts::study {

std::string place_quadrotor(model::System& sys, int j) {
  return model::place_quadrotor(sys, j, sys.quadrotors[static_cast<std::size_t>(j)].position);
}

std::string place_quadrotors(model::System& sys) {
  for (int j = 0; j < sys.n(); ++j) {
    if (!sys.quadrotors[static_cast<std::size_t>(j)].placed) continue;
    const std::string why = place_quadrotor(sys, j);
    if (!why.empty()) return "quadrotors[" + std::to_string(j) + "].position: " + why;
  }
  return "";
}

}  // namespace vacts::study
