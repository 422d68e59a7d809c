#include "sweep/trajectory_stream.h"

#include <fcntl.h>
#include <openssl/evp.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "results/tables.h"

namespace vs {

bool TrajectoryStream::open(const std::string& path, std::string* error) {
  path_ = path;
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    *error = "cannot write " + path + ": " + std::strerror(errno);
    return false;
  }
  sha_ = EVP_MD_CTX_new();
  if (!sha_ || EVP_DigestInit_ex(sha_, EVP_sha256(), nullptr) != 1) {
    *error = "cannot hash " + path + " (OpenSSL)";
    return false;
  }
  block_.reserve(kBlockBytes + 4096);
  return true;
}

TrajectoryStream::~TrajectoryStream() {
  if (fd_ >= 0) ::close(fd_);
  EVP_MD_CTX_free(sha_);
}

void TrajectoryStream::add(const TrajectoryRow& r) {
  if (!header_written_) {
    block_ = trajectory_header(static_cast<int>(r.goal_px.cols()), r.num_joints);
    header_written_ = true;
  }
  append_trajectory_row(&block_, r);
  if (block_.size() >= kBlockBytes) write_block();
}

void TrajectoryStream::write_block() {
  if (!error_.empty() || block_.empty()) return;
  EVP_DigestUpdate(sha_, block_.data(), block_.size());
  const char* p = block_.data();
  std::size_t left = block_.size();
  while (left > 0) {
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      error_ = "cannot write " + path_ + ": " + std::strerror(n == 0 ? EIO : errno);
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  block_.clear();
}

bool TrajectoryStream::close(std::string* sha256, std::string* error) {
  if (!header_written_) {
    block_ = trajectory_header(kNumPoints, 0);
    header_written_ = true;
  }
  write_block();
  if (fd_ >= 0 && ::close(fd_) != 0 && error_.empty())
    error_ = "cannot write " + path_ + ": " + std::strerror(errno);
  fd_ = -1;
  if (!error_.empty()) {
    *error = error_;
    return false;
  }
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(sha_, md, &len);
  static const char* hex = "0123456789abcdef";
  sha256->clear();
  for (unsigned int i = 0; i < len; ++i) {
    *sha256 += hex[md[i] >> 4];
    *sha256 += hex[md[i] & 15];
  }
  return true;
}

}  // namespace vs
