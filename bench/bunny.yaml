# Bench: the built-in default scene (configs/default.yaml: the Stanford bunny, 64x64 scan, 512
# bins of 5 mm), with a bench ladder. Heavy: the reference is 2 x 512 ellipsoidal samples per bin
# over 2M (point, bin) pairs (about two minutes on 2 cores), its own error about 0.07 %: the
# protocol of the firefly figures (p99.9 and worst bin against a 2 x 512-sample reference).
# Run: ellipsis bench bench/bunny.yaml -o out/bench/bunny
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
  grid: [64, 64]
  extent: [1.0, 1.0]
  laser_position: [-0.5, 0.0, 0.25]
  sensor_position: [-0.5, 0.0, 0.25]
time: {bins: 512, bin_width: 0.005, start: 0.6}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [1024, 4096, 16384, 65536]
    ellipsoidal: [2, 4, 8, 16, 32, 64]
  reference: {method: ellipsoidal, samples: 1024}
