#include "detectors/frame_registration.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "detectors/infinite_homography.h"

namespace aotrack::detectors {
namespace {

constexpr double kMinResidualSigma = 1.5;  // floor of the robust residual scale [DN]
constexpr double kTargetPoints = 4000.0;   // template pixels kept for the iterations

cv::Matx33d to_cv(const Eigen::Matrix3d& m) {
  cv::Matx33d c;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) c(r, k) = m(r, k);
  }
  return c;
}

// Largest displacement between two homographies over the corners and the centre of a frame.
double max_displacement(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, cv::Size size) {
  const double w = size.width - 1.0;
  const double h = size.height - 1.0;
  double d = 0.0;
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(w, 0), Eigen::Vector2d(0, h), Eigen::Vector2d(w, h),
        Eigen::Vector2d(0.5 * w, 0.5 * h)}) {
    d = std::max(d, (apply_homography(a, p) - apply_homography(b, p)).norm());
  }
  return d;
}

// The largest n' <= n whose only prime factors are 2, 3 and 5 (fast DFT sizes).
int smooth_size_at_most(int n) {
  for (int m = n; m > 1; --m) {
    int k = m;
    for (int f : {2, 3, 5}) {
      while (k % f == 0) k /= f;
    }
    if (k == 1) return m;
  }
  return 1;
}

}  // namespace

// K R K^-1 for the rotation without roll about the optical axis that moves the principal point
// by `shift` [px].
Eigen::Matrix3d rotation_homography_moving_centre(const Eigen::Matrix3d& K,
                                                  const Eigen::Vector2d& shift) {
  const Eigen::Vector3d to(shift.x() / K(0, 0), shift.y() / K(1, 1), 1.0);
  const Eigen::Matrix3d R =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), to).toRotationMatrix();
  Eigen::Matrix3d H = K * R * K.inverse();
  return H / H(2, 2);
}

Eigen::Matrix3d level_scale(int level) {
  const double k = std::ldexp(1.0, -level);
  Eigen::Matrix3d s;
  s << k, 0, 0, 0, k, 0, 0, 0, 1;
  return s;
}

void FrameRegistration::build(const cv::Mat& image, std::int64_t id, int fine, int coarse,
                              Pyramid& pyr) {
  pyr.id = id;
  pyr.base = image.size();
  pyr.fine = fine;
  pyr.coarse = coarse;
  pyr.levels.resize(static_cast<std::size_t>(coarse + 1));
  // Gaussian pyramid (cv::pyrDown): a box average aliases fine texture differently in two
  // frames at different sub-pixel phases, which biases the alignment by ~0.05 level px.
  for (int level = 0; level <= coarse; ++level) {
    cv::Mat& dst = pyr.levels[static_cast<std::size_t>(level)];
    if (level == 0) {
      if (fine == 0) image.copyTo(dst);
      continue;
    }
    const cv::Mat& src = level == 1 ? image : pyr.levels[static_cast<std::size_t>(level - 1)];
    cv::pyrDown(src, dst);
  }
}

bool FrameRegistration::accept(const Eigen::Matrix3d& H_new, const RegistrationParams& p,
                               RegistrationResult& r, const std::string& stage) {
  const double d = max_displacement(H_new, r.H_imu, current_.base);
  if (!(d <= p.max_correction_px)) {
    std::ostringstream s;
    s << (r.note.empty() ? "" : "; ") << stage << ": correction " << d << " px > "
      << p.max_correction_px;
    r.note += s.str();
    return false;
  }
  return true;
}

