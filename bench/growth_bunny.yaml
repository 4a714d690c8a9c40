# Bench: cost against triangle count, the small end. The default scene's bunny (3674 triangles)
# on a 16x16 scan, 512 bins of 5 mm; bench/growth_bunny_1m.yaml is the same surface in 256x the
# triangles, so the two time-to-1 % figures give the cost of the triangle count alone.
# Run: ellipsis bench bench/growth_bunny.yaml -o out/bench/growth_bunny
scene:
  objects:
    - shape: mesh
      mesh: ../configs/meshes/bunny.obj
      position: [0.0, 0.0, 0.7]
      rotation: [0, 180, 0]
      scale: 0.052
      albedo: 0.8
wall: {size: [2.0, 2.0], albedo: 1.0}
capture:
  mode: confocal
  grid: [16, 16]
  extent: [1.0, 1.0]
  laser_position: [-0.5, 0.0, 0.25]
  sensor_position: [-0.5, 0.0, 0.25]
time: {bins: 512, bin_width: 0.005, start: 0.6}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [4096, 16384, 65536, 262144]
    ellipsoidal: [1, 2, 4, 8, 16, 32, 64]
  reference: {method: ellipsoidal, samples: 256}
