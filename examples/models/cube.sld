0 0 -1 2  // this specifies the slide along the
          // -Z axis, with magnitude of 2
4         // this specifies there is 4 verticies

-1 -1 1
-1  1 1
 1  1 1
 1 -1 1
