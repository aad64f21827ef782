#include "Strain.h"

namespace strainmorph
{
StrainField quadratureStrains(const ReferenceGeometry& geometry, const Points& V)
{
  StrainField strains(static_cast<Eigen::Index>(geometry.points.size()), 3);
  for (Eigen::Index c = 0; c < geometry.cells.rows(); ++c)
  {
    for (int p = geometry.firstPoint[c]; p < geometry.firstPoint[c + 1]; ++p)
    {
      strains.row(p) =
        greenLagrangeStrain(deformationGradient(geometry, V, c, geometry.points[p])).transpose();
    }
  }
  return strains;
}

StrainField cellStrains(const ReferenceGeometry& geometry, const Points& V)
{
  StrainField strains(geometry.cells.rows(), 3);
  for (Eigen::Index c = 0; c < geometry.cells.rows(); ++c)
  {
    StrainVector sum = StrainVector::Zero();
    double area = 0.0;
    for (int p = geometry.firstPoint[c]; p < geometry.firstPoint[c + 1]; ++p)
    {
      const QuadraturePoint& q = geometry.points[p];
      sum += q.weight * greenLagrangeStrain(deformationGradient(geometry, V, c, q));
      area += q.weight;
    }
    strains.row(c) = (sum / area).transpose();
  }
  return strains;
}
} // namespace strainmorph
