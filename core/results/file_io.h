// Reading and writing the files of a results folder, the one place every command does it.
//
// A results folder is untrusted input (a folder from someone else, or one an attacker could
// plant links in): what is read is a regular file, opened without following a symbolic link
// (O_NOFOLLOW, O_NONBLOCK: a FIFO or a device is refused at once, never waited on), of at
// most a stated size, and a read stops when the command is interrupted. docs/SPEC.md
// ("Limits") lists the sizes.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

namespace vs {

// The largest file of a results folder read: episodes.csv, summary.csv, a trajectory or the
// journal (an episodes.csv of the 10^7 episodes of the largest grid is about 2.5 GB).
constexpr std::uint64_t kMaxResultsTableBytes = std::uint64_t{4} << 30;  // 4 GiB
// manifest.json, expectations.csv, resolved_spec.yaml: the spec's size and what it lists.
constexpr std::uint64_t kMaxResultsMetadataBytes = std::uint64_t{256} << 20;  // 256 MiB

// Writes all of `s` to `fd` (retrying short writes and EINTR); false with errno set.
bool write_all(int fd, const std::string& s);

// Reads the whole regular file `path` without following a symbolic link. False with a message
// naming the path when it is a link, not a regular file (FIFO, device, folder), larger than
// `max_bytes`, unreadable, or when `stop` is set while reading (the message then says
// "interrupted"; check *stop to tell).
bool read_regular_file(const std::string& path, std::string* out, std::string* error,
                       std::uint64_t max_bytes = kMaxResultsTableBytes,
                       const std::atomic<bool>* stop = nullptr);

// Hex sha256 of a string.
std::string sha256_hex(const std::string& data);

// The hex sha256 of the regular file `path`, read in blocks as read_regular_file() reads it
// (never whole in memory).
bool sha256_of_regular_file(const std::string& path, std::string* hex, std::string* error,
                            std::uint64_t max_bytes = kMaxResultsTableBytes,
                            const std::atomic<bool>* stop = nullptr);

}  // namespace vs
