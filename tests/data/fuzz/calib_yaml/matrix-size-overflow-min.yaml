%YAML:1.0
---
image_width: 640
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 4
   cols: 2147483647
   dt: d
   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]
