// The procedural desk-scene renderer: ray casting of a few primitives, Lambertian shading with
// sensor noise, and a structured-light depth model (disparity quantisation that grows with
// distance, noise, invalid pixels in the projector's shadow, on dark surfaces and at edges).

#include "handseg/synth/scene.hpp"

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>

#include "handseg/core/error.hpp"
#include "handseg/core/random.hpp"

namespace handseg {

const char* to_string(SceneFamily family) {
  switch (family) {
    case SceneFamily::Mixed:
      return "mixed";
    case SceneFamily::ColorFavoured:
      return "ec1";
    case SceneFamily::DepthFavoured:
      return "ec2";
    case SceneFamily::Person:
      return "person";
    case SceneFamily::Desk:
      return "desk";
  }
  return "?";
}

SceneFamily scene_family_from_string(const std::string& name) {
  if (name == "mixed") return SceneFamily::Mixed;
  if (name == "ec1" || name == "color") return SceneFamily::ColorFavoured;
  if (name == "ec2" || name == "depth") return SceneFamily::DepthFavoured;
  if (name == "person") return SceneFamily::Person;
  if (name == "desk") return SceneFamily::Desk;
  detail::fail("scene family '", name, "' is unknown (use mixed, ec1, ec2, person or desk)");
}

const char* to_string(HandPose pose) {
  switch (pose) {
    case HandPose::Open:
      return "open";
    case HandPose::Pointing:
      return "pointing";
    case HandPose::Grasping:
      return "grasping";
    case HandPose::Touching:
      return "touching";
    case HandPose::Occluded:
      return "occluded";
  }
  return "?";
}

namespace {

using Vec = Eigen::Vector3d;
constexpr double kNoHit = std::numeric_limits<double>::infinity();

enum class Texture { Plain, Wood, Stripes, PrintedHand, Keys };

struct Material {
  Vec albedo{0.5, 0.5, 0.5};  // R, G, B in [0, 1]
  Texture texture = Texture::Plain;
  Vec second{0.3, 0.3, 0.3};  // second color of a texture
  bool hand = false;
  double dark = 0.0;  // probability that the projector's pattern is lost (black, glossy)
};

struct Hit {
  double t = kNoHit;
  Vec normal{0, 0, -1};
  Vec local{0, 0, 0};  // position in the primitive's own frame, for textures
};

// A primitive in camera coordinates (x right, y down, z forward, metres).
struct Shape {
  virtual ~Shape() = default;
  virtual Hit intersect(const Vec& origin, const Vec& direction) const = 0;
  Material material;
};

struct Plane : Shape {
  Vec point, normal, u_axis, v_axis;
  Hit intersect(const Vec& o, const Vec& d) const override {
    Hit h;
    const double denom = normal.dot(d);
    if (std::abs(denom) < 1e-12) return h;
    const double t = normal.dot(point - o) / denom;
    if (t <= 1e-9) return h;
    h.t = t;
    h.normal = denom < 0 ? normal : Vec(-normal);
    const Vec p = o + t * d - point;
    h.local = Vec(p.dot(u_axis), p.dot(v_axis), 0);
    return h;
  }
};

// An oriented box: centre, orthonormal axes (columns), half extents.
struct Box : Shape {
  Vec centre;
  Eigen::Matrix3d axes;
  Vec half;
  Hit intersect(const Vec& o, const Vec& d) const override {
    const Vec lo = axes.transpose() * (o - centre), ld = axes.transpose() * d;
    double t0 = -kNoHit, t1 = kNoHit;
    int axis = 0;
    double sign = 1;
    for (int i = 0; i < 3; ++i) {
      if (std::abs(ld[i]) < 1e-12) {
        if (std::abs(lo[i]) > half[i]) return {};
        continue;
      }
      double a = (-half[i] - lo[i]) / ld[i], b = (half[i] - lo[i]) / ld[i];
      double s = -1;
      if (a > b) {
        std::swap(a, b);
        s = 1;
      }
      if (a > t0) {
        t0 = a;
        axis = i;
        sign = s;
      }
      t1 = std::min(t1, b);
      if (t0 > t1) return {};
    }
    if (t0 <= 1e-9) return {};
    Hit h;
    h.t = t0;
    Vec n = Vec::Zero();
    n[axis] = sign;
    h.normal = axes * n;
    h.local = lo + t0 * ld;
    return h;
  }
};

// A capped cylinder (or, with round ends, a capsule) along segment a-b.
struct Capsule : Shape {
  Vec a, b;
  double radius = 0.01;
  bool round_ends = true;
  Hit intersect(const Vec& o, const Vec& d) const override {
    const Vec axis = b - a;
    const double length = axis.norm();
    const Vec w = axis / length;
    const Vec oc = o - a;
    const Vec dp = d - d.dot(w) * w, op = oc - oc.dot(w) * w;
    const double qa = dp.squaredNorm(), qb = 2 * dp.dot(op),
                 qc = op.squaredNorm() - radius * radius;
    Hit best;
    const double disc = qb * qb - 4 * qa * qc;
    if (qa > 1e-14 && disc >= 0) {
      const double t = (-qb - std::sqrt(disc)) / (2 * qa);
      const double s = (oc + t * d).dot(w);
      if (t > 1e-9 && s >= 0 && s <= length) {
        best.t = t;
        const Vec p = oc + t * d;
        best.normal = (p - s * w).normalized();
        best.local = Vec(s, 0, 0);
      }
    }
    auto cap = [&](const Vec& centre, const Vec& outward) {
      if (round_ends) {
        const Vec oc2 = o - centre;
        const double b2 = oc2.dot(d), c2 = oc2.squaredNorm() - radius * radius,
                     a2 = d.squaredNorm();
        const double disc2 = b2 * b2 - a2 * c2;
        if (disc2 < 0) return;
        const double t = (-b2 - std::sqrt(disc2)) / a2;
        if (t > 1e-9 && t < best.t) {
          best.t = t;
          best.normal = (oc2 + t * d).normalized();
        }
      } else {
        const double denom = outward.dot(d);
        if (std::abs(denom) < 1e-12) return;
        const double t = outward.dot(centre - o) / denom;
        if (t > 1e-9 && t < best.t && (o + t * d - centre).norm() <= radius) {
          best.t = t;
          best.normal = outward;
        }
      }
    };
    cap(a, -w);
    cap(b, w);
    return best;
  }
};

// An ellipsoid: centre, orthonormal axes (columns), radii.
struct Ellipsoid : Shape {
  Vec centre;
  Eigen::Matrix3d axes;
  Vec radii;
  Hit intersect(const Vec& o, const Vec& d) const override {
    const Vec lo = (axes.transpose() * (o - centre)).cwiseQuotient(radii);
    const Vec ld = (axes.transpose() * d).cwiseQuotient(radii);
    const double a = ld.squaredNorm(), b = lo.dot(ld), c = lo.squaredNorm() - 1;
    const double disc = b * b - a * c;
    if (disc < 0) return {};
    const double t = (-b - std::sqrt(disc)) / a;
    if (t <= 1e-9) return {};
    Hit h;
    h.t = t;
    const Vec unit = lo + t * ld;
    h.normal = (axes * unit.cwiseQuotient(radii)).normalized();
    h.local = unit.cwiseProduct(radii);
    return h;
  }
};

struct Scene {
  std::vector<std::unique_ptr<Shape>> shapes;
  Vec light{0, -1, 0};
  double ambient = 0.35, diffuse = 0.65;
  Vec tint{1, 1, 1};

