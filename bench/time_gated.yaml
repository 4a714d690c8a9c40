# Bench: the paper's own regime. The default bunny, but only 8 narrow bins (2 mm) around one
# path length (1.40 m: the bunny's front half for the central scan points), 32x32 scan. Binned
# path tracing spends almost every sample outside these bins; ellipsoidal connections spend
# nothing there.
scene:
  objects:
    - shape: mesh
      mesh: ../configs/meshes/bunny.obj
      position: [0.0, 0.0, 0.7]
      rotation: [0, 180, 0]
      scale: 0.052
      albedo: 0.8
capture: {grid: [32, 32], extent: [1.0, 1.0]}
time: {bins: 8, bin_width: 0.002, start: 1.392}
ground_truth: {enabled: false}
bench:
  ladder:
    pathtrace: [1024, 4096, 16384, 65536, 262144]
    ellipsoidal: [1, 4, 16, 64, 256, 1024]
  reference: {method: ellipsoidal, samples: 16384}
