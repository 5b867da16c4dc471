#pragma once
// Umeyama's least-squares alignment of an estimated trajectory onto a reference (S. Umeyama,
// "Least-squares estimation of transformation parameters between two point patterns", PAMI
// 1991), with the conventions of evo's geometry.umeyama_alignment: population covariance, the
// reflection fix of eq. 43, and scale from eq. 42.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hgi/geometry/se3.h"
#include "hgi/io/trajectory.h"

namespace hgi::eval {

/// kScale is evo's `--correct_scale` without `--align`: only the Umeyama scale is applied.
enum class AlignmentMode { kNone, kSe3, kSim3, kScale };

/// "none", "se3", "sim3" or "scale".
AlignmentMode ParseAlignmentMode(const std::string& name);
std::string ToString(AlignmentMode mode);

/// The similarity S minimising sum |dst_i - S * src_i|^2 (scale fixed to 1 unless with_scale).
/// Throws InputError when the sizes differ, fewer than 2 points are given or the points are
/// degenerate (covariance of rank below 2, as evo checks).
geometry::Sim3 Umeyama(const std::vector<Eigen::Vector3d>& src,
                       const std::vector<Eigen::Vector3d>& dst, bool with_scale);

/// The transform that aligns `estimate` onto `reference` (paired pose by pose) in the given
/// mode, using the first `n_to_align` pairs (all when negative, as evo's --n_to_align -1).
geometry::Sim3 ComputeAlignment(const io::Trajectory& reference, const io::Trajectory& estimate,
                                AlignmentMode mode, int n_to_align = -1);

/// Applies S to every camera-to-world pose: rotation composed, position mapped.
io::Trajectory ApplyAlignment(const geometry::Sim3& S, const io::Trajectory& trajectory);

}  // namespace hgi::eval