  std::pair<const Shape*, Hit> cast(const Vec& o, const Vec& d) const {
    const Shape* nearest = nullptr;
    Hit best;
    for (const auto& s : shapes) {
      const Hit h = s->intersect(o, d);
      if (h.t < best.t) {
        best = h;
        nearest = s.get();
      }
    }
    return {nearest, best};
  }
  bool blocked(const Vec& from, const Vec& to) const {
    const Vec d = to - from;
    for (const auto& s : shapes) {
      const Hit h = s->intersect(from, d);
      if (h.t > 1e-4 && h.t < 1.0 - 1e-4) return true;
    }
    return false;
  }
};

// A printed photo of a hand: a palm and five fingers in the texture's (u, v) plane, metres.
bool printed_hand_at(double u, double v) {
  const double pu = u / 0.045, pv = (v + 0.01) / 0.055;
  if (pu * pu + pv * pv < 1) return true;
  const double bases[5] = {-0.035, -0.015, 0.003, 0.021, 0.04};
  const double lengths[5] = {0.05, 0.075, 0.085, 0.078, 0.06};
  const double tilt[5] = {-0.7, -0.12, 0.0, 0.1, 0.25};
  for (int f = 0; f < 5; ++f) {
    const double bu = bases[f], bv = f == 0 ? 0.0 : 0.035;
    const double du = std::sin(tilt[f]), dv = std::cos(tilt[f]);
    const double s = (u - bu) * du + (v - bv) * dv;
    const double across = std::abs(-(u - bu) * dv + (v - bv) * du);
    if (s >= 0 && s <= lengths[f] && across < 0.008) return true;
  }
  return false;
}

Vec albedo_at(const Material& m, const Hit& h) {
  switch (m.texture) {
    case Texture::Plain:
      return m.albedo;
    case Texture::Wood: {
      const double grain = 0.5 + 0.5 * std::sin(h.local.x() * 90 + 6 * std::sin(h.local.y() * 11));
      return m.albedo * (0.85 + 0.15 * grain);
    }
    case Texture::Stripes:
      return std::fmod(std::abs(h.local.y()) * 40, 1.0) < 0.5 ? m.albedo : m.second;
    case Texture::PrintedHand:
      return printed_hand_at(h.local.x(), h.local.y()) ? m.albedo : m.second;
    case Texture::Keys: {  // 19 mm keys (the albedo) with gaps between them (the second color)
      const auto inside = [](double c) {
        const double f = std::fmod(std::abs(c) / 0.019, 1.0);
        return f > 0.12 && f < 0.88;
      };
      return inside(h.local.x()) && inside(h.local.y()) ? m.albedo : m.second;
    }
  }
  return m.albedo;
}

Vec skin_tone(Random& r) {
  // From light to dark skin (R, G, B), with a little variation.
  const Vec tones[] = {{0.93, 0.76, 0.65},
                       {0.86, 0.64, 0.52},
                       {0.74, 0.53, 0.40},
                       {0.55, 0.37, 0.26},
                       {0.38, 0.25, 0.17}};
  Vec t = tones[r.below(5)];
  for (int i = 0; i < 3; ++i) t[i] = std::clamp(t[i] * r.uniform(0.93, 1.07), 0.0, 1.0);
  return t;
}

// Every draw of the generator is its own statement: C++ leaves the order in which a call's
// arguments are evaluated to the compiler, and scenes must not depend on it. Where several draws
// make one value they are taken last component first, the order the data sets of the installed
// models were generated in.

// A vector drawn uniformly in the box [low, high]: z, then y, then x.
Vec uniform_vec(Random& r, const Vec& low, const Vec& high) {
  const double z = r.uniform(low.z(), high.z());
  const double y = r.uniform(low.y(), high.y());
  const double x = r.uniform(low.x(), high.x());
  return Vec(x, y, z);
}

// A white balance: gains for red and blue (drawn blue first), green 1.
Vec white_balance(Random& r, double red_low, double red_high, double blue_low, double blue_high) {
  const double blue = r.uniform(blue_low, blue_high);
  const double red = r.uniform(red_low, red_high);
  return Vec(red, 1.0, blue);
}

Vec random_color(Random& r) {
  return uniform_vec(r, Vec::Constant(0.05), Vec::Constant(0.95));
}

// The table's frame: origin on the table, x right, z away from the camera, n up (toward the
// camera).
struct TableFrame {
  Vec origin, x, forward, up;
  Vec at(double u, double v, double h) const { return origin + u * x + v * forward + h * up; }
  Eigen::Matrix3d axes(double yaw) const {
    const Vec a = std::cos(yaw) * x + std::sin(yaw) * forward;
    const Vec b = -std::sin(yaw) * x + std::cos(yaw) * forward;
    Eigen::Matrix3d m;
    m.col(0) = a;
    m.col(1) = b;
    m.col(2) = up;
    return m;
  }
};

struct Placed {
  double u, v, radius, height;  // footprint on the table and height, for the hand to use
};

// A person facing the camera (SceneFamily::Person): where the raised arm's elbow is, and what
// the forearm wears.
struct Person {
  Vec elbow, shoulder;
  double distance = 1.0;  // of the torso's front, metres
  Material forearm;       // a sleeve, or bare skin (not hand)
  double side = 1.0;      // +1: the hand on the image's right, -1: left
};

// A person typing at a desk (SceneFamily::Desk): both elbows (the person's right, then left),
// what the forearms wear, and where the mouse is.
struct Typist {
  std::array<Vec, 2> elbows;
  Material forearm;
  double mouse_u = 0, mouse_v = 0;
};

struct StaticScene {
  TableFrame table;
  std::vector<Placed> objects;
  Vec skin;
  std::vector<std::unique_ptr<Shape>> shapes;
  Vec light;
  double ambient, diffuse;
  Vec tint;
  Person person;
  Typist typist;
  double min_range = 0;  // depth nearer than this is invalid, as below a camera's minimum range
};

// A table top's color: wood, light laminate, grey.
Vec table_color(Random& r) {
  const Vec colors[] = {{0.55, 0.4, 0.25}, {0.75, 0.7, 0.62}, {0.35, 0.36, 0.4}, {0.6, 0.5, 0.38}};
  return colors[r.below(4)];
}

// An object standing on the table at (u, v), turned by `yaw`: a box, a book (flat, striped), a
// cylinder or a mug; remembered in `s.objects` for the hand to reach.
void add_table_object(StaticScene& s, double u, double v, double yaw, Material m, Random& r) {
  const auto kind = r.below(4);
  if (kind == 0) {  // box
    auto b = std::make_unique<Box>();
    b->half = uniform_vec(r, Vec(0.02, 0.02, 0.02), Vec(0.06, 0.06, 0.07));
    b->axes = s.table.axes(yaw);
    b->centre = s.table.at(u, v, b->half.z());
    b->material = m;
    s.objects.push_back({u, v, std::max(b->half.x(), b->half.y()), 2 * b->half.z()});
    s.shapes.push_back(std::move(b));
  } else if (kind == 1) {  // book: flat, striped
    auto b = std::make_unique<Box>();
    b->half = uniform_vec(r, Vec(0.07, 0.05, 0.008), Vec(0.1, 0.075, 0.02));
    b->axes = s.table.axes(yaw);
    b->centre = s.table.at(u, v, b->half.z());
    m.texture = Texture::Stripes;
    m.second = random_color(r);
    b->material = m;
    s.objects.push_back({u, v, std::max(b->half.x(), b->half.y()), 2 * b->half.z()});
    s.shapes.push_back(std::move(b));
  } else {  // cylinder or mug
    auto c = std::make_unique<Capsule>();
    c->radius = r.uniform(0.025, 0.045);
    const double height = r.uniform(0.06, 0.13);
    c->a = s.table.at(u, v, 0);
    c->b = s.table.at(u, v, height);
    c->round_ends = false;
    c->material = m;
    const double radius = c->radius;
    s.objects.push_back({u, v, radius, height});
    s.shapes.push_back(std::move(c));
    if (kind == 3) {  // a mug's handle
      auto handle = std::make_unique<Capsule>();
      const Vec side = s.table.axes(yaw).col(0);
      handle->a = s.table.at(u, v, height * 0.3) + side * (radius + 0.012);
      handle->b = s.table.at(u, v, height * 0.75) + side * (radius + 0.012);
      handle->radius = 0.008;
      handle->material = m;
      s.shapes.push_back(std::move(handle));
    }
  }
}

StaticScene build_static_scene(SceneFamily family, Random& r) {
  StaticScene s;
  const double tilt = r.uniform(0.75, 1.05);  // camera pitch below the horizon, radians
  s.table.up = Vec(0, -std::cos(tilt), -std::sin(tilt)).normalized();
  s.table.x = Vec(1, 0, 0);
  s.table.forward = s.table.up.cross(s.table.x).normalized();
  if (s.table.forward.z() < 0) s.table.forward = -s.table.forward;
  // The table's origin lies on the ray through the image centre.
  s.table.origin = Vec(0, 0, r.uniform(0.62, 0.8));

  auto table = std::make_unique<Plane>();
  table->point = s.table.origin;
  table->normal = s.table.up;
  table->u_axis = s.table.x;
  table->v_axis = s.table.forward;
  table->material.texture = r.below(2) ? Texture::Wood : Texture::Plain;
  table->material.albedo = table_color(r);
  s.shapes.push_back(std::move(table));
  s.skin = skin_tone(r);

  // Objects on the table, left and centre, leaving the right for the hand to come in.
  const int count = 3 + static_cast<int>(r.below(6));
  const bool skin_objects = family != SceneFamily::ColorFavoured;
  for (int i = 0; i < count; ++i) {
    const double u = r.uniform(-0.28, 0.2), v = r.uniform(-0.05, 0.3), yaw = r.uniform(0, 3.14159);
    Material m;
    m.albedo = random_color(r);
    if (skin_objects &&
        (i == 0 || r.uniform() < (family == SceneFamily::DepthFavoured ? 0.5 : 0.2)))
      m.albedo = skin_tone(r);  // a skin-colored object: color alone must be fooled
    if (r.uniform() < 0.15) {
      m.albedo = Vec(0.04, 0.04, 0.05);  // black, glossy: the pattern is lost
      m.dark = 0.7;
    }
    add_table_object(s, u, v, yaw, m, r);
  }
  if (family != SceneFamily::ColorFavoured) {  // a printed photo of a hand lying on the table
    auto photo = std::make_unique<Box>();
    photo->half = Vec(0.07, 0.09, 0.0008);
    photo->axes = s.table.axes(r.uniform(-0.6, 0.6));
    const double u = r.uniform(-0.25, 0.05), v = r.uniform(0.0, 0.25);
    photo->centre = s.table.at(u, v, 0.0008);
    photo->material.texture = Texture::PrintedHand;
    photo->material.albedo = skin_tone(r);
    photo->material.second = Vec(0.92, 0.92, 0.9);
    s.shapes.push_back(std::move(photo));
  }
  s.light = uniform_vec(r, Vec(-0.6, -1.0, -0.6), Vec(0.6, -0.4, 0.2)).normalized();
  s.ambient = r.uniform(0.4, 0.6);
  s.diffuse = r.uniform(0.6, 0.9);
  s.tint = white_balance(r, 0.9, 1.1, 0.85, 1.1);
  return s;
}

Material plain(const Vec& albedo) {
  Material m;
  m.albedo = albedo;
  return m;
}

std::unique_ptr<Capsule> capsule(const Vec& a, const Vec& b, double radius, const Material& m) {
  auto c = std::make_unique<Capsule>();
  c->a = a;
  c->b = b;
  c->radius = radius;
  c->material = m;
  return c;
}

std::unique_ptr<Ellipsoid> ellipsoid(const Vec& centre, const Vec& radii, const Material& m) {
  auto e = std::make_unique<Ellipsoid>();
  e->centre = centre;
  e->axes = Eigen::Matrix3d::Identity();
  e->radii = radii;
  e->material = m;
  return e;
}

// A shirt or a sleeve: plain, striped, or black (black clothes lose the projector's pattern).
Material clothes(Random& r) {
  Material m = plain(random_color(r));
  if (r.uniform() < 0.35) {
    m.texture = Texture::Stripes;
    m.second = random_color(r);
  }
  if (r.uniform() < 0.1) {
    m.albedo = Vec(0.04, 0.04, 0.05);
    m.dark = 0.5;
  }
  return m;
}

// A room behind a person `distance` metres from the camera: a wall, a ceiling, furniture
// (cubicle panels, cabinets, shelves; some wood-colored, as skin is).
void add_room(StaticScene& s, double distance, Random& r) {
  auto wall = std::make_unique<Plane>();
  wall->point = Vec(0, 0, r.uniform(2.2, 3.6));
  wall->normal = Vec(0, 0, -1);
  wall->u_axis = Vec(1, 0, 0);
  wall->v_axis = Vec(0, 1, 0);
  const double grey = r.uniform(0.55, 0.9);
  wall->material.albedo = grey * white_balance(r, 0.9, 1.1, 0.85, 1.1);
  s.shapes.push_back(std::move(wall));
  auto ceiling = std::make_unique<Plane>();
  ceiling->point = Vec(0, -r.uniform(0.9, 1.4), 0);
  ceiling->normal = Vec(0, 1, 0);
  ceiling->u_axis = Vec(1, 0, 0);
  ceiling->v_axis = Vec(0, 0, 1);
  ceiling->material.albedo = Vec::Constant(r.uniform(0.7, 0.95));
  s.shapes.push_back(std::move(ceiling));
  const int furniture = 3 + static_cast<int>(r.below(5));
  for (int i = 0; i < furniture; ++i) {
    auto b = std::make_unique<Box>();
    b->half = uniform_vec(r, Vec(0.1, 0.1, 0.05), Vec(0.5, 0.5, 0.3));
    b->axes = Eigen::Matrix3d::Identity();
    b->centre = uniform_vec(r, Vec(-1.3, -0.3, distance + 0.6), Vec(1.3, 0.7, 3.0));
    b->material.albedo =
        r.uniform() < 0.3 ? skin_tone(r) : random_color(r);  // wood looks like skin
    if (r.uniform() < 0.3) {
      b->material.texture = Texture::Stripes;
      b->material.second = random_color(r);
    }
    s.shapes.push_back(std::move(b));
  }
}

// A person seated 0.75-1.25 m in front of the camera in an office or a room: a wall and furniture
// behind, a desk edge below; the face, neck and (with short sleeves) the forearms in skin tones,
// like the hand; one upper arm raised toward the camera (its forearm and hand come per frame).
StaticScene build_person_scene(Random& r) {
  StaticScene s;
  s.skin = skin_tone(r);
  const double distance = r.uniform(0.75, 1.25), x0 = r.uniform(-0.12, 0.12),
               head_y = r.uniform(-0.2, -0.06);
  add_room(s, distance, r);
  auto desk = std::make_unique<Box>();
  desk->half = Vec(0.9, 0.02, 0.3);
  desk->axes = Eigen::Matrix3d::Identity();
  const double desk_forward = r.uniform(0.1, 0.3), desk_down = r.uniform(0.62, 0.8),
               desk_across = r.uniform(-0.2, 0.2);
  desk->centre = Vec(desk_across, head_y + desk_down, distance - desk_forward);
  desk->material.albedo = r.below(2) ? skin_tone(r) : random_color(r);
  desk->material.texture = r.below(2) ? Texture::Wood : Texture::Plain;
  s.shapes.push_back(std::move(desk));
  // The person. Skin that is not the hand is labelled non-hand.
  Material skin = plain(s.skin);
  const Material shirt = clothes(r);
  const bool short_sleeves = r.uniform() < 0.5;
  const Material sleeve = short_sleeves ? skin : shirt;
  s.shapes.push_back(
      ellipsoid(Vec(x0, head_y, distance + 0.06), Vec(0.075, 0.1, 0.09), skin));  // head
  s.shapes.push_back(ellipsoid(Vec(x0, head_y - 0.035, distance + 0.085), Vec(0.082, 0.085, 0.09),
                               plain(Vec::Constant(r.uniform(0.03, 0.3)))));  // hair
  s.shapes.push_back(capsule(Vec(x0, head_y + 0.07, distance + 0.08),
                             Vec(x0, head_y + 0.16, distance + 0.08), 0.048, skin));
  s.shapes.push_back(
      ellipsoid(Vec(x0, head_y + 0.42, distance + 0.12), Vec(0.2, 0.3, 0.12), shirt));  // torso
  s.person.side = r.below(2) ? 1.0 : -1.0;
  s.person.distance = distance;
  s.person.forearm = short_sleeves ? skin : shirt;
  s.person.shoulder = Vec(x0 + 0.17 * s.person.side, head_y + 0.2, distance + 0.1);
  const double elbow_forward = r.uniform(0.0, 0.12), elbow_down = r.uniform(0.38, 0.5),
               elbow_out = r.uniform(0.17, 0.27);
  s.person.elbow =
      Vec(x0 + s.person.side * elbow_out, head_y + elbow_down, distance - elbow_forward);
  s.shapes.push_back(capsule(s.person.shoulder, s.person.elbow, 0.045, shirt));
  // The other arm hangs down, its forearm forward and out of the image.
  const Vec idle_shoulder(x0 - 0.17 * s.person.side, head_y + 0.2, distance + 0.1);
  const Vec idle_elbow(x0 - 0.21 * s.person.side, head_y + 0.48, distance + 0.08);
  s.shapes.push_back(capsule(idle_shoulder, idle_elbow, 0.045, shirt));
  s.shapes.push_back(
      capsule(idle_elbow, idle_elbow + Vec(0.1 * s.person.side, 0.3, -0.3), 0.035, sleeve));
  // Light from above and in front, so that faces are lit.
  s.light = uniform_vec(r, Vec(-0.5, 0.3, 0.3), Vec(0.5, 0.9, 0.9)).normalized();
  s.ambient = r.uniform(0.4, 0.6);
  s.diffuse = r.uniform(0.5, 0.8);
  s.tint = white_balance(r, 0.85, 1.15, 0.8, 1.15);
  return s;
}

// A person at a desk, typing or at the mouse (SceneFamily::Desk), as a camera on the desk or on a
// robot beside it sees them: from the front or from the side (up to about 70 degrees), pitched
// 10-45 degrees down, the hands 0.35-1 m away, so that they are often nearer than the camera
// measures; a keyboard (dark plastic, which loses the projector's pattern now and then), a mouse
// and objects on the desk, the room behind; the face, neck and bare forearms in skin tones.
StaticScene build_desk_scene(Random& r) {
  StaticScene s;
  s.skin = skin_tone(r);
  const double tilt = r.uniform(0.18, 0.8), yaw = r.uniform(-1.2, 1.2);
  const Vec up = Vec(0, -std::cos(tilt), -std::sin(tilt)).normalized();
  Vec ahead = up.cross(Vec(1, 0, 0)).normalized();
  if (ahead.z() < 0) ahead = -ahead;
  // The desk's frame turned by `yaw` about the vertical: x along the keyboard, forward from the
  // keyboard to the person.
  s.table.up = up;
  s.table.x = std::cos(yaw) * Vec(1, 0, 0) + std::sin(yaw) * ahead;
  s.table.forward = -std::sin(yaw) * Vec(1, 0, 0) + std::cos(yaw) * ahead;
  // Frame the point between the hands and the shoulders, 0.6-1.2 m away.
  const double centre_y = r.uniform(-0.05, 0.12), centre_x = r.uniform(-0.12, 0.12);
  const Vec centre = r.uniform(0.6, 1.2) * Vec(centre_x, centre_y, 1).normalized();
  s.table.origin = centre - 0.25 * s.table.forward - 0.25 * s.table.up;
  s.min_range = r.uniform(0.35, 0.5);

  add_room(s, s.table.at(0, 0.45, 0).z(), r);
  auto box = [&](double u, double v, double h, const Vec& half, double yaw_on_desk,
                 const Material& m) {
    auto b = std::make_unique<Box>();
    b->half = half;
    b->axes = s.table.axes(yaw_on_desk);
    b->centre = s.table.at(u, v, h);
    b->material = m;
    s.shapes.push_back(std::move(b));
  };
  auto oriented = [&](const Vec& centre_at, const Vec& radii, const Material& m) {
    auto e = ellipsoid(centre_at, radii, m);
    e->axes = s.table.axes(0);
    s.shapes.push_back(std::move(e));
  };
  Material desk = plain(r.uniform() < 0.3 ? skin_tone(r) : table_color(r));
  if (r.below(2)) desk.texture = Texture::Wood;
  box(0, 0.15, -0.015, Vec(r.uniform(0.6, 0.9), 0.4, 0.015), 0, desk);
  Material keys = plain(Vec::Constant(r.uniform(0.04, 0.45)));
  keys.texture = Texture::Keys;
  keys.second = keys.albedo * 0.5;
  keys.dark = keys.albedo.x() < 0.15 ? 0.4 : 0.1;
  const double keyboard_yaw = r.uniform(-0.15, 0.15);
  box(0, 0, 0.012, Vec(0.21, 0.075, 0.012), keyboard_yaw, keys);
  s.typist.mouse_u = -r.uniform(0.3, 0.36);  // at the person's right
  s.typist.mouse_v = r.uniform(-0.03, 0.05);
  oriented(s.table.at(s.typist.mouse_u, s.typist.mouse_v, 0.0), Vec(0.032, 0.055, 0.02),
           plain(random_color(r)));
  const int objects = static_cast<int>(r.below(4));
  for (int i = 0; i < objects; ++i) {
    const double u = (r.below(2) ? 1 : -1) * r.uniform(0.42, 0.6);
    Material m = plain(r.uniform() < 0.3 ? skin_tone(r) : random_color(r));
    const double object_yaw = r.uniform(0, 3.14159), v = r.uniform(-0.2, 0.2);
    add_table_object(s, u, v, object_yaw, m, r);
  }

  // The person, facing the keyboard (along -forward), seated on the desk's far side.
  const Material skin = plain(s.skin);
  const Material shirt = clothes(r);
  s.typist.forearm = r.uniform() < 0.4 ? skin : (r.uniform() < 0.5 ? shirt : clothes(r));
  oriented(s.table.at(0, 0.45, 0.22), Vec(0.19, 0.12, 0.32), shirt);  // torso
  oriented(s.table.at(0, 0.47, 0.68), Vec(0.075, 0.09, 0.1), skin);   // head
  oriented(s.table.at(0, 0.5, 0.71), Vec(0.082, 0.09, 0.085),
           plain(Vec::Constant(r.uniform(0.03, 0.3))));  // hair
  s.shapes.push_back(capsule(s.table.at(0, 0.46, 0.5), s.table.at(0, 0.46, 0.6), 0.045, skin));
  Material chair = plain(Vec::Constant(r.uniform(0.05, 0.3)));
  box(0, 0.64, 0.2, Vec(0.23, 0.04, 0.35), 0, chair);
  for (int k = 0; k < 2; ++k) {
    const double out = k == 0 ? -1 : 1;  // the person's right arm is on the desk's -x side
    const Vec shoulder = s.table.at(0.17 * out, 0.43, 0.45);
    const Vec elbow = uniform_vec(r, Vec(0.2, 0.22, 0.1), Vec(0.26, 0.32, 0.2));
    s.typist.elbows[static_cast<std::size_t>(k)] =
        s.table.at(out * elbow.x(), elbow.y(), elbow.z());
    s.shapes.push_back(
        capsule(shoulder, s.typist.elbows[static_cast<std::size_t>(k)], 0.045, shirt));
  }
  // Light from above, now and then dim.
  const double light_forward = r.uniform(-0.6, 0.6), light_across = r.uniform(-0.6, 0.6);
  s.light = (-up + Vec(light_across, 0, light_forward)).normalized();
  s.ambient = r.uniform(0.3, 0.6);
  s.diffuse = r.uniform(0.4, 0.8);
  s.tint = white_balance(r, 0.85, 1.15, 0.8, 1.15);
  return s;
}

// How a hand's fingers bend: per finger (index to little) and the thumb, radians over the
// finger's three parts; how far the fingers fan out.
struct HandShape {
  std::array<double, 4> curl{};
  double thumb_curl = 0.2;
  double spread = 0.03;
  bool mirrored = false;  // a left hand: the thumb on the other side of the palm
};

// A hand at `wrist`: fingers along `forward`, the thumb on the `side` side, fingers curling
// toward the palm (side x forward); the palm, then `forearm`, then the palm and the fingers.
void add_hand_shape(const Vec& wrist, const Vec& forward, const Vec& side,
                    std::unique_ptr<Shape> forearm, const HandShape& shape, const Material& skin,
                    Random& r, std::vector<std::unique_ptr<Shape>>& shapes) {
  const Vec palm_side = side.cross(forward).normalized();
  const Vec thumb_side = shape.mirrored ? Vec(-side) : side;
  auto palm = std::make_unique<Ellipsoid>();
  palm->centre = wrist + 0.045 * forward;
  palm->axes.col(0) = forward;
  palm->axes.col(1) = side;
  palm->axes.col(2) = -palm_side;
  palm->radii = Vec(0.05, 0.042, 0.016);
  palm->material = skin;
  shapes.push_back(std::move(palm));
  shapes.push_back(std::move(forearm));

  auto finger = [&](const Vec& base, const Vec& direction, double length, double radius,
                    double bend) {
    Vec at = base, dir = direction;
    const double parts[3] = {0.45, 0.32, 0.23};
    for (double part : parts) {
      dir = (std::cos(bend) * dir + std::sin(bend) * palm_side).normalized();
      auto c = std::make_unique<Capsule>();
      c->a = at;
      c->b = at + part * length * dir;
      c->radius = radius;
      c->material = skin;
      at = c->b;
      shapes.push_back(std::move(c));
      radius *= 0.92;
    }
  };
  const double offsets[4] = {0.027, 0.009, -0.009, -0.026};
  const double lengths[4] = {0.075, 0.085, 0.08, 0.065};
  for (int f = 0; f < 4; ++f) {
    const Vec base = wrist + 0.088 * forward + offsets[f] * thumb_side;
    const Vec direction = (forward + (1.5 - f) * shape.spread * thumb_side).normalized();
    finger(base, direction, lengths[f], 0.0085,
           shape.curl[static_cast<std::size_t>(f)] / 3.0 * (0.9 + 0.2 * r.uniform()));
  }
  finger(wrist + 0.03 * forward + 0.035 * thumb_side, (forward + 1.1 * thumb_side).normalized(),
         0.065, 0.0105, shape.thumb_curl / 3.0);
}

// Adds the right hand and forearm: palm down, fingers forward and to the left, the forearm
// leaving the image at the bottom right.
void add_hand(const StaticScene& s, HandPose pose, Random& r,
              std::vector<std::unique_ptr<Shape>>& shapes) {
  Material skin;
  skin.albedo = s.skin;
  skin.hand = true;
  double u = r.uniform(0.0, 0.15), v = r.uniform(-0.1, 0.08), height = r.uniform(0.04, 0.14);
  double curl = 0.15, index_curl = 0.15, thumb_curl = 0.2;
  const Placed* target = nullptr;
  if (pose == HandPose::Pointing) {
    curl = 1.3;
    index_curl = 0.1;
    thumb_curl = 0.9;
  }
  if ((pose == HandPose::Grasping || pose == HandPose::Touching) && !s.objects.empty()) {
    target = &s.objects[r.below(s.objects.size())];
  }
  if (pose == HandPose::Grasping) {
    curl = index_curl = 0.9;
    thumb_curl = 0.6;
    if (target) {  // the hand wraps the object from its right side, just above its middle
      u = target->u + target->radius + 0.04;
      v = target->v - 0.03;
      height = std::max(0.03, target->height * 0.6);
    }
  }
  if (pose == HandPose::Touching) {
    curl = index_curl = 0.55;
    if (target && r.below(2)) {  // fingertips on top of an object
      u = target->u + 0.05;
      v = target->v - 0.06;
      height = target->height + 0.035;
    } else {  // fingertips on the table
      height = 0.04;
    }
  }
  const double yaw = r.uniform(1.9, 2.5);  // fingers pointing forward-left
  const Vec forward = std::cos(yaw) * s.table.x + std::sin(yaw) * s.table.forward;
  const Vec side =
      s.table.up.cross(forward).normalized();  // thumb side for a right hand, palm down
  const Vec wrist = s.table.at(u, v, height);

  auto forearm = std::make_unique<Capsule>();
  forearm->a = wrist - 0.01 * forward;
  forearm->b = wrist - 0.6 * forward + 0.12 * s.table.up;  // leaves the image
  forearm->radius = 0.028;
  forearm->material = skin;
  HandShape shape;
  shape.curl = {index_curl, curl, curl, curl};
  shape.thumb_curl = thumb_curl;
  shape.spread = pose == HandPose::Open ? 0.12 : 0.03;
  add_hand_shape(wrist, forward, side, std::move(forearm), shape, skin, r, shapes);

  if (pose == HandPose::Occluded) {  // an object in front of the hand, between it and the camera
    auto b = std::make_unique<Box>();
    b->half = Vec(0.05, 0.025, r.uniform(0.04, 0.08));
    b->axes = s.table.axes(yaw);
    b->centre = s.table.at(u + 0.02, v - 0.1, b->half.z());
    b->material.albedo = random_color(r);
    shapes.push_back(std::move(b));
  }
}

// The raised forearm and hand of a person facing the camera, in front of the body: open, pointing,
// a V, or a fist that sometimes holds an object.
void add_raised_hand(const StaticScene& s, HandPose pose, Random& r,
                     std::vector<std::unique_ptr<Shape>>& shapes) {
  const Person& person = s.person;
  Material skin = plain(s.skin);
  skin.hand = true;
  const Vec reach = uniform_vec(r, Vec(-0.04, 0.12, 0.12), Vec(0.14, 0.3, 0.32));
  const Vec wrist(person.elbow.x() - person.side * reach.x(), person.elbow.y() - reach.y(),
                  person.distance - reach.z());
  const double lift = r.uniform(0.2, 0.8), sway = r.uniform(-0.3, 0.3);
  const Vec forward = ((wrist - person.elbow).normalized() + Vec(sway, -lift, 0)).normalized();
  Vec side = forward.cross(Vec(0, 0, 1)).normalized();
  if (r.below(2)) side = -side;  // palm or back of the hand toward the camera
  HandShape shape;
  switch (pose) {
    case HandPose::Pointing:
      shape.curl = {0.1, 1.4, 1.4, 1.4};
      shape.thumb_curl = 0.9;
      break;
    case HandPose::Touching:  // a V
      shape.curl = {0.1, 0.1, 1.4, 1.4};
      shape.thumb_curl = 0.9;
      shape.spread = 0.1;
      break;
    case HandPose::Grasping:
      shape.curl = {1.5, 1.5, 1.5, 1.5};
      shape.thumb_curl = 1.0;
      break;
    default:
      shape.curl = {0.15, 0.15, 0.15, 0.15};
      shape.spread = r.uniform(0.03, 0.15);
  }
  add_hand_shape(wrist, forward, side,
                 capsule(person.elbow, wrist - 0.01 * forward, 0.03, person.forearm), shape, skin,
                 r, shapes);
  if (pose != HandPose::Grasping) return;
  if (r.below(2)) {  // a pen, a phone, a cup's handle: through the fist
    const Vec centre = wrist + 0.06 * forward;
    Material held = plain(r.uniform() < 0.3 ? skin_tone(r) : random_color(r));
    shapes.push_back(
        capsule(centre - 0.08 * side, centre + 0.08 * side, r.uniform(0.01, 0.025), held));
  } else if (r.below(2)) {  // a mug or a bottle held by its body, the fingers around it
    const double radius = r.uniform(0.03, 0.045), half = r.uniform(0.04, 0.08);
    const Vec palm_side = side.cross(forward).normalized();
    const Vec centre = wrist + 0.06 * forward + 0.7 * radius * palm_side;
    const double pick = r.uniform();
    Vec color;  // red and skin-colored ones too
    if (pick < 0.3) {
      const double green = r.uniform(0.05, 0.2), red = r.uniform(0.6, 0.9);
      color = Vec(red, green, 0.1);
    } else {
      color = pick < 0.5 ? skin_tone(r) : random_color(r);
    }
    const Material held = plain(color);
    auto mug = capsule(centre - half * side, centre + half * side, radius, held);
    mug->round_ends = false;
    shapes.push_back(std::move(mug));
  }
}

// Both hands of the person at the desk, with their forearms: typing (fingers curled onto the
// keys), the right hand on the mouse while the left types (Grasping), or one hand lifted open
// above the keyboard (Open). The person's left hand is a mirrored right hand.
void add_desk_hands(const StaticScene& s, HandPose pose, Random& r,
                    std::vector<std::unique_ptr<Shape>>& shapes) {
  const TableFrame& t = s.table;
  Material skin = plain(s.skin);
  skin.hand = true;
  const std::size_t lifted = r.below(2);
  for (std::size_t k = 0; k < 2; ++k) {
    const double out = k == 0 ? -1 : 1;
    double u = out * r.uniform(0.05, 0.13), v = r.uniform(0.04, 0.09), height = 0.05;
    HandShape shape;
    const double curl = r.uniform(0.6, 1.0);
    shape.curl = {curl, curl * r.uniform(0.8, 1.2), curl, curl * r.uniform(0.8, 1.2)};
    shape.thumb_curl = 0.5;
    shape.mirrored = k == 1;
    Vec forward = (-t.forward - 0.25 * out * t.x).normalized();
    if (pose == HandPose::Grasping && k == 0) {  // the right hand on the mouse
      u = s.typist.mouse_u;
      v = s.typist.mouse_v + 0.075;
      height = 0.04;
      forward = -t.forward;
      shape.curl = {0.35, 0.35, 0.45, 0.5};
    }
    if (pose == HandPose::Open && k == lifted) {
      height = r.uniform(0.08, 0.16);
      shape.curl = {0.15, 0.15, 0.15, 0.15};
      shape.spread = r.uniform(0.03, 0.12);
      forward = (forward + Vec(t.up * r.uniform(0.0, 0.5))).normalized();
    }
    const Vec wrist = t.at(u, v, height);
    add_hand_shape(wrist, forward, t.up.cross(forward).normalized(),
                   capsule(s.typist.elbows[k], wrist - 0.01 * forward, 0.03, s.typist.forearm),
                   shape, skin, r, shapes);
  }
}

// What a Kinect-like camera adds to a person scene's frame: depth registered a few pixels off
// the color (`shift`), exposure, motion blur and JPEG compression of the color.
void camera_artifacts(Frame& frame, std::vector<cv::Mat>& extra_depths, const cv::Point& shift,
                      Random& r) {
  auto shifted = [&](const cv::Mat& depth) {
    cv::Mat out(depth.size(), depth.type(), cv::Scalar(0));
    const cv::Rect all(0, 0, depth.cols, depth.rows);
    const cv::Rect to = (all + shift) & all;
    depth(to - shift).copyTo(out(to));
    return out;
  };
  frame.depth = shifted(frame.depth);
  for (cv::Mat& d : extra_depths) d = shifted(d);
  const double offset = r.uniform(-12, 12), gain = r.uniform(0.75, 1.25);
  frame.color.convertTo(frame.color, -1, gain, offset);
  if (r.uniform() < 0.25) {  // the hand or the camera moved during the exposure
    const int length = 3 + 2 * static_cast<int>(r.below(3));
    cv::Mat kernel = cv::Mat::zeros(length, length, CV_32F);
    if (r.below(2))
      kernel.row(length / 2).setTo(1.0f / length);
    else
      kernel.col(length / 2).setTo(1.0f / length);
    cv::filter2D(frame.color, frame.color, -1, kernel);
  }
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", frame.color, jpeg,
               {cv::IMWRITE_JPEG_QUALITY, 60 + static_cast<int>(r.below(36))});
  frame.color = cv::imdecode(jpeg, cv::IMREAD_COLOR);
}

struct Render {
  cv::Mat color, exact_mask;
  std::vector<cv::Mat> depths;
};

Render render(const std::vector<const Shape*>& shapes_view, const StaticScene& s,
              const SceneParameters& p, int captures, Random& r) {
  Scene scene;
  scene.light = s.light;
  scene.ambient = s.ambient;
  scene.diffuse = s.diffuse;
  scene.tint = s.tint;
  // The scene borrows the shapes: wrap them without ownership.
  struct Borrowed : Shape {
    const Shape* shape;
    explicit Borrowed(const Shape* s) : shape(s) { material = s->material; }
    Hit intersect(const Vec& o, const Vec& d) const override { return shape->intersect(o, d); }
  };
  for (const Shape* shape : shapes_view) scene.shapes.push_back(std::make_unique<Borrowed>(shape));

  const double f = p.focal_length * p.cols / 640.0;
  const double cx = (p.cols - 1) / 2.0, cy = (p.rows - 1) / 2.0;
  const Vec projector(0.075, 0, 0);  // the pattern projector sits beside the camera
  Render out;
  out.color.create(p.rows, p.cols, CV_8UC3);
  out.exact_mask.create(p.rows, p.cols, CV_8U);
  cv::Mat z(p.rows, p.cols, CV_64F, cv::Scalar(0));
  cv::Mat lost(p.rows, p.cols, CV_8U, cv::Scalar(0));
  cv::Mat dark(p.rows, p.cols, CV_64F, cv::Scalar(0));
  for (int y = 0; y < p.rows; ++y)
    for (int x = 0; x < p.cols; ++x) {
      const Vec d((x - cx) / f, (y - cy) / f, 1.0);
      const auto [shape, hit] = scene.cast(Vec::Zero(), d);
      cv::Vec3b& pixel = out.color.at<cv::Vec3b>(y, x);
      if (!shape) {
        pixel = cv::Vec3b(30, 30, 30);
        out.exact_mask.at<std::uint8_t>(y, x) = 255;
        lost.at<std::uint8_t>(y, x) = 1;
        continue;
      }
      const Vec point = hit.t * d;
      const Vec a = albedo_at(shape->material, hit);
      const double shade =
          scene.ambient + scene.diffuse * std::max(0.0, hit.normal.dot(-scene.light)) *
                              (scene.blocked(point, point - 2.0 * scene.light) ? 0.35 : 1.0);
      for (int c = 0; c < 3; ++c) {
        const double v = a[c] * shade * scene.tint[c] * 255.0 + 4.0 * r.normal();
        pixel[2 - c] = static_cast<std::uint8_t>(std::clamp(std::lround(v), 0l, 255l));
      }
      out.exact_mask.at<std::uint8_t>(y, x) = shape->material.hand ? 128 : 255;
      z.at<double>(y, x) = point.z();
      dark.at<double>(y, x) = shape->material.dark;
      if (scene.blocked(projector, point))
        lost.at<std::uint8_t>(y, x) = 1;  // the projector's shadow
    }
  // Depth edges lose the pattern now and then.
  cv::Mat edges(p.rows, p.cols, CV_8U, cv::Scalar(0));
  for (int y = 1; y + 1 < p.rows; ++y)
    for (int x = 1; x + 1 < p.cols; ++x) {
      const double c = z.at<double>(y, x);
      const double dx = std::abs(z.at<double>(y, x + 1) - c),
                   dy = std::abs(z.at<double>(y + 1, x) - c);
      edges.at<std::uint8_t>(y, x) = std::max(dx, dy) > 0.03;
    }
  // Structured-light depth: disparity f b / z quantised to 1/8 px, with noise: the step grows as
  // z^2.
  const double baseline = 0.075;
  for (int k = 0; k < captures; ++k) {
    cv::Mat depth(p.rows, p.cols, CV_16U, cv::Scalar(0));
    for (int y = 0; y < p.rows; ++y)
      for (int x = 0; x < p.cols; ++x) {
        const double zz = z.at<double>(y, x);
        if (zz <= 0 || zz < s.min_range || zz > 4.5 || lost.at<std::uint8_t>(y, x))
          continue;  // outside a Kinect's range
        if (r.uniform() < dark.at<double>(y, x)) continue;
        if (edges.at<std::uint8_t>(y, x) && r.uniform() < 0.35) continue;
        if (r.uniform() < 0.004) continue;  // speckle
        const double disparity = f * baseline / zz + 0.06 * r.normal();
        const double quantised = std::round(disparity * 8.0) / 8.0;
        if (quantised <= 0) continue;
        depth.at<std::uint16_t>(y, x) = static_cast<std::uint16_t>(
            std::clamp(std::lround(1000.0 * f * baseline / quantised), 0l, 65535l));
      }
    out.depths.push_back(depth);
  }
  return out;
}

}  // namespace

