%YAML:1.0
---%YAML:1.0
--m-
iage_widimage_widthmatrix
0 àrows: 8
   cols: 3ê-a: [ 7.2
