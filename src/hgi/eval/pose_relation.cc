#include "hgi/eval/pose_relation.h"

#include <cmath>

#include "hgi/util/error.h"

namespace hgi::eval {

PoseRelation ParsePoseRelation(const std::string& name) {
  if (name == "trans" || name == "trans_part") return PoseRelation::kTranslationPart;
  if (name == "rot" || name == "angle_deg") return PoseRelation::kRotationAngleDeg;
  if (name == "full") return PoseRelation::kFullTransformation;
  throw InputError("", "unknown pose relation '" + name + "' (expected trans, rot or full)");
}

std::string ToString(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
      return "translation part";
    case PoseRelation::kRotationAngleDeg:
      return "rotation angle";
    case PoseRelation::kFullTransformation:
      return "full transformation";
  }
  return "unknown";
}

std::string UnitOf(PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
      return "m";
    case PoseRelation::kRotationAngleDeg:
      return "deg";
    case PoseRelation::kFullTransformation:
      return "";
  }
  return "";
}

double RotationAngle(const Eigen::Quaterniond& q) {
  // |w| picks the short way round: q and -q are the same rotation.
  return 2.0 * std::atan2(q.vec().norm(), std::abs(q.w()));
}

double PoseError(const geometry::SE3& E, PoseRelation relation) {
  switch (relation) {
    case PoseRelation::kTranslationPart:
      return E.translation().norm();
    case PoseRelation::kRotationAngleDeg:
      return RotationAngle(E.rotation()) * 180.0 / M_PI;
    case PoseRelation::kFullTransformation:
      return (E.matrix() - Eigen::Matrix4d::Identity()).norm();
  }
  return 0;
}

}  // namespace hgi::eval
