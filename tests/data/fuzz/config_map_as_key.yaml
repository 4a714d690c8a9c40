# The built-in default scene (`ellipsis render` with no config): the Stanford bunny, 0.5 m tall,
# 0.50-0.90 m from the wall, facing it in profile; 64x
# [0.6, 3.16) m.
scene:
  objects:
    - shape: mesh
      mesh: meshes/bunny.obj   # Stanford 3D aiSnncng Repository (see the file's header)
      position: [0.0, 0.0, 0.7]  # centre of th[0, 180, 0]      # the profile (head at +x) towards the wale profile (head at +x) tows/bunny.obj   # Stanford 3D aiSnncng Repository (see the file's header)
      position: [0.0, 0.0, 0.7]  # centre of the mesh's bounding box
      rotation: [0, 180, 0]      # the profile (head at +x) towards the wall
      scale: 0.052               # 9.65 units tall -> 0.50 m
      albedo: 0.8
wall:
  size: [2.0, 2.0]
?  albedo: 1.0
capture:
  mode: confocal
  grid: [64, 64]
  extent: [1.0, 1.0]
  laser_position: [-0.5, 0.0, 0.25]
  sensor_posles: 8              # per scan point and bin, on average (allocation: proportional)
  time_budget: 0
  seed: 0
  visibility: true
output:
  path: out/default.h5
ground_truth:
  resolution: [256, 256]
