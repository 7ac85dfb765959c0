/*=========================================================================
 *
 *  Copyright NumFOCUS
 *
 *  Licensed under the Apache License, Version 2.0 (the "License");
 *  you may not use this file except in compliance with the License.
 *  You may obtain a copy of the License at
 *
 *         https://www.apache.org/licenses/LICENSE-2.0.txt
 *
 *  Unless required by applicable law or agreed to in writing, software
 *  distributed under the License is distributed on an "AS IS" BASIS,
 *  WITHOUT WARRANTIES OR CONDITIONS OF ANY KIND, either express or implied.
 *  See the License for the specific language governing permissions and
 *  limitations under the License.
 *
 *=========================================================================*/

// Geometry layer: the Freudenthal grid, the exact predicates, the swept-region classification and the
// marching-simplex table.

#include "itkSimplicialGrid.h"
#include "itkSimplicialGridIsoContour.h"
#include "itkSimplicialGridSweptRegion.h"
#include "itkTSurfacesSystemInformation.h"

#include "gtest/gtest.h"

#include <cmath>
#include <random>
#include <set>

namespace
{
using Grid2 = itk::SimplicialGrid<2>;
using Grid3 = itk::SimplicialGrid<3>;

template <unsigned int D>
itk::SimplicialGrid<D>
MakeUnitGrid(std::uint64_t verticesPerAxis)
{
  itk::SimplicialGrid<D>                     grid;
  typename itk::SimplicialGrid<D>::PointType origin;
  origin.Fill(0.0);
  typename itk::SimplicialGrid<D>::DirectionType direction;
  direction.SetIdentity();
  typename itk::SimplicialGrid<D>::VectorType cell;
  cell.Fill(1.0);
  std::array<std::uint64_t, D> counts{};
  counts.fill(verticesPerAxis);
  grid.SetGeometry(origin, direction, cell, counts);
  return grid;
}

/** Barycentric coordinates of a point in a simplex given by D + 1 vertices (double). */
template <unsigned int D>
bool
InsideSimplex(const std::array<std::array<double, D>, D + 1> & vertices, const std::array<double, D> & point)
{
  // Solve point = v0 + sum_k lambda_k (v_k - v0) by Cramer's rule on the small system.
  double matrix[3][3] = {};
  double rhs[3] = {};
  for (unsigned int row = 0; row < D; ++row)
  {
    for (unsigned int k = 0; k < D; ++k)
    {
      matrix[row][k] = vertices[k + 1][row] - vertices[0][row];
    }
    rhs[row] = point[row] - vertices[0][row];
  }
  auto determinant = [](double m[3][3]) {
    if (D == 2)
    {
      return m[0][0] * m[1][1] - m[0][1] * m[1][0];
    }
    return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
           m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  };
  const double whole = determinant(matrix);
  double       sum = 0.0;
  for (unsigned int k = 0; k < D; ++k)
  {
    double replaced[3][3];
    for (unsigned int r = 0; r < 3; ++r)
    {
      for (unsigned int c = 0; c < 3; ++c)
      {
        replaced[r][c] = (c == k) ? rhs[r] : matrix[r][c];
      }
    }
    const double lambda = determinant(replaced) / whole;
    if (lambda < 0.0)
    {
      return false;
    }
    sum += lambda;
  }
  return sum <= 1.0;
}

template <unsigned int D>
void
ExpectSimplicesTileTheCube()
{
  using GridType = itk::SimplicialGrid<D>;
  const GridType                   grid = MakeUnitGrid<D>(4);
  typename GridType::GridIndexType corner{};
  corner.fill(1);
  std::mt19937                           random(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  double                                 volume = 0.0;
  for (unsigned int p = 0; p < GridType::SimplicesPerCube; ++p)
  {
    const auto vertices = grid.SimplexVerticesOf(grid.SimplexKeyOf(corner, p));
    EXPECT_EQ(vertices[0], corner);
    typename GridType::GridIndexType far = corner;
    for (auto & c : far)
    {
      ++c;
    }
    EXPECT_EQ(vertices[D], far) << "every simplex runs along the cube's main diagonal";
    volume += 1.0 / (D == 2 ? 2.0 : 6.0);
  }
  EXPECT_DOUBLE_EQ(volume, 1.0);
  for (int sample = 0; sample < 20000; ++sample)
  {
    std::array<double, D> point{};
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      point[axis] = corner[axis] + unit(random);
    }
    unsigned int containing = 0;
    unsigned int containingPermutation = 0;
    for (unsigned int p = 0; p < GridType::SimplicesPerCube; ++p)
    {
      const auto                               vertices = grid.SimplexVerticesOf(grid.SimplexKeyOf(corner, p));
      std::array<std::array<double, D>, D + 1> coordinates{};
      for (unsigned int v = 0; v <= D; ++v)
      {
        coordinates[v] = GridType::ToGridPoint(vertices[v]);
      }
      if (InsideSimplex<D>(coordinates, point))
      {
        ++containing;
        containingPermutation = p;
      }
    }
    ASSERT_EQ(containing, 1u) << "a random point lies in exactly one simplex of its cube";
    typename GridType::SimplexKey located = 0;
    ASSERT_TRUE(grid.LocateSimplex(point, located));
    EXPECT_EQ(located, grid.SimplexKeyOf(corner, containingPermutation));
  }
}

template <unsigned int D>
void
ExpectVertexNeighbourhood(unsigned int expectedEdges, unsigned int expectedSimplices)
{
  using GridType = itk::SimplicialGrid<D>;
  const GridType                   grid = MakeUnitGrid<D>(5);
  typename GridType::GridIndexType vertex{};
  vertex.fill(2);
  EXPECT_EQ(GridType::NeighbourOffsets().size(), expectedEdges);
  std::vector<typename GridType::SimplexKey> around;
  grid.SimplicesAroundVertex(vertex, around);
  ASSERT_EQ(around.size(), expectedSimplices);
  EXPECT_EQ(GridType::SimplicesPerVertex, expectedSimplices);
  // The edges of the simplices around the vertex are exactly its neighbour offsets.
  std::set<typename GridType::GridIndexType> neighbours;
  for (const auto simplex : around)
  {
    const auto vertices = grid.SimplexVerticesOf(simplex);
    EXPECT_NE(std::find(vertices.begin(), vertices.end(), vertex), vertices.end());
    for (const auto & other : vertices)
    {
      if (other != vertex)
      {
        neighbours.insert(other);
      }
    }
  }
  EXPECT_EQ(neighbours.size(), expectedEdges);
  for (const auto & offset : GridType::NeighbourOffsets())
  {
    typename GridType::GridIndexType neighbour = vertex;
    for (unsigned int axis = 0; axis < D; ++axis)
    {
      neighbour[axis] += offset[axis];
    }
    EXPECT_EQ(neighbours.count(neighbour), 1u);
    // Edge keys are symmetric and decode back to the two ends.
    const auto key = grid.EdgeKeyOf(vertex, neighbour);
    EXPECT_EQ(key, grid.EdgeKeyOf(neighbour, vertex));
    const auto ends = grid.EdgeVertices(key);
    EXPECT_TRUE((ends.first == vertex && ends.second == neighbour) ||
                (ends.first == neighbour && ends.second == vertex));
  }
}
} // namespace

