// Streaming capture output: the tal layout (docs/conventions.md "Output: capture file") written
// one laser spot at a time, so that an exhaustive capture never has to be held whole in memory.
//
//   CaptureStreamWriter out(header, "out.h5");   // header: every field but H (H is not read)
//   for (laser = 0; laser < out.slabs(); ++laser) out.write_laser_slab(laser, slab);
//   out.commit();                                // atomic rename into place
//
// Several files that belong together (a capture and its per-order siblings) commit with
// commit_together: all or none of them appear.
//
// A slab holds sensor_points() * bins floats, layout (sensor spot, t), time fastest: the
// histograms of every pair that shares one laser spot. Exhaustive captures have laser_points()
// slabs, written into H (T, Lx, Ly, Sx, Sy) as hyperslabs (H is chunked per laser spot, so a
// slab lands in whole chunks); confocal and single captures have exactly one slab (laser 0),
// which is all of H (T, Sx, Sy). Slabs may come in any order, each exactly once. Memory: one
// slab's transposition buffer, whatever the capture size.
//
// Writes are atomic (io/atomic_file.h): the file appears only on commit(), which refuses while
// a slab is missing; a writer destroyed without commit() removes its temporary file. Every
// function throws RuntimeError naming the target path on failure, and refuses non-finite values.
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <vector>

#include "ellipsis/io/capture.h"

namespace ellipsis {

class CaptureStreamWriter {
 public:
  // Validates the header (grids for its mode, bins, times; H is ignored) and creates the
  // temporary file with every key of the tal layout; H is filled by the slabs.
  CaptureStreamWriter(const Capture& header, const std::filesystem::path& path);
  ~CaptureStreamWriter();
  CaptureStreamWriter(const CaptureStreamWriter&) = delete;
  CaptureStreamWriter& operator=(const CaptureStreamWriter&) = delete;

  // Number of slabs the capture needs: laser_points() for exhaustive, 1 otherwise.
  std::size_t slabs() const;
  // Writes laser spot `laser`'s histograms (sensor_points() * bins floats, (sensor, t)).
  void write_laser_slab(std::size_t laser, const float* slab);
  // Closes the file, complete, without renaming it into place yet. Throws when a slab was not
  // written. commit() does it first when it was not done.
  void finish();
  // Closes the file and renames it into place. Throws when a slab was not written.
  void commit();
  const std::filesystem::path& path() const;  // the target

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

// Commits several streams as one output (a capture and its per-order siblings,
// docs/path_orders.md): every writer is finished before any file is renamed into place, and
// when a rename fails the files already renamed are removed again, so a failure leaves none of
// them (the writers not committed remove their temporaries when destroyed). Rethrows the error.
void commit_together(const std::vector<CaptureStreamWriter*>& writers);

}  // namespace ellipsis
