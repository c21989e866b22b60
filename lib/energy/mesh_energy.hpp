#pragma once
// E_CODT and its gradient over a whole Bézier mesh, parallel over elements with OpenMP.
#include <vector>

#include "energy/element_basis.hpp"
#include "mesh/bezier_mesh.hpp"
#include "sizing/sizing_field.hpp"

namespace codt::energy {

/// Sum of codt_energy over the elements of a fixed connectivity. Deterministic: every element writes
/// its energy and local gradient to its own slot, then the energy is summed in element order and each
/// control point's gradient gathered from its (element, local index) list in a fixed order, so any
/// thread count gives bitwise the same result.
class MeshEnergy {
 public:
  /// Keeps the connectivity (and the gather lists built from it); control points are passed per call.
  MeshEnergy(const mesh::BezierMesh& mesh, ElementBasis basis);

  /// E_CODT of the mesh with the given control points (num_control_points × dim).
  double energy(const std::vector<double>& control_points, const sizing::SizingField* sizing, int threads);
  /// E_CODT and its gradient (num_control_points × dim) — Eq. (13) / (24) summed over elements.
  double energy_gradient(const std::vector<double>& control_points, const sizing::SizingField* sizing, int threads,
                         std::vector<double>& gradient);

  const ElementBasis& basis() const { return basis_; }
  int num_elements() const { return num_elements_; }

 private:
  double evaluate(const std::vector<double>& control_points, const sizing::SizingField* sizing, int threads,
                  std::vector<double>* gradient);

  ElementBasis basis_;
  int dim_;
  int num_elements_;
  int num_control_points_;
  std::vector<int> elements_;
  std::vector<int> gather_offsets_;  ///< per control point, into gather_slots_
  std::vector<int> gather_slots_;    ///< element * nctrl + local index, ascending per control point
  std::vector<double> element_energy_;
  std::vector<double> element_gradient_;
};

}  // namespace codt::energy