TEST(SimplicialGrid, TwoTrianglesTileEachSquare)
{
  EXPECT_EQ(Grid2::SimplicesPerCube, 2u);
  ExpectSimplicesTileTheCube<2>();
}

TEST(SimplicialGrid, SixTetrahedraTileEachCube)
{
  EXPECT_EQ(Grid3::SimplicesPerCube, 6u);
  ExpectSimplicesTileTheCube<3>();
}

TEST(SimplicialGrid, VertexNeighbourhood2D) { ExpectVertexNeighbourhood<2>(6, 6); }

TEST(SimplicialGrid, VertexNeighbourhood3D) { ExpectVertexNeighbourhood<3>(14, 24); }

TEST(SimplicialGrid, PhysicalMapHonoursOriginSpacingAndDirection)
{
  Grid3            grid;
  Grid3::PointType origin;
  origin[0] = 10.0;
  origin[1] = -4.0;
  origin[2] = 2.5;
  Grid3::DirectionType direction;
  const double         angle = 0.4;
  direction.SetIdentity();
  direction[0][0] = std::cos(angle);
  direction[0][1] = -std::sin(angle);
  direction[1][0] = std::sin(angle);
  direction[1][1] = std::cos(angle);
  direction[2][2] = -1.0; // a reflection: the grid is left-handed in physical space
  Grid3::VectorType spacing;
  spacing[0] = 2.0;
  spacing[1] = 2.0;
  spacing[2] = 3.0;
  Grid3::VectorType cell;
  cell[0] = 1.0;
  cell[1] = 2.0;
  cell[2] = 3.0;
  grid.SetFromImageGeometry(origin, spacing, direction, { 11, 11, 5 }, cell);
  EXPECT_EQ(grid.GetNumberOfVertices()[0], 21u);
  EXPECT_EQ(grid.GetNumberOfVertices()[1], 11u);
  EXPECT_EQ(grid.GetNumberOfVertices()[2], 5u);
  EXPECT_EQ(grid.GetHandedness(), -1);
  const Grid3::GridPointType g{ 3.0, 1.5, 2.0 };
  const Grid3::PointType     p = grid.GridToPhysical(g);
  // origin + D * (g .* h)
  const double x = 3.0 * 1.0, y = 1.5 * 2.0, z = 2.0 * 3.0;
  EXPECT_NEAR(p[0], 10.0 + std::cos(angle) * x - std::sin(angle) * y, 1e-12);
  EXPECT_NEAR(p[1], -4.0 + std::sin(angle) * x + std::cos(angle) * y, 1e-12);
  EXPECT_NEAR(p[2], 2.5 - z, 1e-12);
  const auto back = grid.PhysicalToGrid(p);
  for (unsigned int axis = 0; axis < 3; ++axis)
  {
    EXPECT_NEAR(back[axis], g[axis], 1e-12);
  }
}

