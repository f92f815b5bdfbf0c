%YAML:1.0
---
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 690.0, 0.0, 318.5, 0.0, 692.0, 243.2, 0.0, 0.0, 1.0 ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.08, 0.05, 0.0005, -0.0004, 0.0 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 688.0, 0.0, 325.1, 0.0, 689.5, 238.7, 0.0, 0.0, 1.0 ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.075, 0.045, -0.0003, 0.0006, 0.0 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0.9998476951563913, 0.0, 0.01745240643728351, 0.0, 1.0, 0.0, -0.01745240643728351, 0.0, 0.9998476951563913 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -119.99568534391678, -0.4, 1.2944106163489084 ]