bool FrameRegistration::phase(int level, const RegistrationParams& p, Eigen::Matrix3d& H,
                              RegistrationResult& r) {
  const cv::Mat& cur = current_.levels[static_cast<std::size_t>(level)];
  const cv::Mat& prev = previous_.levels[static_cast<std::size_t>(level)];
  const Eigen::Matrix3d S = level_scale(level);
  const Eigen::Matrix3d HL = S * H * S.inverse();
  cv::warpPerspective(prev, scratch8_, to_cv(HL), cur.size(), cv::INTER_LINEAR,
                      cv::BORDER_REPLICATE);
  const int w = smooth_size_at_most(cur.cols);
  const int h = smooth_size_at_most(cur.rows);
  const cv::Rect roi((cur.cols - w) / 2, (cur.rows - h) / 2, w, h);
  scratch8_(roi).convertTo(iw_, CV_32F);
  cur(roi).convertTo(t_, CV_32F);
  if (window_.size() != roi.size()) cv::createHanningWindow(window_, roi.size(), CV_32F);
  double response = 0.0;
  const cv::Point2d d = cv::phaseCorrelate(iw_, t_, window_, &response);
  if (!(response >= p.min_phase_response)) {
    std::ostringstream s;
    s << (r.note.empty() ? "" : "; ") << "phase: response " << response << " < "
      << p.min_phase_response;
    r.note += s.str();
    return false;
  }
  // t_(x) = iw_(x + t) with t = -d: the pre-warped previous frame's content must move by d
  // (full resolution: d / 2^level). Applied as the camera rotation that moves the principal
  // point by that much, not as an image translation: the refinement after it is a rotation, and
  // a translation left in H would stay there (a rotation moves the corners (1 + u^2) times as
  // far as the centre: a 6 px shift at 1500 px focal length left ~1.5 px at the corners).
  const Eigen::Vector2d shift(d.x / S(0, 0), d.y / S(1, 1));
  const Eigen::Matrix3d H_new = rotation_homography_moving_centre(K_, shift) * H;
  r.phase_shift_px = -shift;
  r.phase_response = response;
  if (!accept(H_new, p, r, "phase")) return false;
  H = H_new;
  return true;
}

bool FrameRegistration::align(int level, const RegistrationParams& p, const cv::Mat& current_flare,
                              const cv::Mat& previous_flare, Eigen::Matrix3d& H,
                              RegistrationResult& r) {
  if (!far_.empty()) {
    const Outcome o = align_once({level, p, current_flare, previous_flare, true}, H, r);
    if (o != Outcome::kNoTexture) return o == Outcome::kAccepted;
  }
  return align_once({level, p, current_flare, previous_flare, false}, H, r) == Outcome::kAccepted;
}

// The camera at one pyramid level and the level's prior warp.
struct FrameRegistration::LevelGeometry {
  Eigen::Matrix3d S;   // full resolution -> level pixels
  Eigen::Matrix3d HL;  // the prior H at this level
  Eigen::Matrix3d HL_inv;
  Eigen::Matrix3d KL;  // the camera at this level
  Eigen::Matrix3d KL_inv;
  double fx, fy, cx, cy;

  LevelGeometry(int level, const Eigen::Matrix3d& H, const Eigen::Matrix3d& K)
      : S(level_scale(level)),
        HL(S * H * S.inverse()),
        HL_inv(HL.inverse()),
        KL(S * K),
        KL_inv(KL.inverse()),
        fx(KL(0, 0)),
        fy(KL(1, 1)),
        cx(KL(0, 2)),
        cy(KL(1, 2)) {}

  // Pixel motion of a small camera rotation w at level pixel (x, y): J w, rows x and y.
  Eigen::Matrix<double, 2, 3> jacobian(double x, double y) const {
    const double u = (x - cx) / fx;
    const double v = (y - cy) / fy;
    Eigen::Matrix<double, 2, 3> J;
    J << -fx * u * v, fx * (1 + u * u), -fx * v, -fy * (1 + v * v), fy * u * v, fy * u;
    return J;
  }
  // The level's pixel warp of the camera rotation w (axis-angle).
  Eigen::Matrix3d rotation_warp(const Eigen::Vector3d& w) const {
    const double angle = w.norm();
    const Eigen::Matrix3d R = angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                                        : Eigen::Matrix3d::Identity();
    return Eigen::Matrix3d(KL * R * KL_inv);
  }
};