// Grid to physical space and back is the identity for any invertible direction (sheared and reflected ones too)
// and any cell sizes: the inverse map is the adjugate over the determinant, every cofactor in its place.
template <unsigned int VDimension>
void
CheckRoundTripsForRandomGeometries()
{
  using Grid = itk::SimplicialGrid<VDimension>;
  std::mt19937                           random(VDimension);
  std::uniform_real_distribution<double> entry(-1.0, 1.0), size(0.3, 3.0);
  for (int trial = 0; trial < 50; ++trial)
  {
    typename Grid::DirectionType direction;
    for (unsigned int row = 0; row < VDimension; ++row)
    {
      for (unsigned int column = 0; column < VDimension; ++column)
      {
        direction[row][column] = entry(random) + (row == column ? 2.0 * (trial % 2 == 0 ? 1.0 : -1.0) : 0.0);
      }
    }
    typename Grid::VectorType cell;
    typename Grid::PointType  origin;
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      cell[axis] = size(random);
      origin[axis] = 10.0 * entry(random);
    }
    Grid grid;
    grid.SetGeometry(origin, direction, cell, std::array<std::uint64_t, VDimension>{ [] {
                       std::array<std::uint64_t, VDimension> vertices{};
                       vertices.fill(9);
                       return vertices;
                     }() });
    typename Grid::GridPointType g{};
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      g[axis] = 8.0 * (0.5 + 0.5 * entry(random));
    }
    const auto back = grid.PhysicalToGrid(grid.GridToPhysical(g));
    for (unsigned int axis = 0; axis < VDimension; ++axis)
    {
      ASSERT_NEAR(back[axis], g[axis], 1e-9) << "trial " << trial << " axis " << axis;
    }
  }
}

