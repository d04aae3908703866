// SHA-256 of bytes: see vacts/io/sha256.hpp.
//
// OpenSSL's SHA256_Init/Update/Final, not EVP_Digest: in OpenSSL 3 (Debian 12) the EVP interface
// first loads openssl.cnf and initialises the default provider, ~2 ms of every `vacts` run that
// hashes its study (2 % of the million-row sweep's 1 s), where the digest itself of a study file
// takes microseconds. The low-level functions are deprecated in OpenSSL 3.0 but kept in its API
// (OPENSSL_API_COMPAT 1.1.1 selects them without warnings); they compute the same digest.
#define OPENSSL_API_COMPAT 10101
#include "vacts/io/sha256.hpp"

#include <openssl/sha.h>

#include <stdexcept>

namespace vacts::io {

std::string sha256_hex(std::string_view bytes) {
  unsigned char md[SHA256_DIGEST_LENGTH];
  SHA256_CTX ctx;
  if (SHA256_Init(&ctx) != 1 || SHA256_Update(&ctx, bytes.data(), bytes.size()) != 1 ||
      SHA256_Final(md, &ctx) != 1)
    throw std::runtime_error("SHA-256 failed (OpenSSL SHA256_Init/Update/Final)");
  static const char* hex = "0123456789abcdef";
  std::string out(2 * static_cast<std::size_t>(SHA256_DIGEST_LENGTH), '0');
  for (std::size_t i = 0; i < SHA256_DIGEST_LENGTH; ++i) {
    out[2 * i] = hex[md[i] >> 4];
    out[2 * i + 1] = hex[md[i] & 15];
  }
  return out;
}

}  // namespace vacts::io