SyntheticSession generate_session(const SceneParameters& p, int frames, std::uint64_t seed) {
  if (p.rows < 16 || p.cols < 16)
    detail::fail("generated scenes: the image must be at least 16x16");
  if (frames < 0) detail::fail("generated scenes: the frame count must not be negative");
  if (p.captures < 1) detail::fail("generated scenes: at least one capture per frame");
  Random r(seed);
  const bool person = p.family == SceneFamily::Person, desk = p.family == SceneFamily::Desk;
  const StaticScene s = person ? build_person_scene(r)
                        : desk ? build_desk_scene(r)
                               : build_static_scene(p.family, r);
  // Person and desk scenes: depth registered up to 3 px off the color (scaled with the image).
  const double px = p.cols / 640.0;
  cv::Point shift(0, 0);
  if (person || desk) {
    shift.y = static_cast<int>(std::lround(r.uniform(-3, 3) * px));
    shift.x = static_cast<int>(std::lround(r.uniform(-3, 3) * px));
  }
  Intrinsics intrinsics;
  intrinsics.fx = intrinsics.fy = p.focal_length * p.cols / 640.0;
  intrinsics.cx = (p.cols - 1) / 2.0;
  intrinsics.cy = (p.rows - 1) / 2.0;

  std::vector<const Shape*> fixed;
  for (const auto& shape : s.shapes) fixed.push_back(shape.get());
  SyntheticSession session;
  {
    Render ref = render(fixed, s, p, p.captures, r);
    session.reference.color = ref.color;
    session.reference.depth = ref.depths[0];
    session.reference.intrinsics = intrinsics;
    session.extra_reference_captures.assign(ref.depths.begin() + 1, ref.depths.end());
  }
  const HandPose mixed[] = {HandPose::Open, HandPose::Pointing, HandPose::Grasping,
                            HandPose::Touching, HandPose::Occluded};
  const HandPose color_favoured[] = {HandPose::Touching, HandPose::Grasping, HandPose::Occluded};
  const HandPose depth_favoured[] = {HandPose::Open, HandPose::Pointing};
  const HandPose raised[] = {HandPose::Open, HandPose::Pointing, HandPose::Grasping,
                             HandPose::Touching};
  const HandPose at_desk[] = {HandPose::Touching, HandPose::Grasping, HandPose::Open};
  for (int i = 0; i < frames; ++i) {
    HandPose pose = mixed[i % 5];
    if (p.family == SceneFamily::ColorFavoured) pose = color_favoured[i % 3];
    if (p.family == SceneFamily::DepthFavoured) pose = depth_favoured[i % 2];
    if (person) pose = raised[i % 4];
    if (desk) pose = at_desk[i % 3];
    std::vector<std::unique_ptr<Shape>> hand;
    if (person)
      add_raised_hand(s, pose, r, hand);
    else if (desk)
      add_desk_hands(s, pose, r, hand);
    else
      add_hand(s, pose, r, hand);
    std::vector<const Shape*> all = fixed;
    for (const auto& shape : hand) all.push_back(shape.get());
    Render frame = render(all, s, p, p.captures, r);
    SyntheticFrame out;
    out.frame.color = frame.color;
    out.frame.depth = frame.depths[0];
    out.frame.intrinsics = intrinsics;
    out.extra_depth_captures.assign(frame.depths.begin() + 1, frame.depths.end());
    if (person || desk) camera_artifacts(out.frame, out.extra_depth_captures, shift, r);
    out.exact_mask = frame.exact_mask.clone();
    out.exact_mask.setTo(0, out.frame.depth <= kInvalidDepthMm);
    out.pose = pose;
    session.frames.push_back(std::move(out));
  }
  return session;
}

}  // namespace handseg
