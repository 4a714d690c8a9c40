# Bench: occlusion. A small square occluder at 0.3 m casts a shadow on a larger back quad at
# 0.6 m (two planes: every ellipsoidal sample needs a visibility ray). 32x32 scan, 128 bins.
scene:
  objects:
    - {shape: quad, size: [0.6, 0.6], position: [0.0, 0.0, 0.6], albedo: 0.8}
    - {shape: quad, size: [0.2, 0.2], position: [0.1, 0.05, 0.3], rotation: [0, 15, 0], albedo: 0.8}
capture: {grid: [32, 32], extent: [0.8, 0.8]}
time: {bins: 128, bin_width: 0.01, start: 0.5}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [256, 1024, 4096, 16384, 65536]
    ellipsoidal: [1, 4, 16, 64, 256]
  reference: {method: ellipsoidal, samples: 2048}
