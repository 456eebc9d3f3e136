#include "pcl_outlier_filter.hpp"

#ifdef ARMAP_WITH_PCL
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#endif

namespace armap::bench {

#ifdef ARMAP_WITH_PCL
bool have_pcl() { return true; }

std::vector<bool> pcl_statistical_inliers(std::span<const Eigen::Vector3f> points, int k, double std_mul) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->points.reserve(points.size());
  for (const Eigen::Vector3f& p : points) cloud->points.emplace_back(p.x(), p.y(), p.z());
  cloud->width = static_cast<std::uint32_t>(cloud->points.size());
  cloud->height = 1;
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(cloud);
  sor.setMeanK(k);
  sor.setStddevMulThresh(std_mul);
  pcl::Indices kept;
  sor.filter(kept);
  std::vector<bool> inlier(points.size(), false);
  for (const auto i : kept) inlier[static_cast<std::size_t>(i)] = true;
  return inlier;
}
#else
bool have_pcl() { return false; }

std::vector<bool> pcl_statistical_inliers(std::span<const Eigen::Vector3f>, int, double) { return {}; }
#endif

}  // namespace armap::bench
