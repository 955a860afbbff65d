#pragma once
// Generated test surfaces with closed-form geodesics (tests and benchmarks of Libs/Mesh).
#include <cstdint>

#include "pssm/Common/TriangleMesh.h"

namespace pssm::testing {

/// Geodesic sphere of frequency n (each icosahedron face split into n^2 triangles, projected to
/// the sphere of radius r): 10 n^2 + 2 vertices (n = 32: 10242; 64: 40962; 100: 100002; 316: 998562).
TriangleMesh icosphere(int n, double radius = 1.0);
/// Tangential jitter of `amount` times the local edge length, re-projected to the sphere.
TriangleMesh jitteredSphere(int n, double amount, uint64_t seed, double radius = 1.0);
/// Latitude-longitude sphere: nlat rings (poles excluded) x nlon vertices, plus the 2 poles.
TriangleMesh uvSphere(int nlat, int nlon, double radius = 1.0);
/// Grid in the z = 0 plane over [0, size]^2 with (m+1)^2 vertices, interior vertices jittered by
/// `jitter` cells (alternating diagonals).
TriangleMesh planeGrid(int m, double size, double jitter, uint64_t seed);
/// Open cylinder of radius r and height hgt: nz+1 staggered rings of nphi vertices.
TriangleMesh cylinder(int nphi, int nz, double radius, double height);
/// Open cone (apex excluded) with half-angle `halfAngle`, slant range [s0, s1] from the apex:
/// nr+1 rings of nphi vertices.
TriangleMesh cone(int nphi, int nr, double halfAngle, double s0, double s1);
/// A closed "coffee bean": an ellipsoid with semi-axes (a, b, c) and a groove of depth `depth`
/// and half-width `width` (in the parameter v) along the meridian(s) on top; `slots` = 1 or 2.
TriangleMesh coffeeBean(int nlat, int nlon, double a, double b, double c, double depth, double width, int slots);

/// Uniform double in [0, 1) from a 64-bit generator (portable across standard libraries).
double uniform01(uint64_t& state);

}  // namespace pssm::testing
