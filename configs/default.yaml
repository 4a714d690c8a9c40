# The built-in default scene (`ellipsis render` with no config): the Stanford bunny, 0.5 m tall,
# 0.50-0.90 m from the wall, facing it in profile; 64x64 confocal scan over 1 m x 1 m; 512 bins of
# 5 mm. The bins start at 0.6 m: the shortest path in this scene is 1.008 m and the longest
# 2.648 m (corner scan point to the far side of the bunny), so the whole signal fits in
# [0.6, 3.16) m.
scene:
  objects:
    - shape: mesh
      mesh: meshes/bunny.obj   # Stanford 3D Scanning Repository (see the file's header)
      position: [0.0, 0.0, 0.7]  # centre of the mesh's bounding box
      rotation: [0, 180, 0]      # the profile (head at +x) towards the wall
      scale: 0.052               # 9.65 units tall -> 0.50 m
      albedo: 0.8
wall:
  size: [2.0, 2.0]
  albedo: 1.0
capture:
  mode: confocal
  grid: [64, 64]
  extent: [1.0, 1.0]
  laser_position: [-0.5, 0.0, 0.25]
  sensor_position: [-0.5, 0.0, 0.25]
time:
  bins: 512
  bin_width: 0.005
  start: 0.6
  include_device_legs: false
render:
  method: ellipsoidal     # ellipsoidal path connections (README "Rendering methods")
  samples: 8              # per scan point and bin, on average (allocation: deviation)
  time_budget: 0
  seed: 0
  visibility: true
output:
  path: out/default.h5
ground_truth:
  resolution: [256, 256]
