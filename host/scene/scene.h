// The scene as SPEC.md §9 describes it, after validation: every field holds a
// checked value and every default is filled in. Loading is in scene/loader.cpp.
#pragma once
#include <glm/glm.hpp>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace clshade {

enum class Projection { Perspective, Orthographic };

struct Camera {
  glm::dvec3 eye{0, 0, 5}, target{0, 0, 0}, up{0, 1, 0};
  double fovy = 45;  // degrees, perspective only
  double near = 0.1, far = 1000;
  Projection projection = Projection::Perspective;
  double height = 2;  // view-volume height in world units, orthographic only
};

enum class LightType { Point, Directional, Spot };

// Warn's flaps: world-space ranges per axis; an axis without a range is open.
struct Flaps {
  bool has[3] = {false, false, false};
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  bool any() const { return has[0] || has[1] || has[2]; }
};

// The kernels' way of finding S_L (SPEC §7); the reference always uses the
// chapter's scan-line shadows (or the exact ray test above its size limit).
// Raycast is the project's extension: a BVH ray test on the device.
enum class ShadowMethod { Auto, ZPass, ZFail, Raycast };

struct Light {
  LightType type = LightType::Point;
  glm::dvec3 position{0};
  glm::dvec3 direction{0, -1, 0};       // unit; directional: travel direction, spot: axis L'
  glm::dvec3 intensity{1};              // Ip, RGB
  glm::dvec3 attenuation{1, 0, 0};      // c1, c2, c3 (point and spot)
  double exponent = 1;                  // spot p
  std::optional<double> cutoff;         // spot cone half-angle δ, degrees
  Flaps flaps;                          // spot only
  bool shadows = false;
  ShadowMethod shadow_method = ShadowMethod::Auto;

  bool attenuates() const { return attenuation != glm::dvec3(1, 0, 0); }
};

enum class SpecularModel { Phong, Blinn };
enum class TransparencyMode { Interpolated, Filtered, ScreenDoor };


enum class Shading { Flat, Gouraud, Phong };
enum class Interpolation { Perspective, Screen };
enum class Cull { Back, None };
enum class NormalWeighting { Angle, Area, Uniform };
enum class NormalSource { Computed, File };

struct NormalOptions {
  NormalWeighting weighting = NormalWeighting::Angle;
  NormalSource source = NormalSource::Computed;
  double crease_angle = 180;  // degrees, inclusive
};

// A mesh file (path resolved against the scene file's folder) or a primitive.
struct MeshFile {
  std::string path;
};
struct Primitive {
  std::string kind;        // sphere, uv_sphere, plane, cube, torus
  int subdivisions = 3;    // sphere (icosphere level)
  int segments = 32;       // uv_sphere / torus: around the main axis
  int rings = 16;          // uv_sphere / torus: the other way
  double size = 1;         // plane, cube: side length
  double major_radius = 1, minor_radius = 0.25;  // torus
};
using MeshSource = std::variant<MeshFile, Primitive>;

// Texture coordinates (SPEC §5), shared by displacement and, later, textures
// and bump maps: the mesh's own per-corner uv, or one computed from the
// object-space point on the mesh's bounding box; then scale_uv and offset.
enum class UvMapping { Uv, Planar, Cylindrical, Spherical };
enum class PlanarAxis { Auto, X, Y, Z };  // planar only: the direction projected along
// How an integer texel index outside [0, W−1] is brought inside (SPEC §5).
enum class Wrap { Repeat, Clamp, Mirror };

struct TextureCoordinates {
  UvMapping mapping = UvMapping::Uv;
  PlanarAxis axis = PlanarAxis::Auto;
  glm::dvec2 scale_uv{1, 1};
  glm::dvec2 offset{0, 0};
};

// object.displacement (SPEC §6): the mesh split `subdivide` times, then each
// vertex moved along its normal by scale × the height map's first channel.
struct Displacement {
  std::string file;       // resolved against the scene's folder, not opened by the loader
  double scale = 1;
  int subdivide = 0;      // 0 … 8
  Wrap wrap = Wrap::Repeat;
  TextureCoordinates coordinates;
};

// material.texture (SPEC §5): an image supplying one material value per pixel.
enum class TextureFilter { Nearest, Bilinear, Trilinear, Area };
enum class TextureTarget { Od, Os, kd, ks, kt };  // scalars take the first channel
enum class ColorSpace { SRGB, Linear };

struct Texture {
  std::string file;  // resolved against the scene's folder, not opened by the loader
  TextureCoordinates coordinates;
  Wrap wrap = Wrap::Repeat;
  TextureFilter filter = TextureFilter::Trilinear;
  TextureTarget target = TextureTarget::Od;
  // Unset: SPEC §5's default by file, sRGB for integer files of at most 8
  // bits, linear otherwise (decided when the file is read).
  std::optional<ColorSpace> colorspace;
};

