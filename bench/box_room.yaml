# Bench: the inside of an open box with an object (docs/path_orders.md). A 0.6 m box whose open
# side faces the wall (back at z = 0.9, sides from z = 0.3), a 0.15 m cube inside; orders 3 to
# 5, each measured on its own.
scene:
  objects:
    - {shape: quad, size: [0.6, 0.6], position: [0.0, 0.0, 0.9], albedo: 0.7}
    - {shape: quad, size: [0.6, 0.6], position: [-0.3, 0.0, 0.6], rotation: [0, 90, 0], albedo: 0.7}
    - {shape: quad, size: [0.6, 0.6], position: [0.3, 0.0, 0.6], rotation: [0, 90, 0], albedo: 0.7}
    - {shape: quad, size: [0.6, 0.6], position: [0.0, -0.3, 0.6], rotation: [90, 0, 0], albedo: 0.7}
    - {shape: quad, size: [0.6, 0.6], position: [0.0, 0.3, 0.6], rotation: [90, 0, 0], albedo: 0.7}
    - {shape: box, size: [0.15, 0.15, 0.15], position: [0.05, -0.1, 0.65], rotation: [0, 30, 0], albedo: 0.8}
capture: {grid: [8, 8], extent: [0.4, 0.4]}
time: {bins: 64, bin_width: 0.05, start: 0.7}
render: {max_bounces: 5}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [1024, 4096, 16384, 65536]
    ellipsoidal: [4, 16, 64, 256]
  reference: {method: ellipsoidal, samples: 4096}
