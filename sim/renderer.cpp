#include "sim/renderer.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "sim/hash_noise.h"

namespace aotrack::sim {
namespace {

constexpr double kSunRadiusRad = 0.00465;  // apparent solar radius
constexpr float kSunRadiance = 400.0f;     // disk radiance [full scale]: always saturates
constexpr double kMaxRange = 400000.0;     // rays end here [m]

float smoothstepf(float e0, float e1, float x) {
  const float t = std::clamp((x - e0) / (e1 - e0), 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

// Henyey-Greenstein phase (g = 0.7) relative to its value at 90 deg.
float mie_ratio(float mu) {
  constexpr float g = 0.7f;
  const float d = (1.0f + g * g) / (1.0f + g * g - 2.0f * g * mu);
  return d * std::sqrt(d);
}

// 2-D projected aircraft geometry at one time sample [px].
struct Capsule2 {
  Eigen::Vector2f a, b;
  float r2;
};
struct Quad2 {
  std::array<Eigen::Vector2f, 4> v;
};
struct Aircraft2 {
  std::array<std::vector<Capsule2>, kBlurSamples> caps;
  std::array<std::vector<Quad2>, kBlurSamples> quads;
  int u0 = 0, u1 = -1, v0 = 0, v1 = -1;  // bounding box (inclusive)
  float range = 0.0f;
  float radiance = 0.0f;  // hazed radiance of the body as seen
  std::uint64_t key = 0;
  int samples_side = 4;
};

bool inside(const Aircraft2& a, int k, float x, float y) {
  for (const Capsule2& c : a.caps[k]) {
    const Eigen::Vector2f ab = c.b - c.a;
    const Eigen::Vector2f ap = Eigen::Vector2f(x, y) - c.a;
    const float l2 = ab.squaredNorm();
    const float t = l2 > 0.0f ? std::clamp(ap.dot(ab) / l2, 0.0f, 1.0f) : 0.0f;
    if ((ap - t * ab).squaredNorm() <= c.r2) return true;
  }
  for (const Quad2& q : a.quads[k]) {
    int pos = 0;
    int neg = 0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector2f& p0 = q.v[static_cast<std::size_t>(i)];
      const Eigen::Vector2f& p1 = q.v[static_cast<std::size_t>((i + 1) & 3)];
      const float cr = (p1.x() - p0.x()) * (y - p0.y()) - (p1.y() - p0.y()) * (x - p0.x());
      if (cr > 0) ++pos;
      if (cr < 0) ++neg;
    }
    if (pos == 0 || neg == 0) {
      if (pos + neg > 0) return true;
    }
  }
  return false;
}

// Everything the per-pixel loop needs for one frame and camera.
struct FrameContext {
  Eigen::Matrix3d R_WC;
  Eigen::Matrix3f R_NCf;
  Eigen::Vector3d o_w;
  Eigen::Vector3f sun_n;
  Eigen::Vector3d sun_w;
  double cam_h = 0.0;
  float beta_cam = 0.0f;  // extinction at the camera [1/m]
  float H = 1500.0f;
  float sun_visible = 1.0f;  // 1 - cloud opacity toward the sun
  float sun_elev_factor = 1.0f;
  float exposure = 1.0f;
  float pix_angle = 0.0f;
  double cloud_r = 0.0;  // radius of the cloud sphere
  bool cam_below_cloud = true;
  double cloud_shift_x = 0.0, cloud_shift_y = 0.0;
  std::uint64_t noise_key = 0;
};

}  // namespace

Renderer::Renderer(const Environment& env, const SensorModel& sensor, const RenderTerrain& terrain,
                   std::uint64_t seed)
    : env_(env), sensor_(sensor), terrain_(terrain), seed_(seed) {
  lut8_.resize(65536);
  for (int i = 0; i < 65536; ++i) {
    const double lin = i / 65535.0;
    lut8_[static_cast<std::size_t>(i)] =
        static_cast<std::uint8_t>(std::lround(255.0 * std::pow(lin, 1.0 / sensor_.gamma)));
  }
}

RenderedFrame Renderer::render(const FrameInput& in, const PreparedCamera& cam, int camera_index,
                               bool want_sky_mask) const {
  const core::CameraModel& model = cam.model();
  const core::Intrinsics& K = model.intrinsics();
  const int W = K.width;
  const int H = K.height;
  RenderedFrame out;

  // --- Frame set-up -------------------------------------------------------------------------
  FrameContext fc;
  const Eigen::Matrix3d R_CN = model.R_CB() * in.R_BN;
  const Eigen::Matrix3d R_NC = R_CN.transpose();
  const Eigen::Matrix3d R_WN = terrain_.R_WE() * in.R_NE.transpose();
  fc.R_WC = R_WN * R_NC;
  fc.R_NCf = R_NC.cast<float>();
  fc.o_w = terrain_.w_from_ecef(in.ownship_ecef);
  fc.sun_n = in.sun_ned.normalized().cast<float>();
  fc.sun_w = (R_WN * in.sun_ned).normalized();
  fc.cam_h = terrain_.sphere_height(fc.o_w);
  fc.H = static_cast<float>(env_.haze_scale_height_m);
  fc.beta_cam = static_cast<float>(3.912 / env_.visibility_m *
                                   std::exp(-std::max(0.0, fc.cam_h) / env_.haze_scale_height_m));
  fc.sun_elev_factor = smoothstepf(-0.03f, 0.12f, -fc.sun_n.z());
  fc.pix_angle = static_cast<float>(1.0 / K.fx);
  const double tt = in.t_s / std::max(1.0, sensor_.exposure_drift_period_s);
  fc.exposure =
      static_cast<float>(1.0 + sensor_.exposure_drift *
                                   (0.6 * std::sin(6.283185307179586 * tt) +
                                    0.4 * value_noise1(hash_keys(seed_, 0x65787030ULL), 3.0 * tt)));
  const Clouds& cl = env_.clouds;
  const bool clouds_on = cl.cover > 0.0;
  fc.cloud_r = terrain_.radius_m() + cl.base_alt_m;
  fc.cam_below_cloud = fc.cam_h < cl.base_alt_m;
  fc.cloud_shift_x = cl.wind_north_mps * in.t_s;
  fc.cloud_shift_y = cl.wind_east_mps * in.t_s;
  fc.noise_key = hash_keys(seed_, static_cast<std::uint64_t>(in.frame_index),
                           static_cast<std::uint64_t>(camera_index), 0x6e6f6973ULL);
  const Eigen::Vector3d centre_w{0, 0, terrain_.radius_m()};
  const std::uint64_t tex_seed = hash_keys(seed_, 0x746578ULL);
  const std::uint64_t cloud_seed = hash_keys(seed_, 0x636c6f7564ULL);
  const float sb = static_cast<float>(env_.sky_brightness);
  const float glow = static_cast<float>(env_.sun_glow);
  const float cover_thr = static_cast<float>(0.3 - 0.75 * cl.cover);
  const float inv_scale = static_cast<float>(1.0 / cl.scale_m);

  // Air light toward a direction (angle cosine mu to the sun).
  auto air_light = [&](float mu) {
    return sb * (1.0f + 0.05f * glow * mie_ratio(mu)) * fc.sun_elev_factor * 0.85f + 0.15f * sb;
  };
  // Optical depth over a path of length s with up-component u starting at the camera.
  auto depth_path = [&](float u, float s) {
    const float x = u * s / fc.H;
    if (std::abs(x) < 1e-3f) return fc.beta_cam * s;
    return fc.beta_cam * s * (1.0f - std::exp(-x)) / x;
  };
  auto depth_sky = [&](float u) {
    const float ue = std::max(u, 0.0f);
    return fc.beta_cam * fc.H / std::sqrt(ue * ue + 2.0f * fc.H / 6.37e6f);
  };
  // Cloud layer: distance along a W ray and the opacity/radiance there.
  auto cloud_hit = [&](const Eigen::Vector3d& d) -> double {
    const Eigen::Vector3d oc = fc.o_w - centre_w;
    const double b = oc.dot(d);
    const double c = oc.squaredNorm() - fc.cloud_r * fc.cloud_r;
    const double disc = b * b - c;
    if (disc < 0) return -1.0;
    const double sq = std::sqrt(disc);
    const double t = fc.cam_below_cloud ? -b + sq : -b - sq;
    return t > 0 ? t : -1.0;
  };
  struct CloudSample {
    float alpha = 0.0f;
    float radiance = 0.0f;
  };
  auto cloud_sample = [&](const Eigen::Vector3d& d, double t, float mu, float footprint) {
    CloudSample cs;
    const Eigen::Vector2d xy = terrain_.map_xy(fc.o_w + t * d);
    const double x = (xy.x() - fc.cloud_shift_x) * inv_scale;
    const double y = (xy.y() - fc.cloud_shift_y) * inv_scale;
    const float minw = footprint * inv_scale * 2.0f;
    const float n = fbm2(cloud_seed, x, y, 6, minw);
    cs.alpha = smoothstepf(cover_thr, cover_thr + 0.12f, n);
    if (cs.alpha <= 0.0f) return cs;
    const float n2 = fbm2(cloud_seed + 99, 2.0 * x, 2.0 * y, 4, 2.0f * minw);
    float L = static_cast<float>(cl.brightness) * (0.78f + 0.22f * n2) *
              (0.35f + 0.65f * fc.sun_elev_factor);
    if (fc.cam_below_cloud) {
      const float core = smoothstepf(cover_thr + 0.08f, cover_thr + 0.45f, n);
      L *= 1.0f - static_cast<float>(cl.darkness) * core;
      L *= 1.0f + 0.5f * glow * smoothstepf(0.9f, 1.0f, mu) * (1.0f - core);  // silver lining
    }
    cs.radiance = L;
    return cs;
  };

  // The sun seen through the cloud layer.
  if (clouds_on) {
    const double t = cloud_hit(fc.sun_w);
    if (t > 0) fc.sun_visible = 1.0f - cloud_sample(fc.sun_w, t, 1.0f, 1.0f).alpha;
  }
  out.sun_visible = fc.sun_visible;

  // Lens flare layout and the sun's image.
  const Eigen::Vector3d sun_cam = R_CN * in.sun_ned.normalized();
  const std::uint64_t cam_seed =
      hash_keys(seed_, static_cast<std::uint64_t>(camera_index), 0x6c656e73ULL);
  out.flare = layout_flare(env_.flare, model, sun_cam, cam_seed);
  const FlareModel& fm = env_.flare;
  const float flare_gain = static_cast<float>(fm.strength) * fc.sun_visible;
  const Eigen::Vector2f sun_px = out.flare.sun_px.cast<float>();
  const float star_len = static_cast<float>(fm.starburst_length_frac * W);
  const bool star_on = out.flare.sun_in_front && flare_gain > 0.0f && fm.starburst_rays > 0 &&
                       out.flare.outside_rad < 0.05;
  const float star_step =
      fm.starburst_rays > 0 ? 6.2831853f / static_cast<float>(fm.starburst_rays) : 1.0f;
  const float star_phase =
      static_cast<float>(uniform01(hash_keys(cam_seed, 0x73746172ULL))) * star_step;

  // Intruders: truth and projected geometry.
  const Eigen::Matrix3d R_CE = R_CN * in.R_NE;
  std::vector<Aircraft2> ac2;
  for (const AircraftInFrame& a : in.aircraft) {
    AircraftTruth tr;
    tr.id = a.id;
    const Eigen::Vector3d rel = a.centre_ecef - in.ownship_ecef;
    tr.range_m = rel.norm();
    const Eigen::Vector3d dc = R_CE * rel;
    tr.in_front = dc.z() > 0;
    if (tr.in_front) {
      const core::Projection p = model.project(dc);
      tr.pixel = p.pixel;
      tr.in_view = p.in_image;
      tr.wingspan_px = K.fx * a.wingspan_m / tr.range_m;
    }
    // Occlusion by terrain or cloud along the line of sight.
    const Eigen::Vector3d dw = (fc.R_WC * dc).normalized();
    const auto th = terrain_.intersect(fc.o_w, dw, 0.0, tr.range_m);
    bool occ = th.has_value();
    float alpha_cloud = 0.0f;
    if (clouds_on) {
      const double tc = cloud_hit(dw);
      if (tc > 0 && tc < tr.range_m) {
        alpha_cloud = cloud_sample(dw, tc, fc.sun_n.dot((R_NC * dc.normalized()).cast<float>()),
                                   static_cast<float>(tc) * fc.pix_angle)
                          .alpha;
      }
    }
    occ = occ || alpha_cloud > 0.5f;
    tr.occluded = occ;
    out.aircraft.push_back(tr);
    if (!tr.in_front || a.shape == nullptr) continue;

    Aircraft2 g;
    g.range = static_cast<float>(tr.range_m);
    g.key = hash_keys(fc.noise_key, std::hash<std::string>{}(a.id));
    bool ok = true;
    float bu0 = 1e9f, bu1 = -1e9f, bv0 = 1e9f, bv1 = -1e9f;
    auto proj = [&](const Eigen::Vector3d& p_ecef, float* z) -> Eigen::Vector2f {
      const Eigen::Vector3d c = R_CE * (p_ecef - in.ownship_ecef);
      *z = static_cast<float>(c.z());
      if (c.z() < 1.0) {
        ok = false;
        return Eigen::Vector2f(0, 0);
      }
      return model.project(c).pixel.cast<float>();
    };
    for (int k = 0; k < kBlurSamples; ++k) {
      const Eigen::Vector3d& pos = a.pos_ecef[static_cast<std::size_t>(k)];
      for (const Capsule& c : a.shape->capsules) {
        float za = 0, zb = 0;
        Capsule2 c2;
        c2.a = proj(pos + a.R_EB * c.a, &za);
        c2.b = proj(pos + a.R_EB * c.b, &zb);
        const float r = static_cast<float>(K.fx * c.radius / std::max(1.0f, 0.5f * (za + zb)));
        c2.r2 = r * r;
        g.caps[static_cast<std::size_t>(k)].push_back(c2);
        bu0 = std::min({bu0, c2.a.x() - r, c2.b.x() - r});
        bu1 = std::max({bu1, c2.a.x() + r, c2.b.x() + r});
        bv0 = std::min({bv0, c2.a.y() - r, c2.b.y() - r});
        bv1 = std::max({bv1, c2.a.y() + r, c2.b.y() + r});
      }
      for (const Plate& pl : a.shape->plates) {
        Quad2 q;
        for (std::size_t i = 0; i < 4; ++i) {
          float z = 0;
          q.v[i] = proj(pos + a.R_EB * pl.v[i], &z);
          bu0 = std::min(bu0, q.v[i].x());
          bu1 = std::max(bu1, q.v[i].x());
          bv0 = std::min(bv0, q.v[i].y());
          bv1 = std::max(bv1, q.v[i].y());
        }
        g.quads[static_cast<std::size_t>(k)].push_back(q);
      }
    }
    if (!ok) continue;
    g.u0 = std::max(0, static_cast<int>(std::floor(bu0)) - 1);
    g.u1 = std::min(W - 1, static_cast<int>(std::ceil(bu1)) + 1);
    g.v0 = std::max(0, static_cast<int>(std::floor(bv0)) - 1);
    g.v1 = std::min(H - 1, static_cast<int>(std::ceil(bv1)) + 1);
    if (g.u0 > g.u1 || g.v0 > g.v1) continue;
    g.samples_side = (g.u1 - g.u0 + 1) * (g.v1 - g.v0 + 1) < 6000 ? 8 : 4;
    // Radiance of the body, then haze over the range.
    const Eigen::Vector3f los_n = (R_NC * dc.normalized()).cast<float>();
    const float mu = los_n.dot(fc.sun_n);
    float body;
    if (a.appearance == Intruder::Appearance::kDark) {
      body = 0.06f * sb;
    } else {
      body =
          sb * (0.9f + 2.2f * std::max(0.0f, -mu)) * (0.3f + 0.7f * fc.sun_elev_factor) + 0.3f * sb;
    }
    const float tau = depth_path(-los_n.z(), g.range);
    const float tr_ = std::exp(-tau);
    g.radiance = body * tr_ + air_light(mu) * (1.0f - tr_);
    ac2.push_back(std::move(g));
  }

  // --- Terrain coarse pass (DTM only) -------------------------------------------------------
  const bool flat = terrain_.is_flat();
  const int G = W >= 640 ? 8 : 4;
  const int gw = W / G + 2;
  const int gh = H / G + 2;
  std::vector<float> coarse;
  auto ray_w = [&](double u, double v) {
    const Eigen::Vector2d xd{(u - K.cx) / K.fx, (v - K.cy) / K.fy};
    Eigen::Vector2d xn = xd;
    if (!K.distortion.is_zero()) {
      const auto xu = model.undistort(xd);
      if (xu) xn = *xu;
    }
    return (fc.R_WC * Eigen::Vector3d(xn.x(), xn.y(), 1.0).normalized()).eval();
  };
  if (!flat) {
    coarse.assign(static_cast<std::size_t>(gw) * gh, -1.0f);
    tbb::parallel_for(tbb::blocked_range<int>(0, gh), [&](const tbb::blocked_range<int>& r) {
      for (int j = r.begin(); j < r.end(); ++j) {
        for (int i = 0; i < gw; ++i) {
          const auto t = terrain_.intersect(fc.o_w, ray_w(i * G, j * G), 0.0, kMaxRange);
          coarse[static_cast<std::size_t>(j) * gw + i] = t ? static_cast<float>(*t) : -1.0f;
        }
      }
    });
  }

  // --- Per-pixel pass -----------------------------------------------------------------------
  const int bits = sensor_.bits;
  out.image = cv::Mat(H, W, bits == 16 ? CV_16UC1 : CV_8UC1);
  if (want_sky_mask) out.sky_mask = cv::Mat(H, W, CV_8UC1);
  const float gain = static_cast<float>(sensor_.gain) * fc.exposure;
  const float full_well = static_cast<float>(sensor_.full_well_e);
  const float read2 = static_cast<float>(sensor_.read_noise_e * sensor_.read_noise_e);
  const bool noise_on = sensor_.full_well_e < 1e12 || sensor_.read_noise_e > 0.0;
  const float vig = static_cast<float>(sensor_.vignetting);
  const float inv_corner2 = static_cast<float>(
      1.0 / (std::pow(std::max(K.cx, W - K.cx), 2) + std::pow(std::max(K.cy, H - K.cy), 2)));
  const float inv_gamma = static_cast<float>(1.0 / sensor_.gamma);
  const float albedo = static_cast<float>(env_.ground_albedo);
  const float tex_c = static_cast<float>(env_.texture_contrast);
  const float bloom = static_cast<float>(fm.bloom) * flare_gain;
  const float space = sb * static_cast<float>(1.0 - env_.zenith_darkness);
  const float cos_sun_r = static_cast<float>(std::cos(kSunRadiusRad));
  const float sun_disk = kSunRadiance * fc.sun_visible;
  constexpr float kFieldCell = 180.0f;
  const float cf = std::cos(0.3f);
  const float sf = std::sin(0.3f);

  tbb::parallel_for(tbb::blocked_range<int>(0, H, 4), [&](const tbb::blocked_range<int>& rows) {
    for (int v = rows.begin(); v < rows.end(); ++v) {
      std::uint8_t* row8 = bits == 16 ? nullptr : out.image.ptr<std::uint8_t>(v);
      std::uint16_t* row16 = bits == 16 ? out.image.ptr<std::uint16_t>(v) : nullptr;
      std::uint8_t* mrow = want_sky_mask ? out.sky_mask.ptr<std::uint8_t>(v) : nullptr;
      for (int u = 0; u < W; ++u) {
        const Eigen::Vector2f xn = cam.normalised(u, v);
        const Eigen::Vector3f dcf = Eigen::Vector3f(xn.x(), xn.y(), 1.0f).normalized();
        const Eigen::Vector3f dn = fc.R_NCf * dcf;
        const float up = -dn.z();
        const float mu = dn.dot(fc.sun_n);
        const Eigen::Vector3d dw = fc.R_WC * dcf.cast<double>();

        // Terrain hit distance.
        double t_hit = -1.0;
        if (flat) {
          if (up < 0.02f) {
            const auto t = terrain_.intersect(fc.o_w, dw, 0.0, kMaxRange);
            if (t) t_hit = *t;
          }
        } else {
          const int i = u / G;
          const int j = v / G;
          const std::size_t b = static_cast<std::size_t>(j) * gw + i;
          const float c00 = coarse[b], c10 = coarse[b + 1], c01 = coarse[b + gw],
                      c11 = coarse[b + gw + 1];
          const float cmin = std::min({c00, c10, c01, c11});
          const float cmax = std::max({c00, c10, c01, c11});
          // 1/t is nearly linear across a cell on smooth ground; a larger spread means an edge
          // (ridge line, horizon) inside the cell, which is ray cast per pixel.
          if (cmin > 0.0f && cmax < 1.3f * cmin) {
            const float fu = static_cast<float>(u - i * G) / G;
            const float fv = static_cast<float>(v - j * G) / G;
            const float a = 1.0f / c00 + fu * (1.0f / c10 - 1.0f / c00);
            const float c = 1.0f / c01 + fu * (1.0f / c11 - 1.0f / c01);
            t_hit = 1.0 / (a + fv * (c - a));
          } else if (cmax > 0.0f) {
            float m = 1e30f;
            for (float cv : {c00, c10, c01, c11}) {
              if (cv > 0.0f) m = std::min(m, cv);
            }
            const auto t =
                terrain_.intersect(fc.o_w, dw, (cmin > 0.0f ? 0.85 : 0.7) * m, kMaxRange);
            if (t) t_hit = *t;
          }
        }
        const bool sky = t_hit < 0.0;
        float L;
        float depth = sky ? 1e30f : static_cast<float>(t_hit);
        if (sky) {
          const float tau = depth_sky(up);
          const float tr = std::exp(-tau);
          const float aur = sb * glow * 0.012f * mie_ratio(mu) * fc.sun_elev_factor;
          L = space * (0.55f + 0.45f * (1.0f - std::max(up, 0.0f))) * tr +
              air_light(mu) * (1.0f - tr) + aur;
          if (mu > cos_sun_r) L += sun_disk;
        } else {
          const Eigen::Vector3d p = fc.o_w + t_hit * dw;
          const Eigen::Vector2d xy = terrain_.map_xy(p);
          const Eigen::Vector3d radial = (p - centre_w).normalized();
          Eigen::Vector3d nrm = radial;
          if (!flat) {
            const Eigen::Vector2d gr = terrain_.gradient_at(xy.x(), xy.y());
            nrm = (radial - Eigen::Vector3d(gr.x(), gr.y(), 0.0)).normalized();
          }
          const float cos_i = static_cast<float>(std::max(0.0, nrm.dot(fc.sun_w)));
          const float foot = depth * fc.pix_angle / std::max(0.05f, std::abs(up));
          // Procedural texture: broad variation, field patchwork, finer detail; octaves below
          // the pixel footprint are left out (band limiting against aliasing).
          const float big = fbm2(tex_seed, xy.x() / 5000.0, xy.y() / 5000.0, 4, foot / 2500.0f);
          // Fields: a rotated grid of plots, domain-warped so plots are irregular.
          const double wx =
              xy.x() + 350.0 * value_noise2(tex_seed + 21, xy.x() / 1800.0, xy.y() / 1800.0);
          const double wy =
              xy.y() + 350.0 * value_noise2(tex_seed + 22, xy.x() / 1800.0, xy.y() / 1800.0);
          const double fx = (cf * wx + sf * wy) / kFieldCell;
          const double fy = (-sf * wx + cf * wy) / (0.55 * kFieldCell);
          const float fw = 1.0f - smoothstepf(0.15f * kFieldCell, 0.6f * kFieldCell, foot);
          float field = 0.0f;
          if (fw > 0.0f) {
            const std::uint64_t h = hash_keys(
                tex_seed + 5, static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(fx))),
                static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(fy))));
            // Mostly mid-grey plots, some bright (stubble), some dark (forest, ploughed).
            const float r = static_cast<float>(uniform01(h));
            field = fw * (r < 0.2f ? -1.2f : r > 0.85f ? 1.0f : 1.4f * (r - 0.5f));
          }
          const float fine = fbm2(tex_seed + 11, xy.x() / 400.0, xy.y() / 400.0, 5, foot / 200.0f);
          const float tex = std::exp(tex_c * (0.9f * big + 0.5f * field + 0.45f * fine));
          const float Ls =
              sb * albedo * tex * (0.3f + 1.3f * cos_i * fc.sun_elev_factor * fc.sun_visible);
          const float tau = depth_path(up, depth);
          const float tr = std::exp(-tau);
          L = Ls * tr + air_light(mu) * (1.0f - tr);
        }
        // Cloud layer in front of the background.
        if (clouds_on) {
          const double tc = cloud_hit(dw);
          if (tc > 0 && (sky || tc < t_hit)) {
            const CloudSample cs = cloud_sample(
                dw, tc, mu, static_cast<float>(tc) * fc.pix_angle / std::max(0.03f, std::abs(up)));
            if (cs.alpha > 0.0f) {
              const float tr = std::exp(-depth_path(up, static_cast<float>(tc)));
              const float Lc = cs.radiance * tr + air_light(mu) * (1.0f - tr);
              L = L * (1.0f - cs.alpha) + Lc * cs.alpha;
              if (cs.alpha > 0.5f) depth = std::min(depth, static_cast<float>(tc));
            }
          }
        }
        // Intruders: supersampled coverage (n x n stratified jitter; 8 x 8 for small, distant
        // aircraft whose parts are thinner than a pixel, 4 x 4 for large ones) with one time
        // sample per subsample (motion blur), depth-tested.
        for (const Aircraft2& a : ac2) {
          if (v < a.v0 || v > a.v1 || u < a.u0 || u > a.u1 || a.range >= depth) continue;
          int hits = 0;
          const std::uint64_t hk =
              hash_keys(a.key, static_cast<std::uint64_t>(u), static_cast<std::uint64_t>(v));
          const int n = a.samples_side;
          const float step = 1.0f / static_cast<float>(n);
          for (int s = 0; s < n * n; ++s) {
            const std::uint64_t hs = mix64(hk + static_cast<std::uint64_t>(s));
            const float jx = static_cast<float>(hs & 0xFFFF) * (1.0f / 65536.0f);
            const float jy = static_cast<float>((hs >> 16) & 0xFFFF) * (1.0f / 65536.0f);
            const float x = static_cast<float>(u) - 0.5f + (static_cast<float>(s % n) + jx) * step;
            const float y = static_cast<float>(v) - 0.5f + (static_cast<float>(s / n) + jy) * step;
            const int k =
                static_cast<int>((static_cast<std::uint64_t>(s) * 5u + (hs >> 40)) % kBlurSamples);
            if (inside(a, k, x, y)) ++hits;
          }
          if (hits > 0) {
            const float cov = static_cast<float>(hits) / static_cast<float>(n * n);
            L = L * (1.0f - cov) + a.radiance * cov;
          }
        }
        // Lens: veiling glare (bloom), starburst, ghosts.
        if (bloom > 0.0f) {
          // Angle to the sun from its chord (exact to 1% within 30 deg, where the glare lives).
          const float g = std::sqrt(std::max(0.0f, 2.0f * (1.0f - mu)));
          L += bloom * (8.0f * std::exp(-g / 0.018f) + 0.5f * std::exp(-g / 0.07f) +
                        0.07f * std::exp(-g / 0.3f));
        }
        if (star_on) {
          const float dx = static_cast<float>(u) - sun_px.x();
          const float dy = static_cast<float>(v) - sun_px.y();
          const float r = std::sqrt(dx * dx + dy * dy);
          if (r < star_len && r > 1.0f) {
            const float phi = std::atan2(dy, dx) - star_phase;
            const float kf = std::nearbyint(phi / star_step);
            const float dphi = phi - kf * star_step;
            const float width = (1.5f + 0.006f * r) * static_cast<float>(W) / 2000.0f + 0.8f;
            const float across = dphi * r / width;
            const int ray = static_cast<int>(kf);
            const float ray_gain =
                0.5f + 0.5f * static_cast<float>(uniform01(
                                  hash_keys(cam_seed, static_cast<std::uint64_t>(ray + 64))));
            const float fall = (1.0f - r / star_len);
            L += flare_gain * 0.9f * ray_gain * std::exp(-across * across) * fall * fall *
                 (60.0f / (r + 60.0f));
          }
        }
        for (const GhostInstance& gh_ : out.flare.ghosts) {
          const float dx = static_cast<float>(u - gh_.centre_px.x());
          const float dy = static_cast<float>(v - gh_.centre_px.y());
          const float R = static_cast<float>(gh_.radius_px);
          if (std::abs(dx) > R + 2.0f || std::abs(dy) > R + 2.0f) continue;
          const float r = std::sqrt(dx * dx + dy * dy);
          float Rphi = R;
          if (gh_.blades >= 3) {
            const float seg = 6.2831853f / static_cast<float>(gh_.blades);
            float a = std::atan2(dy, dx) - static_cast<float>(gh_.rotation_rad);
            a = a - seg * std::floor(a / seg) - 0.5f * seg;
            Rphi = R * std::cos(0.5f * seg) / std::cos(a);
          }
          const float soft = 0.6f + 0.06f * R;
          const float cov = std::clamp((Rphi - r) / soft + 0.5f, 0.0f, 1.0f);
          if (cov <= 0.0f) continue;
          const float q = std::min(1.0f, r / std::max(Rphi, 1e-3f));
          const float prof = (1.0f - static_cast<float>(gh_.rim)) +
                             static_cast<float>(gh_.rim) * 2.0f * q * q * q * q;
          L += static_cast<float>(gh_.intensity) * fc.sun_visible * prof * cov;
        }
        // Sensor.
        const float du = static_cast<float>(u) - static_cast<float>(K.cx);
        const float dv = static_cast<float>(v) - static_cast<float>(K.cy);
        const float vg = 1.0f - vig * (du * du + dv * dv) * inv_corner2;
        float lin = std::min(L * gain * vg, 8.0f);
        if (noise_on) {
          const float e = lin * full_well;
          const float n = gauss_from_hash(
              mix64(fc.noise_key ^ (static_cast<std::uint64_t>(v) * static_cast<std::uint64_t>(W) +
                                    static_cast<std::uint64_t>(u))));
          lin = (e + std::sqrt(e + read2) * n) / full_well;
        }
        lin = std::clamp(lin, 0.0f, 1.0f);
        if (row8) {
          row8[u] = lut8_[static_cast<std::size_t>(lin * 65535.0f + 0.5f)];
        } else {
          row16[u] = static_cast<std::uint16_t>(std::lround(65535.0f * std::pow(lin, inv_gamma)));
        }
        if (mrow) mrow[u] = sky ? 255 : 0;
      }
    }
  });
  return out;
}

}  // namespace aotrack::sim
