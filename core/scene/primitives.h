#pragma once
/// \file Procedural shapes and object transforms of the scene format, for the loader and
/// for code (tests, benchmarks) that builds scenes without files.
#include <string>
#include <vector>

#include "core/scene/scene.h"

namespace envy {

/// A mesh with per-vertex unit normals (object space).
struct ShapeMesh {
    std::vector<Vec3> positions;
    std::vector<Vec3> normals;
    std::vector<glm::uvec3> triangles;
};

/// The "plane" primitive: a y-up square of side \p size centred at the origin, two
/// triangles wound counter-clockwise seen from +Y, normals +Y.
ShapeMesh makePlane(float size);

/// The "sphere" primitive: a UV sphere of \p radius centred at the origin with
/// \p segments slices around Y and segments/2 stacks (single pole vertices), wound
/// outwards, with analytic normals. \p segments ≥ 3.
ShapeMesh makeSphere(float radius, int segments = 64);

/// The scene format's "transform": T(translate) · R(rotate_deg, XYZ Euler, see
/// envy::eulerXyzDegrees) · S(scale).
glm::mat4 composeTransform(const Vec3& scale, const Vec3& rotateDeg, const Vec3& translate);

/// The scene format's "fit": uniform scale about the bounding-box centre that moves the
/// centre to the origin and makes the box's largest side \p size. Identity for an empty
/// or single-point set.
glm::mat4 fitTransform(const std::vector<Vec3>& positions, float size);

/// Adds a shape as one object (see addMesh()).
void addShape(Scene& scene, const std::string& name, const ShapeMesh& shape, const glm::mat4& toWorld,
              const Material& material);

}  // namespace envy
