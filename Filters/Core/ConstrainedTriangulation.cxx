#include "ConstrainedTriangulation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/property_map.h>
#include <CGAL/spatial_sort.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <list>
#include <numeric>
#include <set>

namespace strainmorph
{
namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<int, Kernel>;
/// Face info: nesting depth, the number of constraints crossed from the outside (-1 = unvisited).
using FaceInfoBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceInfoBase>;
using DataStructure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Triangulation = CGAL::Constrained_Delaunay_triangulation_2<Kernel, DataStructure,
  CGAL::No_constraint_intersection_requiring_constructions_tag>;
/// Crossing constraints allowed: CGAL splits them at their (rounded) intersection points.
using CrossingTriangulation =
  CGAL::Constrained_Delaunay_triangulation_2<Kernel, DataStructure, CGAL::Exact_predicates_tag>;

/// Inserts the points V into triangulation in a spatial order (CGAL's spatial_sort: a Hilbert
/// order on a fixed shuffle, as its range insertion does), each located from the last. In the
/// order given (boundaries walked in order, then lattice rows), most of the time went to the
/// flips that restore the Delaunay property: 1,000-point stars meshed 17 % faster in this order,
/// 3 % with the hints alone. Returns each point's vertex; a point given twice keeps the smaller
/// id as its info.
template <class T>
std::vector<typename T::Vertex_handle> insertSpatially(T& triangulation, const Points& V)
{
  std::vector<Kernel::Point_2> points;
  points.reserve(static_cast<size_t>(V.rows()));
  for (Eigen::Index v = 0; v < V.rows(); ++v)
  {
    points.emplace_back(V(v, 0), V(v, 1));
  }
  std::vector<std::size_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  const std::vector<Kernel::Point_2>& sorted = points;
  const CGAL::Spatial_sort_traits_adapter_2<Kernel,
    CGAL::Pointer_property_map<Kernel::Point_2>::const_type>
    sortTraits(CGAL::make_property_map(sorted), Kernel());
  CGAL::spatial_sort(order.begin(), order.end(), sortTraits);
  std::vector<typename T::Vertex_handle> handles(points.size());
  typename T::Face_handle hint;
  for (const std::size_t v : order)
  {
    const auto before = triangulation.number_of_vertices();
    const auto vertex = triangulation.insert(points[v], hint);
    const bool repeated = triangulation.number_of_vertices() == before;
    vertex->info() = repeated ? std::min(vertex->info(), static_cast<int>(v)) : static_cast<int>(v);
    handles[v] = vertex;
    hint = vertex->face();
  }
  return handles;
}

/// Flood-fills nesting depths: faces reachable without crossing a bounding constraint (an
/// edge between vertices whose ids are in bounding) share a depth.
void markDepths(Triangulation& triangulation, const std::set<std::pair<int, int>>& bounding)
{
  for (auto face : triangulation.all_face_handles())
  {
    face->info() = -1;
  }
  using Face = Triangulation::Face_handle;
  std::list<Face> frontier{ triangulation.infinite_face() };
  int depth = 0;
  while (!frontier.empty())
  {
    std::list<Face> next;
    while (!frontier.empty())
    {
      std::list<Face> queue{ frontier.front() };
      frontier.pop_front();
      while (!queue.empty())
      {
        const auto face = queue.front();
        queue.pop_front();
        if (face->info() != -1)
        {
          continue;
        }
        face->info() = depth;
        for (int i = 0; i < 3; ++i)
        {
          const auto neighbour = face->neighbor(i);
          if (neighbour->info() != -1)
          {
            continue;
          }
          const int a = face->vertex(Triangulation::ccw(i))->info();
          const int b = face->vertex(Triangulation::cw(i))->info();
          const bool crossesBoundary = triangulation.is_constrained({ face, i }) &&
            bounding.count({ std::min(a, b), std::max(a, b) });
          (crossesBoundary ? next : queue).push_back(neighbour);
        }
      }
    }
    frontier.swap(next);
    ++depth;
  }
}

/// The triangles inside the domain: odd depth.
Triangles domainTriangles(Triangulation& triangulation, const std::set<std::pair<int, int>>& bounding)
{
  markDepths(triangulation, bounding);
  std::vector<Eigen::Vector3i> kept;
  for (auto face : triangulation.finite_face_handles())
  {
    if (face->info() % 2 == 1)
    {
      kept.emplace_back(face->vertex(0)->info(), face->vertex(1)->info(), face->vertex(2)->info());
    }
  }
  Triangles triangles(static_cast<Eigen::Index>(kept.size()), 3);
  for (size_t t = 0; t < kept.size(); ++t)
  {
    triangles.row(static_cast<Eigen::Index>(t)) = kept[t].transpose();
  }
  return triangles;
}
} // namespace

Triangles constrainedDelaunay(
  const Points& V, const std::vector<std::pair<int, int>>& constraints, size_t boundingCount)
{
  Triangulation triangulation;
  const std::vector<Triangulation::Vertex_handle> handles = insertSpatially(triangulation, V);
  std::set<std::pair<int, int>> bounding;
  for (size_t c = 0; c < constraints.size(); ++c)
  {
    const auto [a, b] = constraints[c];
    triangulation.insert_constraint(handles[a], handles[b]);
    if (c < boundingCount)
    {
      bounding.emplace(std::min(a, b), std::max(a, b));
    }
  }
  return domainTriangles(triangulation, bounding);
}

Triangles overlayTriangulation(Points& V, const std::vector<std::pair<int, int>>& constraints)
{
  CrossingTriangulation triangulation;
  const std::vector<CrossingTriangulation::Vertex_handle> handles = insertSpatially(triangulation, V);
  const std::set<CrossingTriangulation::Vertex_handle> inserted(handles.begin(), handles.end());
  for (const auto& [a, b] : constraints)
  {
    triangulation.insert_constraint(handles[a], handles[b]);
  }
  std::vector<Eigen::Vector2d> crossings;
  for (auto vertex : triangulation.finite_vertex_handles())
  {
    if (!inserted.count(vertex))
    {
      vertex->info() = static_cast<int>(V.rows() + static_cast<Eigen::Index>(crossings.size()));
      crossings.emplace_back(vertex->point().x(), vertex->point().y());
    }
  }
  V.conservativeResize(V.rows() + static_cast<Eigen::Index>(crossings.size()), 2);
  for (size_t k = 0; k < crossings.size(); ++k)
  {
    V.row(V.rows() - static_cast<Eigen::Index>(crossings.size() - k)) = crossings[k].transpose();
  }
  Triangles triangles(static_cast<Eigen::Index>(triangulation.number_of_faces()), 3);
  Eigen::Index t = 0;
  for (auto face : triangulation.finite_face_handles())
  {
    triangles.row(t++) << face->vertex(0)->info(), face->vertex(1)->info(), face->vertex(2)->info();
  }
  return triangles;
}
} // namespace strainmorph
