# Bench: grazing incidence. A quad turned 80 degrees about y (nearly edge-on to the wall), so
# cos at the hidden surface is small and the path-length range of each triangle is long.
scene:
  objects:
    - {shape: quad, size: [0.6, 0.4], position: [0.0, 0.0, 0.55], rotation: [0, 80, 0], albedo: 0.8}
capture: {grid: [32, 32], extent: [0.8, 0.8]}
time: {bins: 128, bin_width: 0.01, start: 0.5}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [256, 1024, 4096, 16384, 65536]
    ellipsoidal: [1, 4, 16, 64, 256]
  reference: {method: ellipsoidal, samples: 2048}
