// Exact ray-cast renderer (docs/simulator-sensor.md, "Renderer").
//
// Everything is done in the camera optical frame: the ray of pixel (u, v) is X(z) = z * (x_u, y_v, 1)
// with x_u = (u - cx) / fx, y_v = (v - cy) / fy, so the ray parameter is the depth itself.
#include "rgbd_people/sim/render.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>

#include "rgbd_people/core/error.h"

namespace rgbd_people::sim {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

enum class SurfKind : std::uint8_t { Plane, Capsule, Ellipsoid, BoxFace };

/// One surface a pixel may show (a plane, a round primitive, or one face of a box).
struct Surface {
  SurfKind kind = SurfKind::Plane;
  int index = 0;  ///< plane or primitive index
  int face = 0;   ///< box face: axis * 2 + (negative side ? 1 : 0)
};

/// A primitive moved into the camera frame, with what the inner loops need.
struct CamPrim {
  const Primitive* prim = nullptr;
  Eigen::Vector3d a, b;          // capsule ends
  Eigen::Vector3d centre;        // ellipsoid/box centre
  Eigen::Matrix3d rot;           // ellipsoid/box rotation (camera <- local)
  Eigen::Matrix3d to_unit;       // ellipsoid: diag(1/radii) * rot^T
  int slot = -1;                 // person slot or -1
  int surface = -1;              // first surface id
  double zmin = 0.0;             // nearest depth of the bounding box
};

std::uint32_t hash3(std::int64_t x, std::int64_t y, std::int64_t z) {
  std::uint64_t h = static_cast<std::uint64_t>(x) * 0x9E3779B97F4A7C15ULL ^
                    static_cast<std::uint64_t>(y) * 0xC2B2AE3D27D4EB4FULL ^
                    static_cast<std::uint64_t>(z) * 0x165667B19E3779F9ULL;
  h ^= h >> 31;
  h *= 0xD6E8FEB86659FD93ULL;
  h ^= h >> 32;
  return static_cast<std::uint32_t>(h);
}

cv::Vec3b mix(const cv::Vec3b& c1, const cv::Vec3b& c2, double t) {
  cv::Vec3b r;
  for (int k = 0; k < 3; ++k) r[k] = cv::saturate_cast<std::uint8_t>(c1[k] + (c2[k] - c1[k]) * t);
  return r;
}

/// Albedo of a material at texture coordinates (s, t, w) (metres on the surface).
cv::Vec3b albedo(const Material& m, double s, double t, double w, double stripe_coord) {
  if (m.texture == 0 || !(m.texture_scale > 0)) return m.bgr;
  const double inv = 1.0 / m.texture_scale;
  const auto fs = static_cast<std::int64_t>(std::floor(s * inv));
  const auto ft = static_cast<std::int64_t>(std::floor(t * inv));
  const auto fw = static_cast<std::int64_t>(std::floor(w * inv));
  switch (m.texture) {
    case 1: return (static_cast<std::int64_t>(std::floor(stripe_coord * inv)) & 1) ? m.bgr2 : m.bgr;
    case 2: return ((fs + ft + fw) & 1) ? m.bgr2 : m.bgr;
    case 3: return mix(m.bgr, m.bgr2, (hash3(fs, ft, fw) & 0xFFFF) / 65535.0);
    default: return m.bgr;
  }
}

/// Albedo of a face (texture 4) at the point q of an ellipsoid of radii `rad` (its own frame: x
/// forward, y across, z up): skin (bgr) with eyes and brows (bgr2, irises darker), darker eye
/// sockets and nose sides, nostrils and a reddish mouth at the material's face features; the back
/// half is plain skin. Drawn to be seen by a frontal-face detector (dark eyes and brows over lighter
/// cheeks, a lighter nose bridge), not to look real.
cv::Vec3b faceAlbedo(const Material& m, const Eigen::Vector3d& q, const Eigen::Vector3d& rad) {
  if (q.x() <= 0) return m.bgr;
  const double u = std::abs(q.y() / rad.y()), v = q.z() / rad.z();
  const auto& f = m.face;
  const double eye_u = f[0], eye_v = f[1], eye_r = f[2], brow_v = f[3], mouth_v = f[4], mouth_r = f[5];
  auto inside = [](double a, double b) { return a * a + b * b < 1.0; };
  const cv::Vec3d skin(m.bgr[0], m.bgr[1], m.bgr[2]);
  const cv::Vec3d dark(0.5 * m.bgr2[0] + 20, 0.5 * m.bgr2[1] + 18, 0.5 * m.bgr2[2] + 18);
  cv::Vec3d c = skin;
  const double eu = (u - eye_u) / eye_r, ev = (v - eye_v) / (0.47 * eye_r);
  if (inside(eu, ev)) {
    c = inside(eu / 0.45, ev) ? 0.6 * dark : dark;  // iris and pupil, the eye
  } else if (inside((u - eye_u) / (1.6 * eye_r), (v - eye_v - 0.02) / (1.22 * eye_r))) {
    c = 0.78 * skin;  // the socket around it
  }
  if (std::abs(v - brow_v) < 0.045 && std::abs(u - eye_u) < 1.15 * eye_r) c = dark;
  if (inside((u - 0.09) / 0.05, (v - (mouth_v + 0.25)) / 0.035)) c = cv::Vec3d(0.4 * skin[0], 0.35 * skin[1], 0.35 * skin[2]);
  if (u > 0.07 && u < 0.13 && v > mouth_v + 0.27 && v < eye_v - 0.04) c = 0.85 * skin;  // nose sides
  if (inside(u / mouth_r, (v - mouth_v) / 0.055)) c = cv::Vec3d(0.5 * skin[0], 0.45 * skin[1], 0.62 * skin[2]);
  return {cv::saturate_cast<std::uint8_t>(c[0]), cv::saturate_cast<std::uint8_t>(c[1]), cv::saturate_cast<std::uint8_t>(c[2])};
}

/// Nearest intersection depth of the ray z * d with a capsule (a, b, r); +inf when missed.
inline double hitCapsule(const Eigen::Vector3d& d, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                         double r) {
  const Eigen::Vector3d ba = b - a;
  const Eigen::Vector3d oa = -a;
  const double baba = ba.dot(ba);
  const double dd = d.dot(d);
  if (baba > 1e-18) {
    const double bard = ba.dot(d), baoa = ba.dot(oa), rdoa = d.dot(oa), oaoa = oa.dot(oa);
    const double A = baba * dd - bard * bard;
    const double B = baba * rdoa - baoa * bard;
    const double C = baba * oaoa - baoa * baoa - r * r * baba;
    const double h = B * B - A * C;
    if (h < 0) return kInf;
    if (A > 1e-18) {
      const double t = (-B - std::sqrt(h)) / A;
      const double y = baoa + t * bard;
      if (y > 0 && y < baba) return t;
      const Eigen::Vector3d oc = (y <= 0) ? oa : Eigen::Vector3d(-b);
      const double bb = d.dot(oc), cc = oc.dot(oc) - r * r;
      const double hs = bb * bb - dd * cc;
      if (hs < 0) return kInf;
      return (-bb - std::sqrt(hs)) / dd;
    }
    // Ray parallel to the axis: the nearer end sphere.
    const Eigen::Vector3d oc = (bard > 0) ? oa : Eigen::Vector3d(-b);
    const double bb = d.dot(oc), cc = oc.dot(oc) - r * r;
    const double hs = bb * bb - dd * cc;
    return hs < 0 ? kInf : (-bb - std::sqrt(hs)) / dd;
  }
  const double bb = d.dot(oa), cc = oa.dot(oa) - r * r;
  const double hs = bb * bb - dd * cc;
  return hs < 0 ? kInf : (-bb - std::sqrt(hs)) / dd;
}

/// Nearest intersection with the unit sphere of the ray o + z * dl (local, scaled coordinates).
inline double hitUnitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& dl) {
  const double A = dl.dot(dl), B = o.dot(dl), C = o.dot(o) - 1.0;
  const double h = B * B - A * C;
  if (h < 0) return kInf;
  return (-B - std::sqrt(h)) / A;
}

