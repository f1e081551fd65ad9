#include "frontend/odometry/lucas_kanade.h"

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include <cmath>

namespace stripeslam {
namespace {

struct Level {
  cv::Mat image;   // CV_32F
  cv::Mat dx, dy;  // CV_32F gradients (image a only)
};

// Each level padded by `pad` replicated pixels on every side, so that
// windows near the border still fit (as OpenCV's tracker does).
std::vector<Level> Pyramid(const cv::Mat& image,
                           int levels,
                           int pad,
                           bool gradients) {
  std::vector<cv::Mat> plain(levels + 1);
  image.convertTo(plain[0], CV_32F);
  for (int l = 1; l <= levels; ++l) cv::pyrDown(plain[l - 1], plain[l]);
  std::vector<Level> pyramid(levels + 1);
  for (int l = 0; l <= levels; ++l) {
    cv::copyMakeBorder(
        plain[l], pyramid[l].image, pad, pad, pad, pad, cv::BORDER_REPLICATE);
    if (gradients) {
      // Scharr's kernel sums to 32 across its smoothing direction and 2
      // across the difference: 1/32 gives grey levels per pixel.
      cv::Scharr(pyramid[l].image, pyramid[l].dx, CV_32F, 1, 0, 1.0 / 32);
      cv::Scharr(pyramid[l].image, pyramid[l].dy, CV_32F, 0, 1, 1.0 / 32);
    }
  }
  return pyramid;
}

// Bilinear sample; the caller keeps (x, y) within [0, cols - 1) x [0, rows -
// 1).
float Sample(const cv::Mat& m, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  const float fx = static_cast<float>(x - x0), fy = static_cast<float>(y - y0);
  const float* r0 = m.ptr<float>(y0) + x0;
  const float* r1 = m.ptr<float>(y0 + 1) + x0;
  return (1 - fy) * ((1 - fx) * r0[0] + fx * r0[1]) +
         fy * ((1 - fx) * r1[0] + fx * r1[1]);
}

// Whether a window fits `margin` pixels inside a (padded) level: at full
// resolution the margin is the padding, so no replicated pixel is matched.
bool WindowInside(const cv::Mat& m,
                  const Eigen::Vector2d& centre,
                  int half,
                  int margin) {
  return centre.x() - half >= margin && centre.y() - half >= margin &&
         centre.x() + half < m.cols - 1 - margin &&
         centre.y() + half < m.rows - 1 - margin;
}

}  // namespace

void TrackLucasKanade(const cv::Mat& image_a,
                      const cv::Mat& image_b,
                      const std::vector<Eigen::Vector2d>& from,
                      std::vector<Eigen::Vector2d>* to,
                      std::vector<bool>* tracked,
                      const LucasKanadeOptions& options) {
  tracked->assign(from.size(), false);
  if (image_a.empty() || image_a.size() != image_b.size() ||
      image_a.type() != CV_8UC1 || image_b.type() != CV_8UC1 ||
      to->size() != from.size()) {
    return;
  }
  const int levels = std::max(0, options.pyramid_levels);
  const int half = options.window_px / 2;
  const int pad = half + 2;
  const std::vector<Level> a = Pyramid(image_a, levels, pad, true);
  const std::vector<Level> b = Pyramid(image_b, levels, pad, false);
  const int n = (2 * half + 1) * (2 * half + 1);
  std::vector<float> templ(n), gx(n), gy(n);
  for (size_t i = 0; i < from.size(); ++i) {
    Eigen::Vector2d displacement = (*to)[i] - from[i];
    bool ok = true;
    for (int l = levels; l >= 0 && ok; --l) {
      const double scale = 1.0 / (1 << l);
      const Eigen::Vector2d p =
          from[i] * scale + Eigen::Vector2d::Constant(pad);
      Eigen::Vector2d d = displacement * scale;
      // A coarse level where the window does not fit or is flat is
      // skipped (the guess is good to a few pixels); full resolution must
      // track.
      const int margin = l == 0 ? pad : 0;
      if (!WindowInside(a[l].image, p, half, margin)) {
        ok = l > 0;
        continue;
      }
      // The template and its gradient, and the gradient matrix G.
      Eigen::Matrix2d g = Eigen::Matrix2d::Zero();
      int k = 0;
      for (int y = -half; y <= half; ++y) {
        for (int x = -half; x <= half; ++x, ++k) {
          templ[k] = Sample(a[l].image, p.x() + x, p.y() + y);
          gx[k] = Sample(a[l].dx, p.x() + x, p.y() + y);
          gy[k] = Sample(a[l].dy, p.x() + x, p.y() + y);
          g(0, 0) += gx[k] * gx[k];
          g(0, 1) += gx[k] * gy[k];
          g(1, 1) += gy[k] * gy[k];
        }
      }
      g(1, 0) = g(0, 1);
      const double min_eigenvalue =
          Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(g).eigenvalues()(0);
      if (!(min_eigenvalue / n >= options.min_eigenvalue)) {
        ok = l > 0;
        continue;
      }
      const Eigen::Matrix2d g_inverse = g.inverse();
      for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
        const Eigen::Vector2d q = p + d;
        if (!WindowInside(b[l].image, q, half, margin)) {
          ok = l > 0;
          break;
        }
        Eigen::Vector2d mismatch = Eigen::Vector2d::Zero();
        k = 0;
        for (int y = -half; y <= half; ++y) {
          for (int x = -half; x <= half; ++x, ++k) {
            const double e =
                Sample(b[l].image, q.x() + x, q.y() + y) - templ[k];
            mismatch += e * Eigen::Vector2d(gx[k], gy[k]);
          }
        }
        const Eigen::Vector2d step = g_inverse * mismatch;
        d -= step;
        if (step.squaredNorm() < options.epsilon_px * options.epsilon_px) break;
      }
      displacement = d / scale;
    }
    if (!ok) continue;
    (*to)[i] = from[i] + displacement;
    (*tracked)[i] = true;
  }
}

void TrackForwardBackward(const cv::Mat& image_a,
                          const cv::Mat& image_b,
                          const std::vector<Eigen::Vector2d>& from,
                          std::vector<Eigen::Vector2d>* to,
                          std::vector<bool>* kept,
                          double max_forward_backward_px,
                          const LucasKanadeOptions& options) {
  std::vector<Eigen::Vector2d> back = from;
  std::vector<bool> tracked, tracked_back;
  TrackLucasKanade(image_a, image_b, from, to, &tracked, options);
  TrackLucasKanade(image_b, image_a, *to, &back, &tracked_back, options);
  const double max2 = max_forward_backward_px * max_forward_backward_px;
  kept->assign(from.size(), false);
  for (size_t i = 0; i < from.size(); ++i) {
    (*kept)[i] = tracked[i] && tracked_back[i] &&
                 (back[i] - from[i]).squaredNorm() <= max2;
  }
}

}  // namespace stripeslam
