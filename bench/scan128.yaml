# Bench: cost against scan points. The occlusion scene (bench/occlusion.yaml) scanned at
# 128x128 (16x its scan points) with 64 bins of 2 cm.
scene:
  objects:
    - {shape: quad, size: [0.6, 0.6], position: [0.0, 0.0, 0.6], albedo: 0.8}
    - {shape: quad, size: [0.2, 0.2], position: [0.1, 0.05, 0.3], rotation: [0, 15, 0], albedo: 0.8}
capture: {grid: [128, 128], extent: [0.8, 0.8]}
time: {bins: 64, bin_width: 0.02, start: 0.5}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [256, 1024, 4096, 16384]
    ellipsoidal: [1, 4, 16, 64]
  reference: {method: ellipsoidal, samples: 512}