TEST(SimplicialGrid, PhysicalToGridInvertsGridToPhysicalForAnyDirection)
{
  CheckRoundTripsForRandomGeometries<2>();
  CheckRoundTripsForRandomGeometries<3>();
}

TEST(SimplicialGrid, BadGeometryThrows)
{
  Grid2            origin2;
  Grid2::PointType origin;
  origin.Fill(0.0);
  Grid2::DirectionType direction;
  direction.SetIdentity();
  Grid2::VectorType spacing;
  spacing.Fill(1.0);
  Grid2::VectorType zero;
  zero.Fill(0.0);
  EXPECT_THROW(origin2.SetFromImageGeometry(origin, spacing, direction, { 10, 10 }, zero), itk::ExceptionObject);
  Grid2::VectorType huge;
  huge.Fill(100.0);
  EXPECT_THROW(origin2.SetFromImageGeometry(origin, spacing, direction, { 10, 10 }, huge), itk::ExceptionObject);
  Grid2::VectorType tiny;
  tiny.Fill(1e-9);
  EXPECT_THROW(origin2.SetFromImageGeometry(origin, spacing, direction, { 1000, 1000 }, tiny), itk::ExceptionObject);
  Grid2::DirectionType singular;
  singular.Fill(0.0);
  EXPECT_THROW(origin2.SetFromImageGeometry(origin, spacing, singular, { 10, 10 }, spacing), itk::ExceptionObject);
}

// ---------------------------------------------------------------------------------------------------------
// Phase 2 classification

