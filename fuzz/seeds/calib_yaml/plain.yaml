%YAML:1.0
---
# camloc camera calibration: pinhole K (pixels), distortion k1 k2 p1 p2 k3,
# camera_from_lidar maps LiDAR points (metres) into the OpenCV camera frame.
image_width: 1242
image_height: 375
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 7.1885599999999999e+02, 0., 6.0719280000000003e+02, 0.,
       7.1885599999999999e+02, 1.8521570000000000e+02, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
camera_from_lidar: !!opencv-matrix
   rows: 4
   cols: 4
   dt: d
   data: [ 0., 0., 1., 5.9999999999999998e-02, -1., 0., 0.,
       -8.0000000000000002e-02, 0., -1., 0., -2.7000000000000002e-01, 0.,
       0., 0., 1. ]