/// A pixel index clamped to [-1, n] before the conversion to int (no overflow for far-off values).
inline int clampIndex(double x, int n) { return static_cast<int>(std::clamp(x, -1.0, double(n))); }

struct Rect {
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // inclusive
  bool empty() const { return u1 < u0 || v1 < v0; }
};

/// Screen rectangle covering a camera-frame axis-aligned box [lo, hi]; the whole image when
/// it reaches behind the near plane.
Rect projectBounds(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Intrinsics& K, double near) {
  Rect r;
  if (hi.z() < near) return r;
  if (lo.z() < near) {
    r.u0 = 0; r.v0 = 0; r.u1 = K.width - 1; r.v1 = K.height - 1;
    return r;
  }
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (int i = 0; i < 8; ++i) {
    const double x = (i & 1) ? hi.x() : lo.x(), y = (i & 2) ? hi.y() : lo.y(), z = (i & 4) ? hi.z() : lo.z();
    const double u = K.fx * x / z + K.cx, v = K.fy * y / z + K.cy;
    umin = std::min(umin, u); umax = std::max(umax, u);
    vmin = std::min(vmin, v); vmax = std::max(vmax, v);
  }
  r.u0 = std::max(0, clampIndex(std::floor(umin), K.width));
  r.u1 = std::min(K.width - 1, clampIndex(std::ceil(umax), K.width));
  r.v0 = std::max(0, clampIndex(std::floor(vmin), K.height));
  r.v1 = std::min(K.height - 1, clampIndex(std::ceil(vmax), K.height));
  if (umax < 0 || vmax < 0 || umin > K.width || vmin > K.height) r.u1 = r.u0 - 1;
  return r;
}

