# Bench: the built-in default scene (configs/default.yaml: the Stanford bunny, 512 bins of 5 mm)
# as a single-laser capture: one laser spot at the wall centre, a 64x64 sensor grid over 1 m x
# 1 m (the phasor-field setup). Heavy: the reference is 2 x 128 ellipsoidal samples per bin over
# 2M (pair, bin) entries, with two visibility rays per sample.
# The pathtrace ladder reaches 1M paths so that both ladders cover the same seconds (about
# 9 minutes on 2 cores with the reference cached). Measured: docs/non-confocal.md.
# Run: ellipsis bench bench/bunny_single.yaml -o out/bench/bunny_single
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
  mode: single
  laser_spot: [0.0, 0.0]
  grid: [64, 64]
  extent: [1.0, 1.0]
  laser_position: [-0.5, 0.0, 0.25]
  sensor_position: [-0.5, 0.0, 0.25]
time: {bins: 512, bin_width: 0.005, start: 0.6}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [4096, 16384, 65536, 262144, 1048576]
    ellipsoidal: [2, 4, 8, 16, 32, 64]
  reference: {method: ellipsoidal, samples: 256}
