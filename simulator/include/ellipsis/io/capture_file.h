// Capture files: our tal layout (HDF5, CONVENTIONS.md "Output: capture file"), the Zaragoza NLOS
// dataset layout (HDF5), and Stanford LCT captures (MATLAB .mat: rect_data, width).
#pragma once

#include <filesystem>
#include <string>

#include "ellipsis/io/capture.h"

namespace ellipsis {

enum class CaptureFormat { Ellipsis, Zaragoza, Stanford };

// Writes the tal layout exactly (root keys: H, H_format, sensor_xyz, laser_xyz, sensor_grid_xyz,
// laser_grid_xyz, sensor_grid_normals, laser_grid_normals, sensor_grid_format,
// laser_grid_format, volume_format, delta_t, t_start, t_accounts_first_and_last_bounces,
// scene_info), atomically. Throws RuntimeError on I/O failure.
void write_tal_capture(const Capture& capture, const std::filesystem::path& path);

// Writes the Zaragoza dataset layout (confocal), atomically. Its times include the device legs:
// the writer adds them if the capture's times do not.
void write_zaragoza_capture(const Capture& capture, const std::filesystem::path& path);

// Writes a Stanford-style .mat (rect_data, width) for a square grid on the default wall whose
// times are wall-to-wall with t_start = 0 (used by tests; real ones come from the LCT release).
void write_stanford_capture(const Capture& capture, const std::filesystem::path& path);

// Reads any supported format (detected from the content, not the extension). Throws InputError
// naming the file when it is missing, unreadable or malformed.
Capture read_capture(const std::filesystem::path& path);
Capture read_capture(const std::filesystem::path& path, CaptureFormat format);

CaptureFormat detect_capture_format(const std::filesystem::path& path);

// Human-readable summary for `ellipsis info`: format, H shape, grid extent and spacing, bins,
// time range, total signal.
std::string capture_summary(const Capture& capture);

}  // namespace ellipsis