struct Renderer {
  const Intrinsics& K;
  const RenderOptions& opt;
  const int W, H;
  std::vector<double> xs, ys;
  float* depth = nullptr;
  std::vector<int> surf;
  std::vector<std::vector<std::uint8_t>> coverage;
  std::vector<int> covered;

  Renderer(const Intrinsics& k, const RenderOptions& o, float* d)
      : K(k), opt(o), W(k.width), H(k.height), xs(W), ys(H), depth(d), surf(std::size_t(W) * H, -1) {
    for (int u = 0; u < W; ++u) xs[u] = (u - K.cx) / K.fx;
    for (int v = 0; v < H; ++v) ys[v] = (v - K.cy) / K.fy;
  }

  inline void write(int idx, double z, int surface, int slot) {
    if (!(z >= opt.near && z <= opt.far)) return;
    if (slot >= 0 && !coverage[slot][idx]) {
      coverage[slot][idx] = 1;
      ++covered[slot];
    }
    if (z < depth[idx]) {
      depth[idx] = static_cast<float>(z);
      surf[idx] = surface;
    }
  }

  void plane(const Eigen::Vector3d& n, double k, int surface) {
    // n . (z x_u, z y_v, z) = k  ->  z = k / (n.x x_u + n.y y_v + n.z)
    for (int v = 0; v < H; ++v) {
      const double row = n.y() * ys[v] + n.z();
      float* drow = depth + std::size_t(v) * W;
      int* srow = surf.data() + std::size_t(v) * W;
      for (int u = 0; u < W; ++u) {
        const double z = k / (n.x() * xs[u] + row);
        if (z >= opt.near && z <= opt.far && z < drow[u]) {
          drow[u] = static_cast<float>(z);
          srow[u] = surface;
        }
      }
    }
  }

  void capsule(const CamPrim& p) {
    const Eigen::Vector3d lo = p.a.cwiseMin(p.b).array() - p.prim->capsule.radius;
    const Eigen::Vector3d hi = p.a.cwiseMax(p.b).array() + p.prim->capsule.radius;
    const Rect r = projectBounds(lo, hi, K, opt.near);
    const double rad = p.prim->capsule.radius;
    for (int v = r.v0; v <= r.v1; ++v) {
      for (int u = r.u0; u <= r.u1; ++u) {
        const int idx = v * W + u;
        if (p.slot < 0 && p.zmin > depth[idx]) continue;
        const double z = hitCapsule(Eigen::Vector3d(xs[u], ys[v], 1.0), p.a, p.b, rad);
        if (z != kInf) write(idx, z, p.surface, p.slot);
      }
    }
  }

