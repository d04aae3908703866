#pragma once
// SHA-256 of bytes (OpenSSL), the one digest of the program: it traces a result table to the
// study file it came from and checks that shards of one sweep share their study and columns.

#include <string>
#include <string_view>

namespace vacts::io {

/// SHA-256 of `bytes`, 64 lowercase hex digits. Throws std::runtime_error if OpenSSL fails.
std::string sha256_hex(std::string_view bytes);

}  // namespace vacts::io
