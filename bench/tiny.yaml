# Bench smoke scene (seconds): one tilted quad, 8x8 scan, 64 bins. `ellipsis bench bench/tiny.yaml`
scene:
  objects:
    - shape: quad
      size: [0.4, 0.3]
      position: [0.05, 0.0, 0.45]
      rotation: [20, 10, 0]
      albedo: 0.8
capture: {grid: [8, 8], extent: [0.5, 0.5]}
time: {bins: 64, bin_width: 0.015, start: 0.8}
bench:
  ladder:
    pathtrace: [64, 256, 1024, 4096, 16384]
    ellipsoidal: [1, 4, 16, 64]
  reference: {method: ellipsoidal, samples: 2048}
