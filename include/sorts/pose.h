// The kinematic pose a motion primitive starts from.
#pragma once

#include <Eigen/Core>

namespace sorts {

// Position in the airport frame `map` [m] (z = altitude MSL) and heading [rad],
// counter-clockwise from +x.
struct Pose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double heading = 0.0;
};

}  // namespace sorts
