find_package(GTest REQUIRED)
include(GoogleTest)

# Two tiers, as ctest labels: `fast` (the edit-test loop: the whole tier in well under a minute on
# 2 cores, `ctest --test-dir build -L fast`) and `slow` (the 10^6-case fuzz shards, statistical
# render comparisons, real-data reconstructions, the dataset CLI and Snakemake workflow: each
# several seconds or more). A test is slow when its name matches one of these GoogleTest filter
# patterns; every other test is fast. `ctest` without -L runs both (bash .ci/test does).
set(ELLIPSIS_SLOW_TESTS
    "Shards/FuzzShard.*"                               # 10^6 random configurations per shard
    "DatasetWorkflow.*"                                # Snakemake end to end (~30 s)
    "DatasetCli.*"                                     # samples and renders scenes (~5 s)
    "StanfordData.*"                                   # reconstructs the real captures (~8 s)
    "AllMethods/LongCapture.*"                         # 4096-bin capture, bp/fbp (~2-6 s each)
    "EvaluateDataset.*"                                # renders and evaluates a dataset (~10 s)
    "Ellipsoidal.AllocationAndVisibilityGuide*"        # statistical: many independent renders
    "Ellipsoidal.AgreesWithPathtraceOnTheBunny"        # statistical: two estimators agree
    "Ellipsoidal.SubdividedMeshKeepsTheMean"           # statistical: 56 renders, 58,784 triangles
    "EllipsoidalClusters.AgreeWithTheOneLevelChoicePerBin" # statistical: 160 renders
    "Ellipsoidal.OneSamplePass*"                       # statistical: 192 renders
    "Ellipsoidal.RouletteKeepsTheMean"                 # statistical: 192 renders
    "Ellipsoidal.StripsKeepTheMean"                    # statistical: 192 renders
    "TimeBudget.HoldsWhenOnePassIsLongerThanTheBudget" # a 1 s budget, timed
    "TimeBudget.PartialLastPassIsUnbiased"             # statistical: 32 renders
    "SensorFit.*"                                      # per-scan-point fits (~5-10 s each)
    "CliSensor.*"                                      # spad renders and a fit via the CLI
    "Multibounce.TwoFacingPatches*"                    # order 4 against a quadrature (~3-8 s)
    "EllipsoidalOrders.*Agrees*"                       # statistical: two estimators per order
    "ConvertPlotCommand.*"                            # convert, reconstruct, plot, video (~30 s)
    "Faults.*"                                         # kill -9 of render/reconstruct/bench (~40 s)
    "FullDisk.*"                                       # renders into a full tmpfs (~3 s)
    "H5pyReader.*")                                    # starts Python with h5py (~3 s)
list(JOIN ELLIPSIS_SLOW_TESTS ":" _slow_filter)

# One test program per room, each linking only what it tests; every tests/<room>/*.cpp is in it.
function(ellipsis_room_tests name dir)
  file(GLOB _srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT _srcs)
    return()
  endif()
  add_executable(${name} ${_srcs})
  ellipsis_warnings(${name})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    ELLIPSIS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ELLIPSIS_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
    ELLIPSIS_EXE="$<TARGET_FILE:ellipsis>")
  gtest_discover_tests(${name} TEST_FILTER "${_slow_filter}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 LABELS slow)
  gtest_discover_tests(${name} TEST_FILTER "-${_slow_filter}" DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 LABELS fast)
endfunction()

ellipsis_room_tests(test_core core ellipsis_core)
ellipsis_room_tests(test_geometry geometry ellipsis_geometry)
# test_io also builds files by hand (raw HDF5, matio) and decodes PNGs, to check the formats
# independently of our readers.
ellipsis_room_tests(test_io io ellipsis_io ellipsis::hdf5 PkgConfig::MATIO ellipsis::opencv
                    OpenEXR::OpenEXR)
ellipsis_room_tests(test_scene scene ellipsis_scene)
ellipsis_room_tests(test_render render ellipsis_render)
# test_bench also decodes the bench's PNG plot (OpenCV) independently of the writer.
ellipsis_room_tests(test_bench bench ellipsis_bench ellipsis::opencv)
ellipsis_room_tests(test_datasets datasets ellipsis_datasets)
ellipsis_room_tests(test_recon recon ellipsis_recon ellipsis_render)
# test_plot decodes the views (OpenCV) independently of the writer.
ellipsis_room_tests(test_plot plot ellipsis_plot ellipsis::opencv)
# test_apps decodes the PNGs and the video of `ellipsis plot` (OpenCV) independently of the
# writer, and corrupts files through the raw HDF5 API (tests/io/corrupt_hdf5.h). It links render
# as the program does: the estimators' option parsers (scene/estimator_options.h) register from
# there, and the sampled configs it parses carry their keys.
ellipsis_room_tests(test_apps apps ellipsis_datasets ellipsis_render ellipsis_io ellipsis::opencv
                    ellipsis::hdf5)
if(TARGET test_apps)
  add_dependencies(test_apps ellipsis)
endif()
