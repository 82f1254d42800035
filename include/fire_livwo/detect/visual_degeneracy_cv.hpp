#pragma once
/// @file The cv::Mat entry point of the visual degeneracy detector (visual_degeneracy.hpp).

#include <fire_livwo/detect/visual_degeneracy.hpp>

#include <opencv2/core.hpp>

namespace fire_livwo {

/// Scores any 2-D cv::Mat: depth CV_8U, CV_16U (full scale 65535) or CV_32F (full scale 1), with
/// 1, 3 (OpenCV's B,G,R order; any order gives the same O_V) or 4 channels (the 4th, alpha, is
/// ignored). Anything else, an empty image or non-finite pixels give valid = false with a reason;
/// throws std::invalid_argument only on a bad configuration.
VisualDegeneracyResult evaluate_visual_degeneracy(const cv::Mat& image,
                                                  const VisualDegeneracyConfig& config = {});

}  // namespace fire_livwo
