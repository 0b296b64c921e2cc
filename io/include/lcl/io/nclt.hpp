#pragma once
/// @file nclt.hpp
/// NCLT's attitude convention. The ground truth CSV stores `roll, pitch, yaw` (rad) of the body
/// (x forward, y right, z down) in a world frame x north / y east / z down, composed as
/// `R_world_body = Rz(yaw) * Ry(pitch) * Rx(roll)`.

#include "lcl/core/so3.hpp"

namespace lcl::io {

/// `Rz(yaw) * Ry(pitch) * Rx(roll)` (rad).
SO3 ncltRotation(double roll, double pitch, double yaw);

/// Roll, pitch, yaw (rad) with `ncltRotation(r, p, y) == R`; pitch in [-pi/2, pi/2].
Vector3 ncltRollPitchYaw(const SO3& R);

}  // namespace lcl::io
