// Friction-cone generators of a polygonal contact (the μ columns of eq. (19)).
//
// A surface contact is a convex polygon in its contact frame (z = normal from the environment
// into the robot). At each polygon vertex the force is a non-negative combination of the edges
// of a linearised (pyramidal, inscribed) friction cone. Non-negative coefficients λ ≥ 0 then
// encode unilaterality, friction (eqs. 9-10) and the CoP-in-polygon condition (eq. 11) at once.
#pragma once

#include <Eigen/Core>
#include <vector>

namespace corniche::wholebody {

/// Number of edges of the linearised friction cone at each contact vertex.
inline constexpr int kConeEdges = 4;

/// Fills `W` (6 x kConeEdges*n_vertices) with the unit-coefficient wrenches, expressed in the
/// contact frame at its origin as (force; moment), of each cone edge at each vertex.
/// `vertices` (2 x n_vertices) are polygon corners in the contact frame's xy plane (m);
/// `mu` > 0 is the friction coefficient. Column 4k+j is edge j at vertex k.
void contact_generators(const Eigen::Ref<const Eigen::Matrix2Xd>& vertices, double mu,
                        Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> W);

/// Same for a point contact (one vertex at the frame origin): W is 6 x kConeEdges.
void point_contact_generators(double mu, Eigen::Ref<Eigen::Matrix<double, 6, Eigen::Dynamic>> W);

/// True if the contact-frame wrench w = (f; m) about the frame origin lies in the polygon
/// contact's wrench cone (friction pyramid at μ and CoP inside the polygon) up to `tol`
/// (relative to f_z). Independent of the generators: used to count friction violations.
bool wrench_in_contact_cone(const Eigen::Matrix<double, 6, 1>& w,
                            const Eigen::Ref<const Eigen::Matrix2Xd>& vertices, double mu,
                            double tol = 1e-6);

}  // namespace corniche::wholebody
