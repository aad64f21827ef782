/**
 * @file TestShapes.h
 * @brief Outlines for the isomorphic-mesh tests: stars, combs, rings, letters-like shapes.
 */
#ifndef strainmorph_TestShapes_h
#define strainmorph_TestShapes_h

#include "Shape.h"

#include <random>

namespace strainmorph::test
{
/// A closed polygon of n points on a circle of radius r around c, counter-clockwise.
Points circle(int n, double r, const Eigen::Vector2d& c = Eigen::Vector2d::Zero());

/// A star-shaped polygon: n points at angles 2 pi k / n, radii random in [inner, outer].
Points randomStar(int n, double inner, double outer, std::mt19937& random);

/// A comb: a bar with teeth hanging down (concave), teeth of random lengths.
Points randomComb(int teeth, std::mt19937& random);

/// A shape of one loop.
Shape shapeOf(const Points& outer);

/// A shape with holes.
Shape shapeOf(const Points& outer, const std::vector<Points>& holes);
} // namespace strainmorph::test

#endif
