// Capture files: our tal layout (HDF5, docs/conventions.md "Output: capture file"), the Zaragoza NLOS
// dataset layout (HDF5), and Stanford LCT captures (MATLAB .mat: rect_data, width).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "ellipsis/io/capture.h"

namespace ellipsis {

// Writes the tal layout exactly (root keys: H, H_format, sensor_xyz, laser_xyz, sensor_grid_xyz,
// laser_grid_xyz, sensor_grid_normals, laser_grid_normals, sensor_grid_format,
// laser_grid_format, volume_format, delta_t, t_start, t_accounts_first_and_last_bounces,
// scene_info), atomically, in the capture's mode: confocal and single H (T, Sx, Sy) H_format 1
// (single: a 1 x 1 laser grid), exhaustive H (T, Lx, Ly, Sx, Sy) H_format 2. Streams through
// CaptureStreamWriter (io/capture_stream.h). Throws RuntimeError on I/O failure.
void write_tal_capture(const Capture& capture, const std::filesystem::path& path);

// Writes the Zaragoza dataset layout, atomically. Its times include the device legs: the writer
// adds them if the capture's times do not. Legs L_p = |laser - l| + |s - sensor| differ per
// (laser spot l, sensor spot s) pair p, so one t0 cannot hold them: t0 = t_start + min_p L_p,
// and each histogram is shifted later by s_p = (L_p - min L) / delta_t bins. A whole-bin shift moves bins
// exactly; a fractional part f splits each bin's content (1-f, f) over the two bins it now
// overlaps (linear interpolation of the cumulative signal), which keeps every histogram's
// integral and its mean time (+ L_p) exact. The bin count grows by ceil(max s_p) so nothing is
// cut off. Layout written: MATLAB order as h5py sees it; confocal data (1, T, 1, Sy, Sx)
// float32, isConfocal 1; single and exhaustive data (1, T, 6, Sy, Sx, Ly, Lx), isConfocal 0,
// the capture in bounce slice 1 (six slices: tal recognises the orientation by them); grids
// (3, Y, X); a nominal hidden volume (unknown to us: a cube in front of the sensor grid).
//
// With per-order data (`orders` not empty, docs/path_orders.md) the bounce axis holds them as
// the Zaragoza datasets do: slice k = the paths with k hidden-scene vertices, so order n goes to
// slice n - 2, slice 0 (and every order not given) stays empty; `capture.H` is then only the
// header's sum and is not written. Confocal data get max order - 1 slices; rank-7 data keep six
// (tal's orientation rule), so they hold orders up to 7 (beyond: RuntimeError). Each order's
// array has the layout and size of capture.H (else RuntimeError) and gets the same leg shifts.
struct CaptureOrders {
  int first = 3;                        // H[i] holds order first + i
  std::vector<std::vector<float>> H;    // each in the layout of Capture::H
  bool empty() const { return H.empty(); }
};
void write_zaragoza_capture(const Capture& capture, const std::filesystem::path& path,
                            const CaptureOrders& orders = {});
// The highest order rank-7 (single, exhaustive) Zaragoza data hold: six bounce slices.
inline constexpr int kZaragozaRank7MaxOrder = 7;

// Writes a Stanford-style .mat (rect_data, width, bin_resolution) for a confocal square grid on
// the default wall whose times are wall-to-wall with t_start = 0 (used by tests; real ones come
// from the LCT release). Other captures (single, exhaustive among them): RuntimeError.
//
// Stanford reading: rect_data (N x N x T, column-major), width = half side (m); bins of
// bin_resolution seconds (4 ps when absent) times c = 3e8 m/s; t_start = 0, no device legs;
// grid = cell centres over [-width, width]^2 on the default wall; device positions unknown (0).
// Orientation: H(ix, iy, t) = rect_data(ix, N-1-iy, t) (0-based), so that our images (wall seen
// along +z, +y up: col = nx-1-ix, row = ny-1-iy) match the LCT paper's display
// (pixel(row, col) = vol(N-1-col, row)).
void write_stanford_capture(const Capture& capture, const std::filesystem::path& path);

// Reads any supported format (capture_format.h: detected from the content, not the extension:
// "MATLAB" header -> Stanford; HDF5 with `H` -> tal layout; HDF5 with `data` -> Zaragoza; a
// directory of frame_<iy>.exr -> EXR streaks). Throws InputError
// naming the file and the problem when it is missing, unreadable or malformed (missing key,
// wrong shape, non-finite H / grid / times, an H_format or laser grid that fits no mode).
// tal layout: also reads files written by tal itself (float64 scalars, integer normals, null
// volume_format). The mode is inferred: H_format 1 with the laser grid equal to the sensor grid
// (or absent) -> confocal; H_format 1 with one laser spot -> single; H_format 2 -> exhaustive.
// Zaragoza: confocal data (rank 5) in either orientation (Sx, Sy, bounces, T, colours) or
// (colours, T, bounces, Sy, Sx); single / exhaustive data (rank 7) as (colours, T, bounces, Sy,
// Sx, Ly, Lx) or (Ly, Lx, Sy, Sx, bounces, T, colours), as tal accepts (a 1 x 1 laser grid is
// single); colours and bounces summed; t_start = t0, legs included.
Capture read_capture(const std::filesystem::path& path);

// Human-readable summary for `ellipsis info`: format, H shape, grid extent and spacing, bins,
// delta_t, time range, whether device legs are included, device positions, total signal, max
// (and where), number of non-finite values.
std::string capture_summary(const Capture& capture);

}  // namespace ellipsis
