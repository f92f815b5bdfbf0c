%YAML:1.0
---
image_width: 800
image_height: 600
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 561.0, 0.0, 412.3, 0.0, 560.2, 287.6, 0.0, 0.0, 1.0 ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.27, 0.085, 0.001, -0.0008, -0.012 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 558.4, 0.0, 391.0, 0.0, 557.9, 309.4, 0.0, 0.0, 1.0 ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.265, 0.08, -0.0006, 0.0011, -0.011 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0.9990482215818578, 0.0, 0.043619387365336, 0.0, 1.0, 0.0, -0.043619387365336, 0.0, 0.9990482215818578 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -59.955979111121074, 0.6, 2.3174487754456026 ]
