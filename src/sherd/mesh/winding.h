#pragma once

#include <vector>

#include "sherd/base/vec3.h"
#include "sherd/mesh/mesh.h"
#include "sherd/mesh/raycast.h"

namespace sherd {

//! Signed solid angle of triangle abc seen from the origin (van Oosterom and
//! Strackee 1983): positive when abc runs counter-clockwise seen from there.
double triangle_solid_angle(const Vec3& a, const Vec3& b, const Vec3& c);

//! The generalized winding number of a triangle soup (Jacobson et al. 2013):
//! the signed solid angle its triangles subtend at q, over 4π. About 1 inside
//! and 0 outside, and still so across holes, gaps, duplicate or non-manifold
//! triangles and several overlapping parts, so "inside" is w(q) > 1/2.
//! Evaluated by Barill et al.'s (2018) tree: a cluster far from q (farther
//! than beta times its radius) counts as one dipole, its area-weighted normal
//! at its centroid; near ones triangle by triangle. First order only (Barill
//! et al. add two more terms): within a few hundredths of the exact value,
//! which is plenty to tell 1 from 0.
class WindingNumber {
 public:
  explicit WindingNumber(const TriMesh& soup, double beta = 2.0);
  //! The winding number at q.
  double operator()(const Vec3& q) const;
  //! The same, summed over every triangle (the reference for tests).
  static double brute_force(const TriMesh& soup, const Vec3& q);

 private:
  struct Cluster {
    Vec3 centre;        //!< area-weighted centroid
    Vec3 normal;        //!< sum of area-weighted normals (half cross products)
    double area = 0;    //!< mm²
    double radius = 0;  //!< to the box's farthest corner: every point of the cluster is this close
  };
  Cluster fit(std::uint32_t node);
  Bvh bvh_;
  std::vector<Cluster> clusters_;  //!< one per bvh node
  double beta_;
};

}  // namespace sherd