namespace
{
using Predicates2 = itk::SimplicialGridPredicates<2>;
using Predicates3 = itk::SimplicialGridPredicates<3>;
using Swept2 = itk::SimplicialGridSweptRegion<2>;
using Swept3 = itk::SimplicialGridSweptRegion<3>;
using P2 = std::array<double, 2>;
using P3 = std::array<double, 3>;

/** Brute force: the winding number of a closed polygon around a point by summing subtended angles. */
double
AngleWinding(const std::vector<P2> & polygon, const P2 & point)
{
  double total = 0.0;
  for (std::size_t i = 0; i < polygon.size(); ++i)
  {
    const P2 &   a = polygon[i];
    const P2 &   b = polygon[(i + 1) % polygon.size()];
    const double ax = a[0] - point[0], ay = a[1] - point[1];
    const double bx = b[0] - point[0], by = b[1] - point[1];
    total += std::atan2(ax * by - ay * bx, ax * bx + ay * by);
  }
  return total / (2.0 * M_PI);
}

/** Brute force: the winding number of a closed triangulated surface by summing solid angles. */
double
SolidAngleWinding(const std::vector<std::array<P3, 3>> & triangles, const P3 & point)
{
  double total = 0.0;
  for (const auto & triangle : triangles)
  {
    P3 a, b, c;
    for (unsigned int k = 0; k < 3; ++k)
    {
      a[k] = triangle[0][k] - point[k];
      b[k] = triangle[1][k] - point[k];
      c[k] = triangle[2][k] - point[k];
    }
    auto         norm = [](const P3 & v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
    auto         dot = [](const P3 & u, const P3 & v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
    const double triple =
      a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    const double la = norm(a), lb = norm(b), lc = norm(c);
    const double denominator = la * lb * lc + dot(a, b) * lc + dot(a, c) * lb + dot(b, c) * la;
    total += 2.0 * std::atan2(triple, denominator);
  }
  return total / (4.0 * M_PI);
}

/** The thesis's subspace of a new node: its side of L1 (through p1 and v) and of L2 (through p2 and v). */
unsigned int
Subspace(const P2 & p1, const P2 & p2, const P2 & v, const P2 & node)
{
  auto side = [&v, &node](const P2 & p) {
    return ((v[0] - p[0]) * (node[1] - p[1]) - (v[1] - p[1]) * (node[0] - p[0])) > 0.0 ? 1u : 0u;
  };
  return 2u * side(p1) + side(p2);
}

P2
Perturbed(const P2 & v)
{
  return { v[0] + 1e-7, v[1] + 1e-14 };
}

P3
Perturbed(const P3 & v)
{
  return { v[0] + 1e-6, v[1] + 1e-12, v[2] + 1e-18 };
}

std::vector<std::array<P3, 3>>
PrismFaces(const std::array<P3, 3> & oldNodes, const std::array<P3, 3> & newNodes, const std::array<bool, 3> & diagonal)
{
  std::vector<std::array<P3, 3>> faces;
  faces.push_back({ newNodes[0], newNodes[1], newNodes[2] });
  faces.push_back({ oldNodes[0], oldNodes[2], oldNodes[1] });
  for (unsigned int side = 0; side < 3; ++side)
  {
    const unsigned int next = (side + 1) % 3;
    const P3 &         a = oldNodes[side], &b = oldNodes[next], &an = newNodes[side], &bn = newNodes[next];
    if (diagonal[side])
    {
      faces.push_back({ a, b, bn });
      faces.push_back({ a, bn, an });
    }
    else
    {
      faces.push_back({ a, b, an });
      faces.push_back({ b, bn, an });
    }
  }
  return faces;
}

double
DistanceToSegment(const P2 & a, const P2 & b, const P2 & p)
{
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  const double length2 = dx * dx + dy * dy;
  double       t = length2 > 0 ? ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / length2 : 0.0;
  t = std::min(1.0, std::max(0.0, t));
  return std::hypot(a[0] + t * dx - p[0], a[1] + t * dy - p[1]);
}
} // namespace

TEST(SimplicialGridPredicates, SnappingRoundsExactlyAsLlround)
{
  // Ties, the doubles next to them, and random values over the range of grid coordinates times the resolution.
  std::vector<double> values;
  for (const double tie : { 0.5, 1.5, 2.5, 1e6 + 0.5, 4503599627370495.5 })
  {
    for (const double sign : { 1.0, -1.0 })
    {
      const double value = sign * tie;
      values.insert(values.end(), { value, std::nextafter(value, 0.0), std::nextafter(value, 2.0 * value) });
    }
  }
  values.insert(values.end(), { 0.0, -0.0, 0.49999999999999994, -0.49999999999999994 });
  std::mt19937                           random(3);
  std::uniform_real_distribution<double> anywhere(-7e7, 7e7);
  for (int i = 0; i < 100000; ++i)
  {
    values.push_back(anywhere(random));
  }
  for (const double value : values)
  {
    ASSERT_EQ(Predicates3::RoundHalfAwayFromZero(value), std::llround(value)) << std::hexfloat << value;
  }
}

TEST(SweptRegion, AllSixteenSubspaceCombinationsOfFigure4_8AgreeWithBruteForce)
{
  std::mt19937                           random(11);
  std::uniform_real_distribution<double> around(-1.0, 1.0);
  std::array<unsigned int, 16>           seen{};
  std::array<unsigned int, 16>           burned{};
  const P2                               v{ 0.0, 0.0 };
  for (int trial = 0; trial < 200000; ++trial)
  {
    const P2              p1{ around(random), around(random) };
    const P2              p2{ around(random), around(random) };
    const P2              q1{ p1[0] + around(random), p1[1] + around(random) };
    const P2              q2{ p2[0] + around(random), p2[1] + around(random) };
    const std::vector<P2> polygon{ p1, q1, q2, p2 };
    bool                  nearBoundary = false;
    for (std::size_t i = 0; i < 4; ++i)
    {
      nearBoundary = nearBoundary || DistanceToSegment(polygon[i], polygon[(i + 1) % 4], v) < 1e-6;
    }
    if (nearBoundary)
    {
      continue;
    }
    const unsigned int combination = 4 * Subspace(p1, p2, v, q1) + Subspace(p1, p2, v, q2);
    const int          expected = static_cast<int>(std::lround(AngleWinding(polygon, v)));
    const int          winding = Swept2::SegmentWinding(
      Predicates2::Snap(p1), Predicates2::Snap(p2), Predicates2::Snap(q1), Predicates2::Snap(q2), Predicates2::Snap(v));
    ASSERT_EQ(winding, expected) << "combination " << combination;
    ++seen[combination];
    burned[combination] += winding > 0 ? 1u : 0u;
  }
  for (unsigned int combination = 0; combination < 16; ++combination)
  {
    EXPECT_GT(seen[combination], 100u) << "subspace combination " << combination << " was not exercised";
  }
  // Some combinations always or never burn, the ambiguous ones do both (thesis: cases 13-16).
  unsigned int mixed = 0;
  for (unsigned int combination = 0; combination < 16; ++combination)
  {
    mixed += (burned[combination] > 0 && burned[combination] < seen[combination]) ? 1u : 0u;
  }
  EXPECT_GE(mixed, 1u);
}

TEST(SweptRegion, ForwardBurnsBackwardDoesNotTwistedBurnsOnlyTheForwardLobe)
{
  auto winding = [](P2 p1, P2 p2, P2 q1, P2 q2, P2 v) {
    return Swept2::SegmentWinding(
      Predicates2::Snap(p1), Predicates2::Snap(p2), Predicates2::Snap(q1), Predicates2::Snap(q2), Predicates2::Snap(v));
  };
  // Element (0,0) -> (2,0): burned side is +y (left), so forward is -y.
  EXPECT_EQ(winding({ 0, 0 }, { 2, 0 }, { 0, -1 }, { 2, -1 }, { 1, -0.5 }), 1);
  EXPECT_EQ(winding({ 0, 0 }, { 2, 0 }, { 0, 1 }, { 2, 1 }, { 1, 0.5 }), -1);
  EXPECT_EQ(winding({ 0, 0 }, { 2, 0 }, { 0, -1 }, { 2, -1 }, { 1, 0.5 }), 0);
  // Twisted: node 1 goes forward, node 2 backward; the crossing is at x = 1.
  EXPECT_EQ(winding({ 0, 0 }, { 2, 0 }, { 0, -1 }, { 2, 1 }, { 0.25, -0.25 }), 1);
  EXPECT_EQ(winding({ 0, 0 }, { 2, 0 }, { 0, -1 }, { 2, 1 }, { 1.75, 0.25 }), -1);
}

TEST(SweptRegion, ClosedPolygonSweepsTileExactlyEvenThroughDegenerateLatticePositions)
{
  // Sum over elements of the swept winding equals inside(new) - inside(old) at every lattice point,
  // including points on the polygon's lines: nodes sit on grid edges, as in the engine.
  std::mt19937                           random(3);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int>     step(-1, 1);
  for (int trial = 0; trial < 300; ++trial)
  {
    const unsigned int count = 5 + trial % 7;
    std::vector<P2>    oldPolygon, newPolygon;
    const double       radius = 3.0 + 2.0 * unit(random);
    for (unsigned int i = 0; i < count; ++i)
    {
      const double angle = 2.0 * M_PI * (i + 0.3 * unit(random)) / count;
      // Snap one coordinate to the lattice half of the time to create ties.
      P2 p{ 8.0 + radius * std::cos(angle), 8.0 + radius * std::sin(angle) };
      if (random() % 2)
      {
        p[random() % 2] = std::round(p[0]);
      }
      oldPolygon.push_back(p);
      P2 q{ p[0] + 0.5 * step(random), p[1] + 0.5 * step(random) };
      newPolygon.push_back(q);
    }
    for (int x = 0; x <= 16; ++x)
    {
      for (int y = 0; y <= 16; ++y)
      {
        const P2 v{ double(x), double(y) };
        int      sum = 0;
        for (unsigned int i = 0; i < count; ++i)
        {
          // The polygon is counter-clockwise, so the burned side (inside) is on the left.
          const unsigned int j = (i + 1) % count;
          sum += Swept2::SegmentWinding(Predicates2::Snap(oldPolygon[i]),
                                        Predicates2::Snap(oldPolygon[j]),
                                        Predicates2::Snap(newPolygon[i]),
                                        Predicates2::Snap(newPolygon[j]),
                                        Predicates2::Snap(v));
        }
        const double before = AngleWinding(oldPolygon, Perturbed(v));
        const double after = AngleWinding(newPolygon, Perturbed(v));
        ASSERT_EQ(sum, static_cast<int>(std::lround(after - before)))
          << "trial " << trial << " at (" << x << ", " << y << ")";
      }
    }
  }
}

TEST(SweptRegion, TriangleSweepsAgreeWithSolidAngleBruteForceIncludingAmbiguousCases)
{
  std::mt19937                           random(5);
  std::uniform_real_distribution<double> around(-1.0, 1.0);
  const P3                               v{ 0.0, 0.0, 0.0 };
  unsigned int                           ambiguous = 0, burnedCount = 0, backward = 0, tested = 0;
  for (int trial = 0; trial < 100000; ++trial)
  {
    std::array<P3, 3> oldNodes, newNodes;
    for (unsigned int n = 0; n < 3; ++n)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        oldNodes[n][k] = 0.8 * around(random);
        newNodes[n][k] = oldNodes[n][k] + around(random);
      }
    }
    const std::array<bool, 3> diagonal{ bool(random() % 2), bool(random() % 2), bool(random() % 2) };
    const double              expected = SolidAngleWinding(PrismFaces(oldNodes, newNodes, diagonal), v);
    if (std::abs(expected - std::round(expected)) > 1e-6)
    {
      continue; // too close to a face for the floating-point reference
    }
    std::array<Predicates3::FixedPointType, 3> oldFixed, newFixed;
    for (unsigned int n = 0; n < 3; ++n)
    {
      oldFixed[n] = Predicates3::Snap(oldNodes[n]);
      newFixed[n] = Predicates3::Snap(newNodes[n]);
    }
    const int winding = Swept3::TriangleWinding(oldFixed, newFixed, diagonal, Predicates3::Snap(v));
    ASSERT_EQ(winding, static_cast<int>(std::lround(expected))) << "trial " << trial;
    ++tested;
    // The thesis's ambiguous 3D cases: no new node lies inside all three constraint planes through v.
    unsigned int insideAll = 0;
    for (unsigned int n = 0; n < 3; ++n)
    {
      bool inside = true;
      for (unsigned int side = 0; side < 3; ++side)
      {
        const auto & a = oldFixed[side];
        const auto & b = oldFixed[(side + 1) % 3];
        inside = inside && Predicates3::Orientation(a, b, Predicates3::Snap(v), newFixed[n]) < 0;
      }
      insideAll += inside ? 1u : 0u;
    }
    ambiguous += insideAll == 0 ? 1u : 0u;
    burnedCount += winding > 0 ? 1u : 0u;
    backward += winding < 0 ? 1u : 0u;
  }
  EXPECT_GT(tested, 90000u);
  EXPECT_GT(ambiguous, 1000u);
  EXPECT_GT(burnedCount, 1000u);
  EXPECT_GT(backward, 1000u);
}

