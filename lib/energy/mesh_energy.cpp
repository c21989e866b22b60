#include "energy/mesh_energy.hpp"

#include "core/verify.hpp"
#include "energy/codt_energy.hpp"

namespace codt::energy {

MeshEnergy::MeshEnergy(const mesh::BezierMesh& mesh, ElementBasis basis)
    : basis_(std::move(basis)),
      dim_(mesh.dim),
      num_elements_(mesh.num_elements()),
      num_control_points_(mesh.num_control_points()),
      elements_(mesh.elements) {
  CODT_VERIFY(basis_.dim == mesh.dim && basis_.order == mesh.order,
              "element basis (d=" << basis_.dim << ", n=" << basis_.order << ") does not match the mesh (d=" << mesh.dim
                                  << ", n=" << mesh.order << ")");
  const int nctrl = basis_.nctrl;
  gather_offsets_.assign(num_control_points_ + 1, 0);
  for (int id : elements_) ++gather_offsets_[id + 1];
  for (int p = 0; p < num_control_points_; ++p) gather_offsets_[p + 1] += gather_offsets_[p];
  gather_slots_.resize(elements_.size());
  std::vector<int> fill(gather_offsets_.begin(), gather_offsets_.end() - 1);
  for (int slot = 0; slot < static_cast<int>(elements_.size()); ++slot) gather_slots_[fill[elements_[slot]]++] = slot;
  element_energy_.resize(num_elements_);
  element_gradient_.resize(static_cast<size_t>(num_elements_) * nctrl * dim_);
}

double MeshEnergy::energy(const std::vector<double>& control_points, const sizing::SizingField* sizing, int threads) {
  return evaluate(control_points, sizing, threads, nullptr);
}

double MeshEnergy::energy_gradient(const std::vector<double>& control_points, const sizing::SizingField* sizing,
                                   int threads, std::vector<double>& gradient) {
  return evaluate(control_points, sizing, threads, &gradient);
}

double MeshEnergy::evaluate(const std::vector<double>& control_points, const sizing::SizingField* sizing, int threads,
                            std::vector<double>* gradient) {
  CODT_VERIFY(static_cast<int>(control_points.size()) == num_control_points_ * dim_,
              "expected " << num_control_points_ * dim_ << " control point coordinates, got " << control_points.size());
  const int nctrl = basis_.nctrl, d = dim_;
  if (gradient) gradient->resize(control_points.size());
#pragma omp parallel num_threads(threads)
  {
    std::vector<double> local(nctrl * d);
#pragma omp for schedule(static)
    for (int e = 0; e < num_elements_; ++e) {
      const int* ids = &elements_[static_cast<size_t>(e) * nctrl];
      for (int a = 0; a < nctrl; ++a)
        for (int r = 0; r < d; ++r) local[a * d + r] = control_points[ids[a] * d + r];
      element_energy_[e] = gradient ? codt_energy_gradient(basis_, local.data(), sizing,
                                                           &element_gradient_[static_cast<size_t>(e) * nctrl * d])
                                    : codt_energy(basis_, local.data(), sizing);
    }
    if (gradient) {  // the loop above ends with an implicit barrier
#pragma omp for schedule(static)
      for (int p = 0; p < num_control_points_; ++p)
        for (int r = 0; r < d; ++r) {
          double sum = 0.0;
          for (int k = gather_offsets_[p]; k < gather_offsets_[p + 1]; ++k) sum += element_gradient_[static_cast<size_t>(gather_slots_[k]) * d + r];
          (*gradient)[p * d + r] = sum;
        }
    }
  }
  double total = 0.0;
  for (double e : element_energy_) total += e;  // fixed order: the same sum for any thread count
  return total;
}

}  // namespace codt::energy
