// Detail polygons (SPEC §6) in the draw geometry: matching each detail
// polygon to the base faces whose plane it lies in (1e-6 of the base's box
// diagonal, object space), the 2D frames both backends test points in, the
// list order the later-wins rule reads, and the input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include "base/errors.h"
#include "geometry/details.h"
#include "geometry/scene_geometry.h"
#include "support/detail_scenes.h"

using namespace clshade;
using namespace clshade::testing;

namespace {

// The plane of side 4 (two triangles, two polygons): its box diagonal is 4√2.
const double kTolerance = 1e-6 * 4 * std::sqrt(2.0);

Scene plane_with(const std::vector<SquareDetail>& squares) { return detail_plane_scene("phong", 30, 32, 24, squares); }

double area(const DetailTriangle& t) {
  const glm::dvec2 a = t.corner[1] - t.corner[0], b = t.corner[2] - t.corner[0];
  return 0.5 * std::abs(a.x * b.y - a.y * b.x);
}

// The world-space point of the base plane's object point (x, 0, z).
glm::dvec3 world(const Scene& s, double x, double z) {
  return glm::dvec3(s.objects[0].transform.matrix() * glm::dvec4(x, 0, z, 1));
}

void expect_input_error(const Scene& scene, const std::vector<std::string>& pieces) {
  try {
    build_scene_geometry(scene);
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    for (const std::string& p : pieces) EXPECT_NE(what.find(p), std::string::npos) << what << "\n lacks: " << p;
  }
}

}  // namespace

TEST(DetailGeometry, ToleranceIsAMillionthOfTheDiagonal) {
  EXPECT_DOUBLE_EQ(detail_plane_tolerance(glm::dvec3(-2, 0, -2), glm::dvec3(2, 0, 2)), kTolerance);
}

TEST(DetailGeometry, CoplanarSquareGoesToBothTrianglesOfThePlane) {
  const Scene s = plane_with({{-1, 1, -0.5, 0.5}});
  const SceneGeometry g = build_scene_geometry(s);
  ASSERT_EQ(g.polygons.size(), 2u);
  ASSERT_EQ(g.polygon_detail_face.size(), 2u);
  ASSERT_EQ(g.detail_faces.size(), 2u);  // the square crosses the plane's diagonal
  for (uint32_t p = 0; p < 2; ++p) {
    ASSERT_GE(g.polygon_detail_face[p], 0);
    const DetailFace& f = g.detail_faces[size_t(g.polygon_detail_face[p])];
    EXPECT_EQ(f.polygon, p);
    ASSERT_EQ(f.triangles.size(), 2u);  // the square, triangulated
    EXPECT_EQ(f.details, std::vector<uint32_t>{0});
    // The frame is orthonormal and in the face's plane; the triangles keep the
    // square's area (2 × 1) since the transform is a rotation.
    EXPECT_NEAR(glm::dot(f.axis_u, f.axis_v), 0, 1e-15);
    EXPECT_NEAR(glm::dot(f.axis_u, g.polygons[p].normal), 0, 1e-15);
    EXPECT_NEAR(glm::dot(f.axis_v, g.polygons[p].normal), 0, 1e-15);
    EXPECT_NEAR(area(f.triangles[0]) + area(f.triangles[1]), 2.0, 1e-12);
    // A world point's 2D image is where the corners put it: (1, 0.5) is a corner.
    const glm::dvec2 q = detail_plane_point(f, world(s, 1, 0.5));
    bool found = false;
    for (const DetailTriangle& t : f.triangles)
      for (const glm::dvec2& c : t.corner) found |= glm::length(c - q) < 1e-12;
    EXPECT_TRUE(found);
  }
}

TEST(DetailGeometry, SquareBeyondTheFacesIsInThePlaneButOnNone) {
  // In the plane (no error) but outside both triangles' extents: nothing to test there.
  const SceneGeometry g = build_scene_geometry(plane_with({{3, 4, -0.5, 0.5}}));
  EXPECT_TRUE(g.detail_faces.empty());
  ASSERT_EQ(g.polygon_detail_face.size(), 2u);
  EXPECT_EQ(g.polygon_detail_face[0], -1);
  EXPECT_EQ(g.polygon_detail_face[1], -1);
}