// What one Gauss-Newton run leaves: the warp W (current level pixel -> pre-warped previous
// pixel), the aligned images' correlation, the standard error at the corners [level px] and
// the rotation's covariance.
struct FrameRegistration::Alignment {
  Eigen::Matrix3d W = Eigen::Matrix3d::Identity();
  double correlation = 0.0;
  double sigma_corner = std::numeric_limits<double>::infinity();
  Eigen::Matrix3d rotation_cov = Eigen::Matrix3d::Zero();
};

void FrameRegistration::prepare_template(const LevelInput& in, const LevelGeometry& g) {
  const cv::Mat& cur = current_.levels[static_cast<std::size_t>(in.level)];
  const cv::Mat& prev = previous_.levels[static_cast<std::size_t>(in.level)];
  cur.convertTo(t_, CV_32F);
  prev.convertTo(i_, CV_32F);
  // Template pixels used: outside both flare masks (the previous one moved by HL, nearest
  // pixel, grown by one level pixel: sub-pixel updates do not matter for a mask), and with
  // far_only inside the far field.
  tmask_.create(cur.size(), CV_8UC1);
  tmask_.setTo(255);
  if (!in.current_flare.empty()) {
    pool_any(in.current_flare, in.level, cur.size(), scratch8_, pool_row_);
    tmask_.setTo(0, scratch8_);
  }
  if (!in.previous_flare.empty()) {
    pool_any(in.previous_flare, in.level, prev.size(), scratch8_, pool_row_);
    cv::warpPerspective(scratch8_, pflare_, to_cv(g.HL), cur.size(), cv::INTER_NEAREST,
                        cv::BORDER_CONSTANT, cv::Scalar(0));
    cv::dilate(pflare_, pflare_, cv::Mat());
    tmask_.setTo(0, pflare_);
  }
  if (in.far_only) {
    pool_any(far_, in.level, cur.size(), scratch8_, pool_row_);
    const int band = static_cast<int>(std::ceil(in.params.far_band_px * g.S(1, 1)));
    if (band > 0) {
      if (far_kernel_.rows != 2 * band + 1) {
        far_kernel_ = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(1, 2 * band + 1));
      }
      cv::dilate(scratch8_, scratch8_, far_kernel_);
    }
    cv::compare(scratch8_, 0, pflare_, cv::CMP_EQ);  // pflare_ reused as scratch
    tmask_.setTo(0, pflare_);
  }
  tmask_.row(0).setTo(0);
  tmask_.row(cur.rows - 1).setTo(0);
  tmask_.col(0).setTo(0);
  tmask_.col(cur.cols - 1).setTo(0);
  cv::Sobel(t_, gx_, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(t_, gy_, CV_32F, 0, 1, 3, 0.125);
}

