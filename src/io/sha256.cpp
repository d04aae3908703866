// SHA-256 of bytes: see vacts/io/sha256.hpp.
#include "vacts/io/sha256.hpp"

#include <openssl/evp.h>

#include <stdexcept>

namespace vacts::io {

std::string sha256_hex(std::string_view bytes) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), md, &len, EVP_sha256(), nullptr) != 1)
    throw std::runtime_error("SHA-256 failed (OpenSSL EVP_Digest)");
  static const char* hex = "0123456789abcdef";
  std::string out(2 * static_cast<std::size_t>(len), '0');
  for (std::size_t i = 0; i < len; ++i) {
    out[2 * i] = hex[md[i] >> 4];
    out[2 * i + 1] = hex[md[i] & 15];
  }
  return out;
}

}  // namespace vacts::io
