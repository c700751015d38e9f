#pragma once
// A handle after posing: what the deformer needs each frame (rig/pose.h's poseRig makes them).

#include <Eigen/Core>

namespace posemls {

struct PosedHandle {
  Eigen::Vector3f head = Eigen::Vector3f::Zero();          ///< posed head (a point's posed position)
  Eigen::Vector3f tail = Eigen::Vector3f::Zero();          ///< posed tail (equal to head for a point)
  Eigen::Matrix3f linear = Eigen::Matrix3f::Identity();    ///< linear part of the global transform
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();  ///< its rotation (polar decomposition)
};

}  // namespace posemls