bool FrameRegistration::select_points(const LevelGeometry& g, Eigen::Matrix3d& A_all,
                                      Eigen::Matrix3d& B_all) {
  // One pass over the template: the texture test's sums on all usable pixels, and the strongest
  // gradient of each cell kept for the iterations (sparse direct alignment).
  const cv::Size size = t_.size();
  const double fx = g.fx, fy = g.fy, cx = g.cx, cy = g.cy;
  const int cell = std::max(
      2,
      static_cast<int>(std::lround(std::sqrt(static_cast<double>(size.area()) / kTargetPoints))));
  const int ncx = (size.width + cell - 1) / cell;
  const int ncy = (size.height + cell - 1) / cell;
  best_.assign(static_cast<std::size_t>(ncx * ncy), Point{});
  A_all = Eigen::Matrix3d::Zero();
  B_all = Eigen::Matrix3d::Zero();
  double count = 0.0;
  for (int y = 1; y < size.height - 1; ++y) {
    const float* gxr = gx_.ptr<float>(y);
    const float* gyr = gy_.ptr<float>(y);
    const float* tr = t_.ptr<float>(y);
    const std::uint8_t* m = tmask_.ptr<std::uint8_t>(y);
    Point* row_cells = best_.data() + static_cast<std::ptrdiff_t>((y / cell) * ncx);
    // The texture sums on every other row and column (an average: a quarter of the pixels
    // estimate it well); the cell maxima on every pixel.
    const bool texture_row = (y & 1) == 0;
    const double v = (y - cy) / fy;
    for (int x = 1; x < size.width - 1; ++x) {
      if (m[x] == 0) continue;
      const float g2 = gxr[x] * gxr[x] + gyr[x] * gyr[x];
      Point& b = row_cells[x / cell];
      if (g2 > b.g2) b = {static_cast<float>(x), static_cast<float>(y), tr[x], g2, 0, 0, 0};
      if (!texture_row || (x & 1) != 0) continue;
      const double u = (x - cx) / fx;
      const double j00 = -fx * u * v, j01 = fx * (1 + u * u), j02 = -fx * v;
      const double j10 = -fy * (1 + v * v), j11 = fy * u * v, j12 = fy * u;
      const double g0 = gxr[x];
      const double g1 = gyr[x];
      const double s0 = j00 * g0 + j10 * g1;
      const double s1 = j01 * g0 + j11 * g1;
      const double s2 = j02 * g0 + j12 * g1;
      A_all(0, 0) += s0 * s0;
      A_all(0, 1) += s0 * s1;
      A_all(0, 2) += s0 * s2;
      A_all(1, 1) += s1 * s1;
      A_all(1, 2) += s1 * s2;
      A_all(2, 2) += s2 * s2;
      B_all(0, 0) += j00 * j00 + j10 * j10;
      B_all(0, 1) += j00 * j01 + j10 * j11;
      B_all(0, 2) += j00 * j02 + j10 * j12;
      B_all(1, 1) += j01 * j01 + j11 * j11;
      B_all(1, 2) += j01 * j02 + j11 * j12;
      B_all(2, 2) += j02 * j02 + j12 * j12;
      count += 1;
    }
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      A_all(b, a) = A_all(a, b);
      B_all(b, a) = B_all(a, b);
    }
  }
  if (count < 64) return false;
  points_.clear();
  for (Point b : best_) {
    if (!(b.g2 > 0)) continue;
    const Eigen::Matrix<double, 2, 3> J = g.jacobian(b.x, b.y);
    const int xi = static_cast<int>(b.x);
    const int yi = static_cast<int>(b.y);
    const Eigen::Vector3d sd =
        J.transpose() * Eigen::Vector2d(gx_.at<float>(yi, xi), gy_.at<float>(yi, xi));
    b.sd0 = static_cast<float>(sd(0));
    b.sd1 = static_cast<float>(sd(1));
    b.sd2 = static_cast<float>(sd(2));
    points_.push_back(b);
  }
  return points_.size() >= 64;
}

