#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <vector>

namespace stripeslam {

// Pyramidal Lucas-Kanade point tracking (own code on imgproc, so that the
// project does not link OpenCV's video module, which pulls in its DNN
// module and with it a dynamic-TLS pattern LeakSanitizer crashes on).
struct LucasKanadeOptions {
  int window_px = 11;      // odd: the window is centred on the point
  int pyramid_levels = 2;  // levels below full resolution
  int max_iterations = 30;
  double epsilon_px = 0.01;  // stop when a step is this small
  // Smallest eigenvalue of the window's gradient matrix per pixel (grey
  // levels^2 per pixel^2): flatter windows say nothing about the motion.
  double min_eigenvalue = 0.02;
};

// Tracks each point `from` of image a into image b (8-bit, one channel,
// same size), starting at (*to)[i] (the guess) and leaving the result
// there; (*tracked)[i] is false where the window leaves an image or is too
// flat. A point at (u, v) is the pixel centre of column u, row v.
void TrackLucasKanade(const cv::Mat& image_a,
                      const cv::Mat& image_b,
                      const std::vector<Eigen::Vector2d>& from,
                      std::vector<Eigen::Vector2d>* to,
                      std::vector<bool>* tracked,
                      const LucasKanadeOptions& options = {});

// TrackLucasKanade from a to b and back again: (*kept)[i] is true where
// the point was tracked both ways and came back within
// max_forward_backward_px of where it started, the check that it followed
// the texture and not a look-alike.
void TrackForwardBackward(const cv::Mat& image_a,
                          const cv::Mat& image_b,
                          const std::vector<Eigen::Vector2d>& from,
                          std::vector<Eigen::Vector2d>* to,
                          std::vector<bool>* kept,
                          double max_forward_backward_px,
                          const LucasKanadeOptions& options = {});

}  // namespace stripeslam
