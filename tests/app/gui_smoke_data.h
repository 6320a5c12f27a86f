// The GUI smoke test's data set and checks: a small generated room with a sequence, the
// comparison of the GUI's estimates with camloc-cli localize's, and an image's contrast.
#pragma once

#include <gtest/gtest.h>

#include <QImage>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/pose.h"
#include "core/io/calibration_io.h"
#include "core/io/image_io.h"
#include "core/io/point_cloud_io.h"
#include "core/io/trajectory_io.h"
#include "tests/testing/testing.h"

namespace camloc::app::smoke {

namespace fs = std::filesystem;

// A 20 x 12 x 4 m room of points with intensity stripes, and a 5-frame sequence looking
// along +x through it.
inline std::string MakeDataset() {
  const fs::path root = testing::MakeTempDir("camloc-gui");
  const fs::path garage = root / "G0", seq = garage / "T0_J0_K0";
  fs::create_directories(seq / "images");
  PointCloud map;
  for (double a = 0; a <= 20; a += 0.1)
    for (double b = 0; b <= 4; b += 0.1) {
      for (double y : {0.0, 12.0}) {
        map.xyz.emplace_back(a, y, b);
        map.intensity.push_back(std::fmod(a, 2.0) < 1.0 ? 0.2f : 0.9f);
      }
    }
  for (double a = 0; a <= 12; a += 0.1)
    for (double b = 0; b <= 4; b += 0.1) {
      map.xyz.emplace_back(20.0, a, b);
      map.intensity.push_back(std::fmod(a, 2.0) < 1.0 ? 0.3f : 0.8f);
    }
  EXPECT_TRUE(io::WritePcd((garage / "map.pcd").string(), map).ok());

  io::Calibration calib;
  calib.camera = PinholeCamera(100, 100, 79.5, 59.5, 160, 120);
  calib.format = "camloc-yaml";
  EXPECT_TRUE(io::WriteCalibrationYaml((seq / "calib.yaml").string(), calib).ok());
  Trajectory gt;
  // Camera looks along world +x: camera z = world x, camera x = world -y, camera y = world -z.
  Eigen::Matrix3d R;
  R << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  for (int i = 0; i < 5; ++i) {
    gt.Add(i * 0.5, Pose(R, Eigen::Vector3d(2.0 + i, 6.0, 1.5)));
    cv::Mat img(120, 160, CV_8UC3, cv::Scalar(60 + 20 * i, 90, 120));
    cv::circle(img, {80, 60}, 20, cv::Scalar(250, 250, 250), -1);
    char name[32];
    std::snprintf(name, sizeof name, "%06d.png", i);
    EXPECT_TRUE(io::WriteImage((seq / "images" / name).string(), img).ok());
  }
  EXPECT_TRUE(io::WriteTrajectory((seq / "poses.tum").string(), gt, io::TrajectoryFormat::kTum).ok());
  return root.string();
}

#ifdef CAMLOC_CLI_PATH
// Runs camloc-cli localize on the data set's sequence with `args` and expects the estimate
// `gui` (the GUI's, frame by frame) to equal its output, which holds every digit (17).
// Returns the CLI's trajectory (empty when it could not run).
inline Trajectory ExpectCliGives(const std::string& root, const std::string& args, const std::string& out,
                          const std::vector<std::optional<Pose>>& gui) {
  const std::string cmd = std::string(CAMLOC_CLI_PATH) + " localize --quiet --data " + root + "/G0/T0_J0_K0 " +
                          args + " --out " + out;
  EXPECT_EQ(testing::RunCommand(cmd), 0) << cmd;
  auto cli = io::ReadTrajectory(out);
  EXPECT_TRUE(cli.ok()) << cli.message();
  if (!cli.ok()) return {};
  EXPECT_EQ(cli->size(), gui.size());
  for (size_t i = 0; i < std::min(gui.size(), cli->size()); ++i) {
    if (!gui[i]) {
      ADD_FAILURE() << "the GUI has no estimate of frame " << i;
      continue;
    }
    const PoseError e = ComputePoseError(*gui[i], cli->poses[i]);
    EXPECT_LT(e.trans_m, 1e-9) << "frame " << i;
    EXPECT_LT(e.rot_deg(), 1e-5) << "frame " << i;
  }
  return *cli;
}
#endif

inline double ImageStdDev(const QImage& img) {
  if (img.isNull()) return 0;
  const QImage rgb = img.convertToFormat(QImage::Format_RGB888);
  cv::Mat m(rgb.height(), rgb.width(), CV_8UC3, const_cast<uchar*>(rgb.bits()), rgb.bytesPerLine());
  cv::Scalar mean, stddev;
  cv::meanStdDev(m, mean, stddev);
  return stddev[0] + stddev[1] + stddev[2];
}

}  // namespace camloc::app::smoke
