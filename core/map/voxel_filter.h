// Voxel-grid downsampling of a point cloud.
#pragma once

#include "core/geometry/point_cloud.h"

namespace camloc::map {

// One point per occupied cubic voxel of edge voxel_m (metres), voxel boundaries at
// integer multiples of voxel_m in the cloud's frame: the mean xyz of the voxel's points,
// and the mean intensity when the cloud has intensity. Points with a non-finite
// coordinate are ignored. Output ordered by voxel (x-major). Preconditions (CheckError):
// voxel_m finite and > 0, and the cloud's extent at most 2^21 voxels per axis.
PointCloud VoxelDownsample(const PointCloud& cloud, double voxel_m);

}  // namespace camloc::map
