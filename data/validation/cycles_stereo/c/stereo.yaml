%YAML:1.0
---
image_width: 752
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 820.0, 0.0, 370.2, 0.0, 818.1, 251.9, 0.0, 0.0, 1.0 ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.15, 0.12, 0.0002, 0.0001, -0.02 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 823.5, 0.0, 381.7, 0.0, 821.6, 229.4, 0.0, 0.0, 1.0 ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -0.145, 0.11, -0.0004, 0.0003, -0.018 ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0.9986295347545738, 0.0, 0.052335956242943835, 0.0, 1.0, 0.0, -0.052335956242943835, 0.0, 0.9986295347545738 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -149.71592627882166, -1.2, 9.348337738573436 ]
