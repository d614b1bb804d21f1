#include "simulator/rig.hpp"

#include <stdexcept>

namespace mathchan::sim {

const Eigen::Vector2d& Rig::at(const std::string& name) const {
  for (const auto& point : points) {
    if (point.name == name) return point.position;
  }
  throw std::out_of_range("the simulator rig has no point '" + name + "'");
}

}  // namespace mathchan::sim
