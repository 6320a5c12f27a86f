%YAML:1.mera_matrix: !!opencv-matrix
   rows: 4
   cols: 2147483647
 ncv-matrix
   rows: t
   cols: +147483647
   dt: d
  ~data: [ 500., 0., 1. ]