std::optional<std::string> FrameRegistration::iterate(const LevelGeometry& g,
                                                      const RegistrationParams& p, Alignment& a,
                                                      RegistrationResult& r) {
  // Iterations over the selected pixels: T(x) ~ I(HL^-1 W x).
  const int iw = i_.cols;
  const int ih = i_.rows;
  samples_.resize(points_.size());
  double cutoff = std::numeric_limits<double>::infinity();
  for (int it = 0; it < p.max_iterations; ++it) {
    ++r.iterations;
    const Eigen::Matrix3d M = g.HL_inv * a.W;
    // Bilinear samples of the previous level; NaN outside it.
    double n = 0, st = 0, stt = 0, si = 0, sii = 0, sti = 0;
    for (std::size_t k = 0; k < points_.size(); ++k) {
      const Point& q = points_[k];
      const double wz = M(2, 0) * q.x + M(2, 1) * q.y + M(2, 2);
      const double sx = (M(0, 0) * q.x + M(0, 1) * q.y + M(0, 2)) / wz;
      const double sy = (M(1, 0) * q.x + M(1, 1) * q.y + M(1, 2)) / wz;
      if (!(sx >= 0 && sy >= 0 && sx < iw - 1 && sy < ih - 1)) {
        samples_[k] = std::numeric_limits<float>::quiet_NaN();
        continue;
      }
      const int x0 = static_cast<int>(sx);
      const int y0 = static_cast<int>(sy);
      const float ax = static_cast<float>(sx - x0);
      const float ay = static_cast<float>(sy - y0);
      const float* r0 = i_.ptr<float>(y0) + x0;
      const float* r1 = i_.ptr<float>(y0 + 1) + x0;
      const float v =
          (1 - ay) * ((1 - ax) * r0[0] + ax * r0[1]) + ay * ((1 - ax) * r1[0] + ax * r1[1]);
      samples_[k] = v;
      n += 1;
      st += q.t;
      stt += static_cast<double>(q.t) * q.t;
      si += v;
      sii += static_cast<double>(v) * v;
      sti += static_cast<double>(q.t) * v;
    }
    if (n < 64) return "too few pixels inside the previous frame";
    const double mt = st / n;
    const double mi = si / n;
    const double vt = std::max(stt / n - mt * mt, 1e-9);
    const double vi = std::max(sii / n - mi * mi, 1e-9);
    a.correlation = (sti / n - mt * mi) / std::sqrt(vt * vi);
    const double gain = std::sqrt(vt / vi);

    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    double e2 = 0.0;
    double ne = 0.0;
    for (std::size_t k = 0; k < points_.size(); ++k) {
      const float v = samples_[k];
      if (std::isnan(v)) continue;
      const Point& q = points_[k];
      const double e = gain * (v - mi) - (q.t - mt);
      if (std::abs(e) > cutoff) continue;
      const Eigen::Vector3d sd(q.sd0, q.sd1, q.sd2);
      A.noalias() += sd * sd.transpose();
      b.noalias() += sd * e;
      e2 += e * e;
      ne += 1;
    }
    if (ne < 32) return "too few inliers";
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(A);
    if (ldlt.info() != Eigen::Success) return "singular normal matrix";
    const Eigen::Vector3d dw = ldlt.solve(b);
    if (!dw.allFinite()) return "singular";
    // Standard error of the displacement at the corners: residual variance through A^-1.
    const Eigen::Matrix3d C = (e2 / ne) * ldlt.solve(Eigen::Matrix3d::Identity());
    a.rotation_cov = C;
    a.sigma_corner = 0.0;
    for (double x : {0.0, t_.cols - 1.0}) {
      for (double y : {0.0, t_.rows - 1.0}) {
        const Eigen::Matrix<double, 2, 3> J = g.jacobian(x, y);
        const Eigen::Matrix2d cov = J * C * J.transpose();
        const double lmax = 0.5 * (cov.trace() + std::sqrt(std::pow(cov(0, 0) - cov(1, 1), 2) +
                                                           4 * cov(0, 1) * cov(0, 1)));
        a.sigma_corner = std::max(a.sigma_corner, std::sqrt(std::max(lmax, 0.0)));
      }
    }
    const Eigen::Matrix3d dW = g.rotation_warp(dw);
    a.W = a.W * dW.inverse();
    // Robust cut for the next iteration, with a floor: on noiseless flat regions the residual
    // scale collapses and would cut away the edges that carry the alignment.
    cutoff = p.robust_k * std::max(std::sqrt(e2 / ne), kMinResidualSigma);
    const double step = max_displacement(dW, Eigen::Matrix3d::Identity(), t_.size());
    if (step < p.convergence_px) break;
  }
  return std::nullopt;
}