  void ellipsoid(const CamPrim& p) {
    const Eigen::Vector3d ext = (p.rot.cwiseAbs() * p.prim->ellipsoid.radii);
    const Rect r = projectBounds(p.centre - ext, p.centre + ext, K, opt.near);
    const Eigen::Vector3d o = p.to_unit * (-p.centre);
    const Eigen::Vector3d c0 = p.to_unit.col(0), c1 = p.to_unit.col(1), c2 = p.to_unit.col(2);
    for (int v = r.v0; v <= r.v1; ++v) {
      const Eigen::Vector3d rowd = c1 * ys[v] + c2;
      for (int u = r.u0; u <= r.u1; ++u) {
        const int idx = v * W + u;
        if (p.slot < 0 && p.zmin > depth[idx]) continue;
        const double z = hitUnitSphere(o, c0 * xs[u] + rowd);
        if (z != kInf) write(idx, z, p.surface, p.slot);
      }
    }
  }

  void box(const CamPrim& p) {
    const Eigen::Vector3d& h = p.prim->box.half;
    for (int axis = 0; axis < 3; ++axis) {
      for (int side = 0; side < 2; ++side) {
        const Eigen::Vector3d n = p.rot.col(axis) * (side ? -1.0 : 1.0);
        const Eigen::Vector3d f = p.centre + n * h[axis];
        const double k = n.dot(f);
        if (k >= 0) continue;  // back face (camera behind or in its plane)
        const int j = (axis + 1) % 3, l = (axis + 2) % 3;
        const Eigen::Vector3d ej = p.rot.col(j) * h[j], el = p.rot.col(l) * h[l];
        Eigen::Vector3d quad[4] = {f + ej + el, f - ej + el, f - ej - el, f + ej - el};
        // Clip against z >= near (Sutherland-Hodgman with one plane).
        Eigen::Vector3d poly[8];
        int m = 0;
        for (int i = 0; i < 4; ++i) {
          const Eigen::Vector3d& P = quad[i];
          const Eigen::Vector3d& Q = quad[(i + 1) % 4];
          const bool pin = P.z() >= opt.near, qin = Q.z() >= opt.near;
          if (pin) poly[m++] = P;
          if (pin != qin) {
            const double t = (opt.near - P.z()) / (Q.z() - P.z());
            poly[m++] = P + t * (Q - P);
          }
        }
        if (m < 3) continue;
        double px[8], py[8], vmin = 1e300, vmax = -1e300;
        for (int i = 0; i < m; ++i) {
          px[i] = K.fx * poly[i].x() / poly[i].z() + K.cx;
          py[i] = K.fy * poly[i].y() / poly[i].z() + K.cy;
          vmin = std::min(vmin, py[i]);
          vmax = std::max(vmax, py[i]);
        }
        const int v0 = std::max(0, clampIndex(std::ceil(vmin), H));
        const int v1 = std::min(H - 1, clampIndex(std::floor(vmax), H));
        const int surface = p.surface + axis * 2 + side;
        for (int v = v0; v <= v1; ++v) {
          double ul = 1e300, ur = -1e300;
          for (int i = 0; i < m; ++i) {
            const int q = (i + 1) % m;
            const double ya = py[i], yb = py[q];
            if ((v < ya && v < yb) || (v > ya && v > yb)) continue;
            if (ya == yb) {
              ul = std::min({ul, px[i], px[q]});
              ur = std::max({ur, px[i], px[q]});
            } else {
              const double x = px[i] + (v - ya) * (px[q] - px[i]) / (yb - ya);
              ul = std::min(ul, x);
              ur = std::max(ur, x);
            }
          }
          const int u0 = std::max(0, clampIndex(std::ceil(ul), W));
          const int u1 = std::min(W - 1, clampIndex(std::floor(ur), W));
          const double row = n.y() * ys[v] + n.z();
          for (int u = u0; u <= u1; ++u) {
            const double z = k / (n.x() * xs[u] + row);
            write(v * W + u, z, surface, p.slot);
          }
        }
      }
    }
  }
};

}  // namespace

