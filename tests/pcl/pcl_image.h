// A BGR image as PCL's organized pcl::RGB cloud (the image input of pcl::people::PersonClassifier).
#pragma once

#include <opencv2/core/mat.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

namespace rgbd_people::test {

inline pcl::PointCloud<pcl::RGB>::Ptr toPclImage(const cv::Mat& bgr) {
  pcl::PointCloud<pcl::RGB>::Ptr c(new pcl::PointCloud<pcl::RGB>(bgr.cols, bgr.rows));
  for (int v = 0; v < bgr.rows; ++v)
    for (int u = 0; u < bgr.cols; ++u) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(v, u);
      pcl::RGB& q = (*c)(u, v);
      q.b = p[0];
      q.g = p[1];
      q.r = p[2];
      q.a = 255;
    }
  return c;
}

}  // namespace rgbd_people::test
