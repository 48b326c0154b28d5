#pragma once
// Fixed-size linear-algebra types shared by every unit of the simulation core.
#include <Eigen/Dense>

namespace flowarrest::sim {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
using Vec3i = Eigen::Vector3i;
using Mat3i = Eigen::Matrix3i;

} // namespace flowarrest::sim