void render(const std::vector<Primitive>& primitives, const std::vector<Plane>& planes, const Light& light,
            const Intrinsics& K, const Pose& T_world_camera, RenderOutput& out, const RenderOptions& options) {
  K.validate("sim::render intrinsics");
  require(T_world_camera.matrix().allFinite(), "sim::render", "camera pose is not finite");
  require(std::isfinite(options.near) && std::isfinite(options.far) && options.near > 0 && options.far > options.near,
          "sim::render", "need 0 < near < far");
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& p = primitives[i];
    const std::string what = "primitive " + std::to_string(i) + ": ";
    require(p.person >= 0 && p.person <= 65535, "sim::render", what + "person id must lie in [0, 65535]");
    switch (p.kind) {
      case Primitive::Kind::Capsule:
        require(p.capsule.a.allFinite() && p.capsule.b.allFinite() && std::isfinite(p.capsule.radius) &&
                    p.capsule.radius > 0, "sim::render", what + "capsule needs finite ends and a positive radius");
        break;
      case Primitive::Kind::Ellipsoid:
        require(p.ellipsoid.centre.allFinite() && p.ellipsoid.rotation.allFinite() && p.ellipsoid.radii.allFinite() &&
                    p.ellipsoid.radii.minCoeff() > 0, "sim::render", what + "ellipsoid needs a finite pose and positive radii");
        break;
      case Primitive::Kind::Box:
        require(p.box.centre.allFinite() && p.box.rotation.allFinite() && p.box.half.allFinite() &&
                    p.box.half.minCoeff() > 0, "sim::render", what + "box needs a finite pose and positive half sizes");
        break;
    }
  }
  for (std::size_t i = 0; i < planes.size(); ++i)
    require(planes[i].normal.allFinite() && planes[i].normal.norm() > 1e-12 && std::isfinite(planes[i].offset),
            "sim::render", "plane " + std::to_string(i) + ": needs a finite non-zero normal and offset");
  require(light.direction.allFinite() && light.direction.norm() > 1e-12 && std::isfinite(light.ambient) &&
              std::isfinite(light.diffuse), "sim::render", "light needs a finite non-zero direction");
  const int W = K.width, H = K.height;
  out.depth.create(H, W, CV_32FC1);
  out.depth.setTo(cv::Scalar(kInf));
  Renderer r(K, options, out.depth.ptr<float>());

  const Eigen::Matrix3d Rwc = T_world_camera.linear();
  const Eigen::Matrix3d Rcw = Rwc.transpose();
  const Eigen::Vector3d cw = T_world_camera.translation();
  auto toCam = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d { return Rcw * (p - cw); };

  std::vector<Surface> surfaces;
  std::map<int, int> slot_of;  // person id -> slot
  std::vector<int> slot_person;

  for (std::size_t i = 0; i < planes.size(); ++i) {
    const Eigen::Vector3d n = Rcw * planes[i].normal.normalized();
    const double k = planes[i].offset / planes[i].normal.norm() - planes[i].normal.normalized().dot(cw);
    surfaces.push_back({SurfKind::Plane, int(i), 0});
    r.plane(n, k, int(surfaces.size()) - 1);
  }

  std::vector<CamPrim> cams(primitives.size());
  for (std::size_t i = 0; i < primitives.size(); ++i) {
    const Primitive& p = primitives[i];
    CamPrim& c = cams[i];
    c.prim = &p;
    if (p.person > 0) {
      auto it = slot_of.find(p.person);
      if (it == slot_of.end()) {
        it = slot_of.emplace(p.person, int(slot_person.size())).first;
        slot_person.push_back(p.person);
        r.coverage.emplace_back(std::size_t(W) * H, 0);
        r.covered.push_back(0);
      }
      c.slot = it->second;
    }
    c.surface = int(surfaces.size());
    switch (p.kind) {
      case Primitive::Kind::Capsule:
        c.a = toCam(p.capsule.a);
        c.b = toCam(p.capsule.b);
        c.zmin = std::min(c.a.z(), c.b.z()) - p.capsule.radius;
        surfaces.push_back({SurfKind::Capsule, int(i), 0});
        break;
      case Primitive::Kind::Ellipsoid: {
        c.centre = toCam(p.ellipsoid.centre);
        c.rot = Rcw * p.ellipsoid.rotation;
        c.to_unit = p.ellipsoid.radii.cwiseInverse().asDiagonal() * c.rot.transpose();
        c.zmin = c.centre.z() - (c.rot.cwiseAbs() * p.ellipsoid.radii).z();
        surfaces.push_back({SurfKind::Ellipsoid, int(i), 0});
        break;
      }
      case Primitive::Kind::Box:
        c.centre = toCam(p.box.centre);
        c.rot = Rcw * p.box.rotation;
        for (int f = 0; f < 6; ++f) surfaces.push_back({SurfKind::BoxFace, int(i), f});
        break;
    }
  }
  // Scenery first (early depth rejection then helps the people) - order does not change the result.
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const Primitive& p = primitives[i];
    if (p.kind == Primitive::Kind::Box) r.box(cams[i]);
  }
  for (std::size_t i = 0; i < cams.size(); ++i) {
    const Primitive& p = primitives[i];
    if (p.kind == Primitive::Kind::Capsule) r.capsule(cams[i]);
    else if (p.kind == Primitive::Kind::Ellipsoid) r.ellipsoid(cams[i]);
  }

  // Deferred shading and labels (once per pixel).
  out.color.create(H, W, CV_8UC3);
  out.person.create(H, W, CV_16UC1);
  out.part.create(H, W, CV_8UC1);
  out.reflectivity.create(H, W, CV_32FC1);
  const Eigen::Vector3d l = Rcw * light.direction.normalized();
  const Eigen::Vector3d up_cam = Rcw * Eigen::Vector3d::UnitZ();
  std::vector<int> visible(slot_person.size(), 0);
  auto lambert = [&](const Eigen::Vector3d& n_towards_camera) {
    return light.ambient + light.diffuse * std::max(0.0, n_towards_camera.dot(l));
  };
  // Flat surfaces (planes, box faces) have one normal: their shade is per surface, and their texture
  // coordinates are affine in the camera point X = z d.
  struct Flat {
    double shade[2] = {0, 0};        // normal as stored / flipped
    Eigen::Vector3d n{0, 0, 0};      // camera frame
    Eigen::Vector3d e1{0, 0, 0}, e2{0, 0, 0}, e3{0, 0, 0};  // texture axes (camera frame)
    Eigen::Vector3d o{0, 0, 0};      // texture origin (camera frame)
    int stripe = 0;                  // which of e1, e2, e3 the stripes follow
  };
  std::vector<Flat> flats(surfaces.size());
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const Surface& sf = surfaces[i];
    Flat& f = flats[i];
    if (sf.kind == SurfKind::Plane) {
      const Plane& pl = planes[sf.index];
      const Eigen::Vector3d nw = pl.normal.normalized();
      Eigen::Vector3d e1 = Eigen::Vector3d::UnitX() - nw.x() * nw;
      if (e1.norm() < 1e-6) e1 = Eigen::Vector3d::UnitY() - nw.y() * nw;
      e1.normalize();
      f.n = Rcw * nw;
      f.e1 = Rcw * e1;
      f.e2 = Rcw * nw.cross(e1);
      f.e3 = f.n;
      f.o = Rcw * (-cw);  // world origin in the camera frame: world coordinates = R (X - o)
      f.stripe = 0;
    } else if (sf.kind == SurfKind::BoxFace) {
      const CamPrim& c = cams[sf.index];
      const int axis = sf.face / 2;
      f.n = c.rot.col(axis) * ((sf.face & 1) ? -1.0 : 1.0);
      f.e1 = c.rot.col((axis + 1) % 3);
      f.e2 = c.rot.col((axis + 2) % 3);
      f.e3 = c.rot.col(axis);
      f.o = c.centre;
      f.stripe = axis == 2 ? ((axis + 1) % 3 == 0 ? 0 : 1) : ((axis + 1) % 3 == 2 ? 0 : 1);
    } else {
      continue;
    }
    f.shade[0] = lambert(f.n);
    f.shade[1] = lambert(-f.n);
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < H; ++v) {
    float* drow = out.depth.ptr<float>(v);
    cv::Vec3b* crow = out.color.ptr<cv::Vec3b>(v);
    std::uint16_t* prow = out.person.ptr<std::uint16_t>(v);
    std::uint8_t* lrow = out.part.ptr<std::uint8_t>(v);
    float* rrow = out.reflectivity.ptr<float>(v);
    const int* srow = r.surf.data() + std::size_t(v) * W;
    for (int u = 0; u < W; ++u) {
      const int s = srow[u];
      if (s < 0) {
        drow[u] = nan;
        crow[u] = cv::Vec3b(0, 0, 0);
        prow[u] = 0;
        lrow[u] = 0;
        rrow[u] = 0.f;
        continue;
      }
      const double z = drow[u];
      const Eigen::Vector3d d(r.xs[u], r.ys[v], 1.0);
      const Surface& sf = surfaces[s];
      const Material* mat;
      cv::Vec3b alb;
      double shade = 1.0;
      if (sf.kind == SurfKind::Plane || sf.kind == SurfKind::BoxFace) {
        const Flat& f = flats[s];
        mat = sf.kind == SurfKind::Plane ? &planes[sf.index].material : &cams[sf.index].prim->material;
        shade = f.shade[f.n.dot(d) > 0 ? 1 : 0];
        if (mat->texture == 0) {
          alb = mat->bgr;
        } else {
          const Eigen::Vector3d q = z * d - f.o;
          const double a = q.dot(f.e1), b = q.dot(f.e2);
          alb = albedo(*mat, a, b, sf.kind == SurfKind::Plane ? 0.0 : q.dot(f.e3), f.stripe == 0 ? a : b);
        }
        if (sf.kind == SurfKind::Plane) {
          prow[u] = 0;
          lrow[u] = 0;
        }
      }
      if (sf.kind != SurfKind::Plane) {
        const CamPrim& c = cams[sf.index];
        const Primitive& p = *c.prim;
        mat = &p.material;
        if (sf.kind == SurfKind::Capsule) {
          const Eigen::Vector3d X = z * d;
          const Eigen::Vector3d ba = c.b - c.a;
          const double baba = ba.dot(ba);
          const double t = baba > 0 ? std::clamp((X - c.a).dot(ba) / baba, 0.0, 1.0) : 0.0;
          Eigen::Vector3d n = (X - (c.a + t * ba)) / p.capsule.radius;
          if (n.dot(d) > 0) n = -n;
          shade = lambert(n);
          if (mat->texture == 0) {
            alb = mat->bgr;
          } else {
            // Length along the axis and arc length around it (reference direction from world up).
            const Eigen::Vector3d axis = baba > 0 ? Eigen::Vector3d(ba / std::sqrt(baba)) : Eigen::Vector3d::UnitZ();
            const double along = (X - c.a).dot(axis);
            double arc = 0.0;
            if (mat->texture != 1) {
              Eigen::Vector3d e1 = up_cam.cross(axis);
              if (e1.norm() < 1e-6) e1 = Eigen::Vector3d(Rcw * Eigen::Vector3d::UnitX()).cross(axis);
              e1.normalize();
              const Eigen::Vector3d e2 = axis.cross(e1);
              arc = std::atan2(n.dot(e2), n.dot(e1)) * p.capsule.radius;
            }
            alb = albedo(*mat, along, arc, 0.0, along);
          }
        } else if (sf.kind == SurfKind::Ellipsoid) {
          const Eigen::Vector3d q = c.rot.transpose() * (z * d - c.centre);
          const Eigen::Vector3d& rad = p.ellipsoid.radii;
          Eigen::Vector3d n = (c.rot * Eigen::Vector3d(q.x() / (rad.x() * rad.x()), q.y() / (rad.y() * rad.y()),
                                                       q.z() / (rad.z() * rad.z())))
                                  .normalized();
          if (n.dot(d) > 0) n = -n;
          shade = lambert(n);
          alb = mat->texture == 0   ? mat->bgr
                : mat->texture == 4 ? faceAlbedo(*mat, q, rad)
                                    : albedo(*mat, q.x(), q.y(), q.z(), q.z());
        }
        prow[u] = static_cast<std::uint16_t>(p.person);
        lrow[u] = static_cast<std::uint8_t>(p.part);
        if (c.slot >= 0) ++visible[c.slot];
      }
      crow[u] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(alb[0] * shade),
                          cv::saturate_cast<std::uint8_t>(alb[1] * shade),
                          cv::saturate_cast<std::uint8_t>(alb[2] * shade));
      rrow[u] = static_cast<float>(mat->ir_reflectivity);
    }
  }
  out.people.clear();
  for (const auto& [id, slot] : slot_of) out.people.push_back({id, visible[slot], r.covered[slot]});
}

void render(const Scene& scene, const std::vector<Primitive>& people, const Intrinsics& K, const Pose& T_world_camera,
            RenderOutput& out, const RenderOptions& options) {
  std::vector<Primitive> all;
  all.reserve(scene.objects.size() + people.size());
  all.insert(all.end(), scene.objects.begin(), scene.objects.end());
  all.insert(all.end(), people.begin(), people.end());
  render(all, scene.planes, scene.light, K, T_world_camera, out, options);
}

}  // namespace rgbd_people::sim
