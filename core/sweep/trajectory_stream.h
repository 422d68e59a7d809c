// A recorded episode's trajectory written to its file as its rows come: no row is kept in
// memory, so the trajectories a spec may record (docs/SPEC.md, Limits: 2,000,000 rows) cost
// their files' bytes on disk and a buffer each in memory, not gigabytes of rows. The bytes are
// write_trajectory_csv's (results/tables.h).
#pragma once

#include <cstddef>
#include <string>

#include "episode/trajectory.h"

struct evp_md_ctx_st;

namespace vs {

class TrajectoryStream {
 public:
  // Creates `path` (never through a link, never over an existing file); false with *error.
  bool open(const std::string& path, std::string* error);
  ~TrajectoryStream();
  TrajectoryStream() = default;
  TrajectoryStream(const TrajectoryStream&) = delete;
  TrajectoryStream& operator=(const TrajectoryStream&) = delete;

  void add(const TrajectoryRow& r);  // written in blocks of kBlockBytes
  // Writes what waits (a trajectory of no rows: the header alone) and closes; the file's sha256
  // (hex), or false with *error (the first write that failed).
  bool close(std::string* sha256, std::string* error);

  static constexpr std::size_t kBlockBytes = 64 << 10;

 private:
  void write_block();

  int fd_ = -1;
  std::string path_, block_, error_;
  bool header_written_ = false;
  evp_md_ctx_st* sha_ = nullptr;
};

}  // namespace vs