TEST(DetailGeometry, OffThePlaneWithinTheToleranceIsOnIt) {
  for (double offset : {1e-7, -1e-7, 0.9 * kTolerance, -0.9 * kTolerance}) {
    const Scene s = plane_with({{-1, 1, -0.5, 0.5, offset}});
    const SceneGeometry g = build_scene_geometry(s);
    ASSERT_EQ(g.detail_faces.size(), 2u) << offset;
    // Projected onto the plane: the same 2D corners as the coplanar square.
    const SceneGeometry flat = build_scene_geometry(plane_with({{-1, 1, -0.5, 0.5}}));
    for (size_t f = 0; f < 2; ++f)
      for (size_t t = 0; t < 2; ++t)
        for (int c = 0; c < 3; ++c)
          EXPECT_LT(glm::length(g.detail_faces[f].triangles[t].corner[c] - flat.detail_faces[f].triangles[t].corner[c]),
                    1e-13)
              << offset;
  }
}

TEST(DetailGeometry, OffThePlaneBeyondTheToleranceIsAnError) {
  for (double offset : {1.1 * kTolerance, -1.1 * kTolerance, 1e-3}) {
    SCOPED_TRACE(offset);
    expect_input_error(plane_with({{-1, -0.5, -0.5, 0.5}, {-1, 1, -0.5, 0.5, offset}}),
                       {"details_test.json", "/objects/0/details/1", "polygon 0", "lies in no face's plane",
                        "object 0"});
  }
}

TEST(DetailGeometry, TiltedPolygonIsAnError) {
  // One corner lifted: not in the plane even though three corners are.
  Scene s = plane_with({});
  Detail d;
  d.mesh = MeshFile{write_detail_off("tilted.off", {{{-1, 0, 1}, {1, 0, 1}, {1, 0.01, -1}, {-1, 0, -1}}})};
  d.material = 1;
  s.objects[0].details.push_back(d);
  expect_input_error(s, {"/objects/0/details/0", "polygon 0", "no face's plane"});
}

TEST(DetailGeometry, LaterDetailsComeLaterInEachFace) {
  const SceneGeometry g =
      build_scene_geometry(plane_with({{-1, 1, -1, 1, 0, 1}, {-0.5, 0.5, -0.5, 0.5, 0, 2}, {0, 1.5, 0, 1.5, 0, 1}}));
  for (const DetailFace& f : g.detail_faces) {
    for (size_t k = 1; k < f.triangles.size(); ++k) EXPECT_LE(f.triangles[k - 1].detail, f.triangles[k].detail);
    EXPECT_EQ(f.details, (std::vector<uint32_t>{0, 1, 2}));
  }
}

TEST(DetailGeometry, DetailOnAQuadFaceOfACubeUnderAScale) {
  // A cube of side 2, scaled non-uniformly: the +y face (y = 1) gets a
  // triangle; the matching is in object space, the frame in world space.
  Scene s = plane_with({});
  s.objects[0].mesh = Primitive{"cube", 3, 32, 16, 2.0};
  s.objects[0].transform = Transform{};
  s.objects[0].transform.scale = glm::dvec3(3, 0.5, 1);
  Detail d;
  d.mesh = MeshFile{write_detail_off("cube_top.off", {{{-0.5, 1, 0.5}, {0.5, 1, 0.5}, {0, 1, -0.5}}})};
  d.material = 1;
  s.objects[0].details.push_back(d);
  const SceneGeometry g = build_scene_geometry(s);
  ASSERT_EQ(g.detail_faces.size(), 1u);
  const DetailFace& f = g.detail_faces[0];
  EXPECT_EQ(f.polygon, 2u);  // faces +x, −x, +y, ...
  ASSERT_EQ(f.triangles.size(), 1u);
  EXPECT_NEAR(area(f.triangles[0]), 0.5 * 3 * 1, 1e-12);  // object area ½, scaled by 3 × 1 in the face's plane
}

TEST(DetailGeometry, TransparentMaterialsAreRefused) {
  Scene s = plane_with({{-1, 1, -0.5, 0.5}});
  s.materials[1].kt = 0.5;
  expect_input_error(s, {"/objects/0/details/0/material", "transparent"});
  Scene base = plane_with({{-1, 1, -0.5, 0.5}});
  base.materials[0].kt = 0.5;
  expect_input_error(base, {"/objects/0/details", "transparent"});
}

TEST(DetailGeometry, MissingDetailMeshNamesTheFile) {
  Scene s = plane_with({});
  s.objects[0].details.push_back(Detail{MeshFile{"/nonexistent/detail.off"}, 1});
  expect_input_error(s, {"/nonexistent/detail.off"});
}

TEST(DetailGeometry, SceneWithoutDetailsHasNone) {
  const SceneGeometry g = build_scene_geometry(plane_with({}));
  EXPECT_TRUE(g.detail_faces.empty());
  EXPECT_TRUE(g.polygon_detail_face.empty());
}
