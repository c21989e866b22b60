#pragma once
// Flips that remove the slivers the perturbation left, once the last stage's connectivity is final
// (the energy no longer needs it Delaunay): 2-3 flips through a sliver's inner faces and 3-2 flips
// removing its inner edges of degree 3, each kept when it raises the least dihedral angle of the
// tetrahedra it replaces (the topological improvement of Klingner and Shewchuk 2007, its two
// smallest moves). The boundary faces stay as they are.
#include <vector>

#include "domain/domain.hpp"
#include "mesh/proxy_delaunay.hpp"

namespace codt::optimize {

struct FlipStats {
  int slivers_before = 0;  ///< tetrahedra whose least dihedral angle is below the target
  int slivers_after = 0;
  int flips = 0;
};

/// Flips around every tetrahedron whose least dihedral angle is below `target_deg`, worst first, over a
/// few passes: a flip is taken when its new tetrahedra are positively oriented at `vertices`, tile the
/// ones they replace, no more of them than of those have two boundary faces (a curved map with two faces
/// on a smooth boundary cannot be valid along their common edge), and their least
/// dihedral angle is larger than that of the replaced ones (the best of the candidate flips). Updates
/// proxy.simplices and face_simplex (proxy.delaunay stays: the connectivity is no longer Delaunay). 3D only.
FlipStats flip_slivers(mesh::RestrictedDelaunay& proxy, const std::vector<double>& vertices, double target_deg);

/// Removes each flat cap (a tetrahedron with three boundary faces, its apex, the vertex those share,
/// within a fifth of its fourth face's longest edge of that face's triangle) whose apex is on no input
/// crease or corner sharper than `sharp_angle_deg`, when the tetrahedron on its fourth face has at most
/// one boundary face, counting those this gives it. A flat cap cannot be curved validly: on a smooth
/// part of the boundary its faces are tangent to it, or, when its apex is just off the fourth face's
/// triangle, they fold the boundary over; one whose four vertices the end puts on a plane of the domain
/// is not even positive. Its fourth face, curved onto the domain, takes its place. An apex in no other
/// tetrahedron goes too (a vertex of three faces becomes one face); one in others stays, its boundary
/// no longer pinched there (none of them holds the cap's three faces at it). `vertices`,
/// proxy.simplices, boundary_faces, face_simplex and delaunay are renumbered; returns, per previous
/// vertex, its new id (-1: removed). 3D only.
std::vector<int> remove_flat_caps(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                                  double sharp_angle_deg);

/// Removes each flat sliver with two boundary faces that the two-face flips and splits left: its least
/// dihedral angle is under `below_deg`, its boundary edge (the faces' common one) and its inner edge
/// cross, nearer than a fifth of the longer one (the surface is as flat there as the sliver), when the boundary edge is on no input crease or corner
/// sharper than `sharp_angle_deg`, the inner edge on no boundary face, and each tetrahedron on its two
/// inner faces has no boundary face before and can be curved onto the domain with its new one. Its two
/// faces meet tangent to the boundary along that edge, so no curved map of it is valid; without it the
/// inner faces take their place (a flip of that boundary edge, no vertex added or removed).
/// proxy.simplices, boundary_faces and face_simplex are updated; returns the slivers removed. 3D only.
int remove_flat_two_face_slivers(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, const std::vector<double>& vertices,
                                 double sharp_angle_deg, double below_deg);

/// Collapses the shortest edge of each tetrahedron whose least dihedral angle is below `target_deg` and
/// whose shortest edge is under a quarter of its longest (a needle or a wedge, which neither a flip nor a
/// small move mends), worst first: one end goes, merged into the other, which stays where it is. The end
/// that goes is inside, or on the boundary away from the input's creases and corners sharper than
/// `sharp_angle_deg` (a mesh's jagged patch of a coarse input is no crease) when the edge is a boundary
/// edge. A
/// collapse is taken when it keeps the topology (the link condition of Dey et al. 1999: the links of the
/// two ends share only the edge's link, the outside joined to a virtual vertex), leaves every
/// tetrahedron positive, no more of them with two boundary faces and all curvable onto the domain (as the
/// two-face splits), and raises the least dihedral angle of the tetrahedra around the end that goes.
/// All of it is judged where the boundary interpolation will put the vertices: with `onto_domain` (a
/// curved end), those on the boundary at their closest points of the domain (two that land close
/// together make the needle); else (a linear end, which leaves them where they are) where they are.
/// `vertices`, proxy.simplices, boundary_faces, face_simplex and delaunay are renumbered; returns, per
/// previous vertex, its new id (-1: removed). 3D only.
std::vector<int> collapse_short_edges(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                                      double sharp_angle_deg, double target_deg, bool onto_domain = true);

struct TwoFaceRemoval {
  int flips = 0;   ///< removed by a flip, without a vertex
  int splits = 0;  ///< removed by a split, with one
};

/// Removes the tetrahedra with more than one boundary face, whose curved maps cannot be valid where
/// their faces meet on a smooth part of the boundary (both faces tangent to it there, det J = 0): the
/// caps (three) first, then those with two whose common edge is not on an input crease sharper than
/// `sharp_angle_deg`, by the length of that edge, longest first. Each goes by a flip around it (2-3
/// through a face, 3-2 of an edge) that leaves fewer such tetrahedra, when there is one, else by a split:
/// one with two at the midpoint of its opposite (inner) edge, every tetrahedron around that edge in two;
/// a cap at its centroid into four, each with one of its faces. A split point outside the domain, or an
/// inner edge on the boundary, is left. An edge split is taken when its new tetrahedra have a least
/// dihedral angle at least `floor_deg` or that of those they replace, a flip when at least `floor_deg`
/// (it replaces a neighbor too), and every change when its
/// parts stand over each boundary face at least twice as high as the domain lies inward of it (curved
/// onto the domain, the face would fold the part, and the repair would straighten it again). At most
/// `max_splits` splits. The new vertices are appended to `vertices`; proxy.simplices and face_simplex
/// are updated. 3D only.
TwoFaceRemoval remove_two_face_tetrahedra(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                                          double sharp_angle_deg, double floor_deg, int max_splits);

/// A point of the domain's boundary to become a vertex, and the boundary face it goes into.
struct BoundaryInsertion {
  int face = -1;
  domain::Point point{0, 0, 0};
};

/// Inserts each point as a vertex near its boundary face (where the curved boundary ends farthest from
/// the domain: a vertex there puts the surface into the mesh), into the face it lies over most inside
/// (the given one or one sharing a vertex with it): a 1-3 split of that face and of the tetrahedron
/// holding it (its barycentrics in the face's plane all at least 0.05), or a split of the edge when it
/// lies over the strip along it (the third barycentric under 0.2, down to -0.2; every tetrahedron around
/// the edge in two, both boundary faces too), the better of those taken; failing those, the same split at
/// the domain's closest point of the face's centroid or of the edge's middle. A point over a corner
/// (barycentric at least 0.8) that neither takes moves that vertex instead, when it is within a quarter
/// of the vertex's shortest edge. A place whose face an earlier one split is left. A change is taken when
/// its tetrahedra keep their orientation, have a least dihedral angle at least `floor_deg` or that of
/// those they replace, and stand high enough over their boundary faces to be curved onto the domain (as
/// the two-face splits). The new vertices are appended to `vertices`; proxy.simplices, boundary_faces and
/// face_simplex are updated. Returns the vertices inserted or moved. 3D only.
int insert_boundary_points(const domain::Domain& domain, mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                           const std::vector<BoundaryInsertion>& places, double floor_deg);

struct SmoothingSettings {
  double target_deg = 25.0;  ///< smooth the vertices of tetrahedra whose least dihedral angle is below this
  double smooth_deg = 30.0;  ///< a boundary vertex whose faces' normals differ by more, or on the input's features at this angle, is fixed
  int trials = 24;           ///< random moves tried per vertex
  double max_move = 0.3;     ///< largest move, times the shortest edge at the vertex
  unsigned seed = 1;
};

/// Then, over the connectivity as it is, random moves of the vertices of the tetrahedra still under the
/// target, each kept when every tetrahedron around the vertex stays positive and their least dihedral
/// angle rises; a boundary vertex moves on the domain boundary (projected), one on a crease or corner of
/// the mesh's boundary or of the input's stays. Returns the moves kept.
int smooth_slivers(const domain::Domain& domain, const mesh::RestrictedDelaunay& proxy, std::vector<double>& vertices,
                   const SmoothingSettings& settings);

}  // namespace codt::optimize
