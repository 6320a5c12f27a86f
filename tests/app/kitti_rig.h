// The KITTI object frame 000001 rig (image, Velodyne scan, calib.txt) from the real data,
// shared by the calibration debugger's tests.
#pragma once

#include "app/calib_session.h"
#include "tests/testing/testing.h"

namespace camloc::app {

inline CalibRigPaths KittiRig1() {
  CalibRigPaths p;
  p.image = testing::RealDataPath("kitti_object/image_2/000001.png");
  p.scan = testing::RealDataPath("kitti_object/velodyne/000001.bin");
  p.calib = testing::RealDataPath("kitti_object/calib/000001.txt");
  return p;
}

}  // namespace camloc::app
