# Bench: cost against triangle count, the large end. bench/growth_bunny.yaml's bunny in four
# rounds of midpoint subdivision (tessellation 4: 940,544 triangles, the same surface, so the same
# transient), above render.cluster_above: the two-level choice (docs/rendering.md "Clusters").
# Run: ellipsis bench bench/growth_bunny_1m.yaml -o out/bench/growth_bunny_1m
scene:
  objects:
    - shape: mesh
      mesh: ../configs/meshes/bunny.obj
      position: [0.0, 0.0, 0.7]
      rotation: [0, 180, 0]
      scale: 0.052
      tessellation: 4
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
