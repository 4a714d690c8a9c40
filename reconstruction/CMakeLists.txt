# Floor 3: reconstruction. Depends on captures (io) and core only, never on the renderer.
ellipsis_room_library(ellipsis_recon src)
target_link_libraries(ellipsis_recon PUBLIC ellipsis_io ellipsis_core
                                     PRIVATE PkgConfig::FFTW3F ${FFTW3F_THREADS_LIB} ellipsis::opencv
                                             ellipsis::hdf5)
# sqrt without errno lets the backprojection's inner loop vectorise (no NaN inputs there).
target_compile_options(ellipsis_recon PRIVATE -fno-math-errno)
