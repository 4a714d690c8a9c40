# Bench: slivers. Two long, 5 mm wide strips (each two needle triangles of aspect 120:1), one
# parallel to the wall and one tilted: tiny solid angle for path tracing, thin sections for the
# ellipsoidal sampler.
scene:
  objects:
    - {shape: quad, size: [0.6, 0.005], position: [0.0, 0.1, 0.5], rotation: [0, 0, 30], albedo: 0.8}
    - {shape: quad, size: [0.6, 0.005], position: [0.0, -0.15, 0.6], rotation: [40, 20, 0], albedo: 0.8}
capture: {grid: [32, 32], extent: [0.8, 0.8]}
time: {bins: 128, bin_width: 0.01, start: 0.7}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [256, 1024, 4096, 16384, 65536]
    ellipsoidal: [1, 4, 16, 64, 256]
  reference: {method: ellipsoidal, samples: 2048}