TEST(SweptRegion, ClosedSurfaceSweepsTileExactly)
{
  // An octahedron (outward oriented) moved at random: the sum of its triangles' swept windings equals
  // inside(new) - inside(old) at every lattice point, with shared sides split alike by node identifier.
  const std::array<std::array<unsigned int, 3>, 8> faces{
    { { 0, 2, 4 }, { 2, 1, 4 }, { 1, 3, 4 }, { 3, 0, 4 }, { 2, 0, 5 }, { 1, 2, 5 }, { 3, 1, 5 }, { 0, 3, 5 } }
  };
  std::mt19937                           random(9);
  std::uniform_real_distribution<double> unit(-0.5, 0.5);
  for (int trial = 0; trial < 100; ++trial)
  {
    std::array<P3, 6> oldNodes{
      { { 2.5, 0, 0 }, { -2.5, 0, 0 }, { 0, 2.5, 0 }, { 0, -2.5, 0 }, { 0, 0, 2.5 }, { 0, 0, -2.5 } }
    };
    std::array<P3, 6> newNodes{};
    for (unsigned int n = 0; n < 6; ++n)
    {
      for (unsigned int k = 0; k < 3; ++k)
      {
        oldNodes[n][k] += 4.0 + (trial % 2 ? std::round(unit(random)) : unit(random));
        newNodes[n][k] = oldNodes[n][k] + 1.6 * unit(random);
      }
    }
    std::vector<std::array<P3, 3>> oldSurface, newSurface;
    for (const auto & face : faces)
    {
      oldSurface.push_back({ oldNodes[face[0]], oldNodes[face[1]], oldNodes[face[2]] });
      newSurface.push_back({ newNodes[face[0]], newNodes[face[1]], newNodes[face[2]] });
    }
    for (int x = 0; x <= 8; ++x)
    {
      for (int y = 0; y <= 8; ++y)
      {
        for (int z = 0; z <= 8; ++z)
        {
          const P3 v{ double(x), double(y), double(z) };
          int      sum = 0;
          for (const auto & face : faces)
          {
            std::array<Predicates3::FixedPointType, 3> before, after;
            std::array<bool, 3>                        diagonal{};
            for (unsigned int k = 0; k < 3; ++k)
            {
              before[k] = Predicates3::Snap(oldNodes[face[k]]);
              after[k] = Predicates3::Snap(newNodes[face[k]]);
              diagonal[k] = face[k] < face[(k + 1) % 3];
            }
            sum += Swept3::TriangleWinding(before, after, diagonal, Predicates3::Snap(v));
          }
          const double expected =
            SolidAngleWinding(newSurface, Perturbed(v)) - SolidAngleWinding(oldSurface, Perturbed(v));
          ASSERT_EQ(sum, static_cast<int>(std::lround(expected))) << "trial " << trial;
        }
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------------------
// Marching simplices

TEST(SimplicialGridIsoContour, EveryPieceSeparatesInsideFromOutsideWithConsistentOrientation)
{
  using IsoContour3 = itk::SimplicialGridIsoContour<3>;
  for (unsigned int p = 0; p < Grid3::SimplicesPerCube; ++p)
  {
    for (unsigned int mask = 1; mask < 15; ++mask)
    {
      const auto &       piece = IsoContour3::GetPiece(p, mask);
      const unsigned int insideCount = itk::TSurfacesSystemInformation::PopulationCount(mask);
      EXPECT_EQ(piece.numberOfElements, insideCount == 2 ? 2u : 1u);
      std::set<std::pair<int, int>> edges;
      for (unsigned int e = 0; e < piece.numberOfElements; ++e)
      {
        for (const auto & edge : piece.elements[e])
        {
          EXPECT_TRUE((mask >> edge.inside) & 1u);
          EXPECT_FALSE((mask >> edge.outside) & 1u);
          edges.insert({ edge.inside, edge.outside });
        }
      }
      EXPECT_EQ(edges.size(), insideCount * (4 - insideCount)) << "every crossing edge carries a node";
    }
  }
  using IsoContour2 = itk::SimplicialGridIsoContour<2>;
  for (unsigned int p = 0; p < Grid2::SimplicesPerCube; ++p)
  {
    for (unsigned int mask = 1; mask < 7; ++mask)
    {
      EXPECT_EQ(IsoContour2::GetPiece(p, mask).numberOfElements, 1u);
    }
  }
}
