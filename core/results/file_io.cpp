#include "results/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <openssl/evp.h>

#include <cerrno>
#include <cstring>
#include <memory>

namespace vs {

bool write_all(int fd, const std::string& s) {
  const char* p = s.data();
  std::size_t left = s.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      if (n == 0) errno = EIO;
      return false;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  return true;
}

namespace {

std::string too_large(const std::string& path, std::uint64_t max_bytes) {
  return "cannot read " + path + ": larger than the limit of " + std::to_string(max_bytes) +
         " bytes for this file (docs/SPEC.md, Limits)";
}

std::string hex_of(const unsigned char* md, unsigned int len) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (unsigned int i = 0; i < len; ++i) {
    s += digits[md[i] >> 4];
    s += digits[md[i] & 15];
  }
  return s;
}

// Opens `path` for reading as read_regular_file() promises; -1 with the message otherwise.
int open_regular(const std::string& path, std::uint64_t max_bytes, std::uint64_t* size,
                 std::string* error) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
  if (fd < 0) {
    *error = "cannot read " + path + ": " +
             (errno == ELOOP ? std::string("it is a symbolic link (vsrun reads no links)")
                             : std::strerror(errno));
    return -1;
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    *error = "cannot read " + path + ": not a regular file";
    return -1;
  }
  *size = static_cast<std::uint64_t>(st.st_size);
  if (*size > max_bytes) {
    ::close(fd);
    *error = too_large(path, max_bytes);
    return -1;
  }
  return fd;
}

// Hands every block of the regular file `path` to `take`, as read_regular_file() reads it.
template <class Take>
bool read_blocks(const std::string& path, std::uint64_t max_bytes, const std::atomic<bool>* stop,
                 std::string* error, std::uint64_t* size, const Take& take) {
  const int fd = open_regular(path, max_bytes, size, error);
  if (fd < 0) return false;
  std::uint64_t total = 0;
  char buf[1 << 16];
  for (;;) {
    // Checked between blocks: 64 KiB take well under a millisecond from the page cache.
    if (stop && stop->load()) {
      *error = "cannot read " + path + ": interrupted";
      ::close(fd);
      return false;
    }
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      *error = "cannot read " + path + ": " + std::strerror(errno);
      ::close(fd);
      return false;
    }
    if (n == 0) break;
    total += static_cast<std::uint64_t>(n);
    if (total > max_bytes) {  // it grew while read
      *error = too_large(path, max_bytes);
      ::close(fd);
      return false;
    }
    take(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return true;
}

}  // namespace

bool read_regular_file(const std::string& path, std::string* out, std::string* error,
                       std::uint64_t max_bytes, const std::atomic<bool>* stop) {
  out->clear();
  std::uint64_t size = 0;
  return read_blocks(path, max_bytes, stop, error, &size, [&](const char* p, std::size_t n) {
    if (out->empty()) out->reserve(static_cast<std::size_t>(size));
    out->append(p, n);
  });
}

bool sha256_of_regular_file(const std::string& path, std::string* hex, std::string* error,
                            std::uint64_t max_bytes, const std::atomic<bool>* stop) {
  std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> ctx(EVP_MD_CTX_new(), EVP_MD_CTX_free);
  if (!ctx || EVP_DigestInit_ex(ctx.get(), EVP_sha256(), nullptr) != 1) {
    *error = "cannot hash " + path + ": no sha256";
    return false;
  }
  std::uint64_t size = 0;
  if (!read_blocks(path, max_bytes, stop, error, &size, [&](const char* p, std::size_t n) {
        EVP_DigestUpdate(ctx.get(), p, n);
      }))
    return false;
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_DigestFinal_ex(ctx.get(), md, &len);
  *hex = hex_of(md, len);
  return true;
}

std::string sha256_hex(const std::string& data) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  EVP_Digest(data.data(), data.size(), md, &len, EVP_sha256(), nullptr);
  return hex_of(md, len);
}

}  // namespace vs
