#pragma once
// Which scalar is taken from an error pose E (evo's PoseRelation): the norm of its translation,
// the angle of its rotation in degrees, or the Frobenius distance of the 4x4 matrix to identity.

#include <string>

#include "hgi/geometry/se3.h"

namespace hgi::eval {

enum class PoseRelation { kTranslationPart, kRotationAngleDeg, kFullTransformation };

/// "trans", "rot" or "full" (evo's trans_part, angle_deg and full are accepted too).
PoseRelation ParsePoseRelation(const std::string& name);
std::string ToString(PoseRelation relation);
/// Unit of the error values, for printing: "m", "deg" or "" (dimensionless).
std::string UnitOf(PoseRelation relation);

/// Rotation angle of q in radians, in [0, pi]; accurate near 0, unlike acos of the trace.
double RotationAngle(const Eigen::Quaterniond& q);

/// The scalar error of an error pose E.
double PoseError(const geometry::SE3& E, PoseRelation relation);

}  // namespace hgi::eval