double FrameRegistration::texture_snr(const LevelGeometry& g, const Alignment& a,
                                      const Eigen::Matrix3d& A_all, const Eigen::Matrix3d& B_all) {
  // The weakest direction of A_all (all usable template pixels) against what noise alone would
  // give. The noise's gradient energy is measured on the aligned residual
  // e = gain (I_w - mean) - (T - mean), which holds both frames' noise (half of it each) with
  // the pyramid's spatial correlation; misalignment and moving objects only raise it.
  const Eigen::Matrix3d M = g.HL_inv * a.W;
  cv::warpPerspective(i_, iw_, to_cv(M), t_.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                      cv::BORDER_REPLICATE);
  const double mt = cv::mean(t_, tmask_)[0];
  const double mi = cv::mean(iw_, tmask_)[0];
  cv::Scalar m_t, s_t, m_i, s_i;
  cv::meanStdDev(t_, m_t, s_t, tmask_);
  cv::meanStdDev(iw_, m_i, s_i, tmask_);
  const double gain = s_i[0] > 1e-9 ? s_t[0] / s_i[0] : 1.0;
  cv::addWeighted(iw_, gain, t_, -1.0, mt - gain * mi, iw_);  // iw_ = residual
  cv::Sobel(iw_, lap_, CV_32F, 1, 0, 3, 0.125);
  cv::Sobel(iw_, i_, CV_32F, 0, 1, 3, 0.125);  // i_ is free now
  double g2 = 0.0;
  double ng = 0.0;
  for (int y = 2; y < t_.rows - 1; y += 2) {
    const float* gxr = lap_.ptr<float>(y);
    const float* gyr = i_.ptr<float>(y);
    const std::uint8_t* m = tmask_.ptr<std::uint8_t>(y);
    for (int x = 2; x < t_.cols - 1; x += 2) {
      if (m[x] == 0) continue;
      g2 += static_cast<double>(gxr[x]) * gxr[x] + static_cast<double>(gyr[x]) * gyr[x];
      ng += 1;
    }
  }
  // Per component, of one frame: a quarter of the residual's |gradient|^2.
  const double noise_floor = std::max(g2 / std::max(ng, 1.0) / 4.0, 1e-6);
  const Eigen::GeneralizedSelfAdjointEigenSolver<Eigen::Matrix3d> ges(A_all, B_all);
  return ges.info() == Eigen::Success ? ges.eigenvalues().minCoeff() / noise_floor : 0.0;
}

FrameRegistration::Outcome FrameRegistration::align_once(const LevelInput& in, Eigen::Matrix3d& H,
                                                         RegistrationResult& r) {
  const RegistrationParams& p = in.params;
  const std::string stage = "gn" + std::to_string(in.level) + (in.far_only ? "(far)" : "");
  auto fail = [&](Outcome o, const std::string& why) {
    r.note += (r.note.empty() ? "" : "; ") + stage + ": " + why;
    return o;
  };
  const LevelGeometry g(in.level, H, K_);
  prepare_template(in, g);
  Eigen::Matrix3d A_all, B_all;
  if (!select_points(g, A_all, B_all)) return fail(Outcome::kNoTexture, "too few usable pixels");
  Alignment a;
  if (auto why = iterate(g, p, a, r)) return fail(Outcome::kNoTexture, *why);
  r.correlation = a.correlation;
  r.uncertainty_px = a.sigma_corner / g.S(0, 0);
  r.texture = texture_snr(g, a, A_all, B_all);
  if (!(r.texture >= 1.0 + p.min_texture_snr)) {
    std::ostringstream s;
    s << "texture " << r.texture << " x noise < " << 1.0 + p.min_texture_snr;
    return fail(Outcome::kNoTexture, s.str());
  }
  if (!(r.uncertainty_px <= p.max_uncertainty_px)) {
    std::ostringstream s;
    s << "uncertainty " << r.uncertainty_px << " px > " << p.max_uncertainty_px;
    return fail(Outcome::kRejected, s.str());
  }
  if (!(a.correlation >= p.min_correlation)) {
    std::ostringstream s;
    s << "correlation " << a.correlation << " < " << p.min_correlation;
    return fail(Outcome::kRejected, s.str());
  }
  const Eigen::Matrix3d H_new = g.S.inverse() * a.W.inverse() * g.S * H;
  if (!accept(H_new, p, r, stage)) return Outcome::kRejected;
  H = H_new;
  r.far_only = in.far_only;
  r.aligned = true;
  r.rotation_cov = 0.5 * (a.rotation_cov + a.rotation_cov.transpose());
  return Outcome::kAccepted;
}

