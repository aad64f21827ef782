#include "ConstrainedTriangulation.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <list>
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

/// Inserts the points V from row first on into triangulation in their order, each located from
/// the last: the next point given is usually near it (boundaries are walked in order, lattices
/// by rows). handles (those of the rows before first given) receives each point's vertex; a
/// point given twice keeps its first id as its info. (Located
/// from the last, the 1,000-point stars mesh 3 % faster than located afresh. CGAL's spatial
/// sort, which its range insertion uses, meshed them 14 % faster still, but it breaks the ties
/// between cocircular points otherwise; on the letters, random shapes and other glyphs its
/// meshes were no better and their morphs took about 20 % longer, so it is not used.)
template <class T>
void insertInOrder(T& triangulation, const Points& V, Eigen::Index first,
  std::vector<typename T::Vertex_handle>& handles)
{
  handles.resize(static_cast<size_t>(V.rows()));
  typename T::Face_handle hint = first > 0 ? handles[first - 1]->face() : typename T::Face_handle();
  for (Eigen::Index v = first; v < V.rows(); ++v)
  {
    const auto before = triangulation.number_of_vertices();
    handles[v] = triangulation.insert(Kernel::Point_2(V(v, 0), V(v, 1)), hint);
    if (triangulation.number_of_vertices() > before)
    {
      handles[v]->info() = static_cast<int>(v); // a point given again keeps its first id
    }
    hint = handles[v]->face();
  }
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

struct GrowingTriangulation::State
{
  Triangulation triangulation;
  std::vector<Triangulation::Vertex_handle> handles;
  std::set<std::pair<int, int>> bounding;
};

GrowingTriangulation::GrowingTriangulation(
  const Points& V, const std::vector<std::pair<int, int>>& constraints, size_t boundingCount)
  : state(std::make_unique<State>())
{
  insertInOrder(state->triangulation, V, 0, state->handles);
  for (size_t c = 0; c < constraints.size(); ++c)
  {
    const auto [a, b] = constraints[c];
    state->triangulation.insert_constraint(state->handles[a], state->handles[b]);
    if (c < boundingCount)
    {
      state->bounding.emplace(std::min(a, b), std::max(a, b));
    }
  }
}

GrowingTriangulation::~GrowingTriangulation() = default;

void GrowingTriangulation::insert(const Points& V)
{
  insertInOrder(state->triangulation, V, static_cast<Eigen::Index>(state->handles.size()), state->handles);
}

Triangles GrowingTriangulation::triangles()
{
  return domainTriangles(state->triangulation, state->bounding);
}

Triangles constrainedDelaunay(
  const Points& V, const std::vector<std::pair<int, int>>& constraints, size_t boundingCount)
{
  return GrowingTriangulation(V, constraints, boundingCount).triangles();
}

Triangles overlayTriangulation(Points& V, const std::vector<std::pair<int, int>>& constraints)
{
  CrossingTriangulation triangulation;
  std::vector<CrossingTriangulation::Vertex_handle> handles;
  insertInOrder(triangulation, V, 0, handles);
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
