#pragma once
// A 6-DoF pose as stored in the dataset (ARCHITECTURE.md): R = Rz(yaw)·Ry(pitch)·Rx(roll).
#include <Eigen/Geometry>

namespace edgetrack::data {

struct Pose3 {
  double x = 0.0, y = 0.0, z = 0.0;           // m
  double roll = 0.0, pitch = 0.0, yaw = 0.0;  // rad

  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(x, y, z);
    return T;
  }
};

}  // namespace edgetrack::data