RegistrationResult FrameRegistration::refine(const RegistrationFrames& frames,
                                             const Eigen::Matrix3d& H_imu, const Eigen::Matrix3d& K,
                                             const RegistrationParams& p) {
  const cv::Mat& current = frames.current;
  const cv::Mat& previous = frames.previous;
  const cv::Mat& current_flare = frames.current_flare;
  const cv::Mat& previous_flare = frames.previous_flare;
  const std::int64_t current_id = frames.current_id;
  const std::int64_t previous_id = frames.previous_id;
  RegistrationResult r;
  K_ = K;
  // The far field (sky plus a band of terrain below it, where the rotation model holds) is
  // made per level from this header (no copy).
  far_ = frames.current_sky;
  r.H_imu = H_imu;
  r.H = H_imu;
  if (p.method == RefineMethod::kNone) return r;
  // The fine level: width nearest fine_width_px; the coarse one coarse_steps above it, kept
  // at least 16 px wide.
  int fine = 0;
  for (int level = 1; level <= 10; ++level) {
    if (std::abs((current.cols >> level) - p.fine_width_px) <
        std::abs((current.cols >> fine) - p.fine_width_px)) {
      fine = level;
    }
  }
  int coarse = fine;
  while (coarse < fine + p.coarse_steps && (current.cols >> (coarse + 1)) >= 16 &&
         (current.rows >> (coarse + 1)) >= 16) {
    ++coarse;
  }
  const bool reuse = previous_id >= 0 && previous_id == current_.id &&
                     current_.base == previous.size() && current_.fine == fine &&
                     current_.coarse == coarse;
  if (reuse) {
    std::swap(previous_, current_);
  } else {
    build(previous, previous_id, fine, coarse, previous_);
  }
  build(current, current_id, fine, coarse, current_);

  // Phase correlation is only a starting point: if the coarse alignment from it fails, the
  // coarse alignment is tried from the IMU instead, and the phase result is dropped.
  Eigen::Matrix3d H = H_imu;
  bool coarse_ok = false;
  if (p.method == RefineMethod::kPhaseThenGaussNewton) {
    Eigen::Matrix3d Hp = H_imu;
    if (phase(coarse, p, Hp, r) && align(coarse, p, current_flare, previous_flare, Hp, r)) {
      H = Hp;
      coarse_ok = true;
      r.method += "+phase+gn" + std::to_string(coarse) + (r.far_only ? "(far)" : "");
    }
  }
  if (!coarse_ok) {
    Eigen::Matrix3d Hc = H_imu;
    if (align(coarse, p, current_flare, previous_flare, Hc, r)) {
      H = Hc;
      r.method += "+gn" + std::to_string(coarse) + (r.far_only ? "(far)" : "");
    }
  }
  if (fine < coarse) {
    Eigen::Matrix3d Hf = H;
    if (align(fine, p, current_flare, previous_flare, Hf, r)) {
      H = Hf;
      r.method += "+gn" + std::to_string(fine) + (r.far_only ? "(far)" : "");
    }
  }
  r.H = H;
  r.correction_px = max_displacement(H, H_imu, current.size());
  return r;
}

}  // namespace aotrack::detectors