// material.bump (SPEC §6): a height map perturbing the normal (Phong only).
struct BumpMap {
  std::string file;  // resolved, not opened by the loader
  double scale = 1;
  Wrap wrap = Wrap::Repeat;
  TextureCoordinates coordinates;
};

// material.solid (SPEC §6): Od from Perlin noise at the object-space point.
enum class SolidPattern { Marble, Wood, Noise, Turbulence };
struct SolidTexture {
  SolidPattern pattern = SolidPattern::Marble;
  glm::dvec3 colors[2] = {glm::dvec3(0), glm::dvec3(1)};  // c0, c1
  double frequency = 1;   // f
  double turbulence = 0;  // a
  int octaves = 6;
};

struct Material {
  std::string name;
  double ka = 0, kd = 1, ks = 0, n = 1;
  glm::dvec3 Od{1}, Os{1}, Ot{1};
  double kt = 0;
  SpecularModel specular = SpecularModel::Phong;
  TransparencyMode transparency = TransparencyMode::Interpolated;
  std::vector<Texture> textures;  // at most one per target (SPEC §5)
  std::optional<BumpMap> bump;
  std::optional<SolidTexture> solid;

  const Texture* texture_for(TextureTarget t) const {
    for (const Texture& x : textures)
      if (x.target == t) return &x;
    return nullptr;
  }
};

// SPEC §8: kt > 0, or a kt texture (SPEC §5), makes a material transparent
// (screen-door ones too: they keep a transparent material's defaults, cull
// none and no shadows cast).
inline bool is_transparent(const Material& m) { return m.kt > 0 || m.texture_for(TextureTarget::kt) != nullptr; }
// A transparent material composited as a layer (interpolated or filtered);
// a screen-door one is opaque where it draws.
inline bool makes_layers(const Material& m) {
  return is_transparent(m) && m.transparency != TransparencyMode::ScreenDoor;
}

struct Transform {
  glm::dvec3 translate{0};
  glm::dvec3 rotate_axis{0, 1, 0};
  double rotate_degrees = 0;
  glm::dvec3 scale{1};
  glm::dmat4 matrix() const;  // M = T·R·S
};

// object.details (SPEC §6): polygons in the object's own space lying on its
// faces, drawn with their own material where the base face is visible.
struct Detail {
  MeshSource mesh;
  int material = 0;  // index into Scene::materials
};

struct Object {
  MeshSource mesh;
  int material = 0;  // index into Scene::materials
  Shading shading = Shading::Phong;
  Interpolation interpolation = Interpolation::Perspective;
  NormalOptions normals;
  // The defaults follow the material (SPEC §1, §7, §8): back and true for an
  // opaque one, none and false for a transparent one. `cull_given` and
  // `casts_shadows_given` say the scene file set them, so that
  // apply_material_defaults leaves them alone.
  Cull cull = Cull::Back;
  bool casts_shadows = true;
  std::optional<Displacement> displacement;
  std::vector<Detail> details;  // later entries win where details overlap
  bool cull_given = false, casts_shadows_given = false;
  Transform transform;
};

struct DepthCue {
  double front = 0, back = 1;       // df ≤ db, distances in front of the eye
  double s_front = 1, s_back = 0;   // sf, sb
  glm::dvec3 color{0};              // Idc
};

enum class Mapping { Clamp, ScalePixel, ScaleImage };
enum class Encoding { Linear, SRGB };

struct ImageSettings {
  int width = 640, height = 480;
  glm::dvec3 background{0};
  Mapping mapping = Mapping::Clamp;
  Encoding encoding = Encoding::Linear;
  int max_layers = 16;  // SPEC §8: transparent layers kept per pixel, 1 to kMaxLayers
};

constexpr int kMaxLayers = 64;

struct Scene {
  std::string path;        // the scene file, as given ("" for built-in scenes)
  std::string base_dir;    // folder relative paths resolve against
  ImageSettings image;
  Camera camera;
  glm::dvec3 ambient{0};   // Ia
  std::optional<DepthCue> depth_cue;
  std::vector<Light> lights;
  std::vector<Material> materials;
  std::vector<Object> objects;
};

// Lights with "shadows": true, at most kMaxShadowedLights (the kernels keep
// one bit per shadowed light and pixel: one 32-bit word up to 32, two up to 64).
constexpr int kMaxShadowedLights = 64;
int shadowed_light_count(const Scene& scene);

// Sets cull and casts_shadows of every object that did not give them from
// its material's transparency (Object). The loader calls it once materials
// and objects are read; scenes built in code call it after setting kt.
void apply_material_defaults(Scene& scene);
// Some object's material is transparent (kt > 0), screen door included.
bool has_transparency(const Scene& scene);
// Some object's material makes layers (interpolated or filtered, kt > 0).
bool has_layers(const Scene& scene);

// SPEC §2 depth-cue factor s at view distance dist (df = db is a step at df).
double depth_cue_factor(const DepthCue& dc, double dist);

}  // namespace clshade
